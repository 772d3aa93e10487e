"""The designer's own mesh files in an effect's mesh slots (workbench picks, drops, preset `meshes:`).

An override replaces one named mesh of effect.yaml by a file (OBJ, glTF, GLB or PLY, read by
fxlab.scene.loaders through trimesh) and keeps the slot's model transform, so the file sits
where the effect placed its own mesh. Normals and tangents are made when the file has none;
its uvs are kept.

Folder rule: the sandbox (fxlab.sandbox) guards the files an *effect* names, because an effect
folder is something people download. A mesh override is the user's own choice of file, made in
the workbench or written into a preset, so it may lie anywhere; what still applies is the mesh
size limits (file bytes, vertices: fxlab.limits) and the mesh suffixes. A mesh is only drawn,
never echoed as text, so a wrong file shows up as a read error that names the file, not its
content.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from pathlib import Path

from fxlab.effects import Effect
from fxlab.scene.loaders import SUPPORTED_SUFFIXES


class MeshOverrideError(ValueError):
    """An override names no mesh slot of the effect, or a file that is no mesh format."""


def mesh_file(effect: Effect, path: str) -> Path:
    """Where an override's path points: absolute, or relative to the effect folder (like texture values)."""
    p = Path(path).expanduser()
    return p if p.is_absolute() else effect.root / p


def check_override(effect: Effect, slot: str, path: str) -> None:
    """Raise MeshOverrideError when `slot` is no mesh of the effect or `path` no mesh format."""
    slots = effect.spec.meshes
    if slot not in slots:
        valid = ", ".join(sorted(slots)) or "none (this effect draws no meshes)"
        raise MeshOverrideError(f"mesh slot {slot!r} is not a mesh of {effect.name}; its mesh slots: {valid}")
    if Path(path).suffix.lower() not in SUPPORTED_SUFFIXES:
        raise MeshOverrideError(f"mesh file {path}: unsupported format '{Path(path).suffix}'; "
                                f"supported: {', '.join(SUPPORTED_SUFFIXES)}")


def with_meshes(effect: Effect, overrides: Mapping[str, str]) -> Effect:
    """The effect with each overridden slot drawing its file (the slot's transform and enabled_by kept)."""
    if not overrides:
        return effect
    meshes = dict(effect.spec.meshes)
    for slot, path in overrides.items():
        check_override(effect, slot, path)
        meshes[slot] = dataclasses.replace(meshes[slot], file=str(mesh_file(effect, path)), generator=None, args={})
    spec = dataclasses.replace(effect.spec, meshes=meshes)
    return dataclasses.replace(effect, spec=spec)
