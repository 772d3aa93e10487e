"""What an open effect depends on, file by file, and what a change to each file means.

The include graph comes from the expanded sources (every file an `#include` pulled in, for
every stage of every pass), so saving `common/lighting.glsl` reloads the passes that use
it. Textures are the `@texture` files of parameters (and any path a parameter currently
holds), graph inputs and mesh files; presets are every YAML file in the effect's preset
folders. `directories()` is what the watcher must watch to see all of them.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from pathlib import Path

from fxlab.effects import Effect
from fxlab.graph.spec import GENERATOR_FILE_ARGS
from fxlab.params.spec import Value
from fxlab.presets.store import PRESET_SUFFIXES, PresetRoots, preset_dirs

SOURCE_SUFFIXES = (".glsl", ".frag", ".vert", ".geom", ".comp", ".h", ".inc", ".yaml", ".yml")


class Role(StrEnum):
    EFFECT = "effect"  # effect.yaml
    SHADER = "shader"  # a pass's shader file or anything it includes
    TEXTURE = "texture"  # images read by parameters or graph inputs
    MESH = "mesh"  # mesh files
    PRESET = "preset"  # preset YAML files


@dataclass(frozen=True)
class DependencyMap:
    """File -> roles, and for shader files the passes that use them."""

    root: Path
    roles: Mapping[Path, frozenset[Role]] = field(default_factory=dict)
    passes: Mapping[Path, frozenset[str]] = field(default_factory=dict)
    preset_dirs: tuple[Path, ...] = ()

    def roles_of(self, path: Path) -> frozenset[Role]:
        p = _norm(path)
        found = set(self.roles.get(p, frozenset()))
        if p.suffix in PRESET_SUFFIXES and p.parent in self.preset_dirs:
            found.add(Role.PRESET)
        return frozenset(found)

    def passes_of(self, path: Path) -> frozenset[str]:
        return self.passes.get(_norm(path), frozenset())

    def files(self, role: Role | None = None) -> list[Path]:
        return sorted(p for p, r in self.roles.items() if role is None or role in r)

    def directories(self) -> list[Path]:
        dirs = {p.parent for p in self.roles} | {self.root}
        dirs |= {d for d in self.preset_dirs if d.is_dir()}
        return sorted(d for d in dirs if d.is_dir())

    def display(self, path: Path) -> str:
        """A path as the designer thinks of it: relative to the effect folder when inside it."""
        p = _norm(path)
        try:
            return str(p.relative_to(self.root))
        except ValueError:
            return str(p)


def _norm(path: Path) -> Path:
    try:
        return Path(path).resolve()
    except OSError:
        return Path(path).absolute()


def effect_dependencies(
    effect: Effect,
    preset_roots: PresetRoots = None,
    values: Mapping[str, Value] | None = None,
) -> DependencyMap:
    """Build the map for a loaded effect (values: current parameter values, for texture paths)."""
    root = _norm(effect.root)
    roles: dict[Path, set[Role]] = {}
    passes: dict[Path, set[str]] = {}

    normed: dict[Path, Path] = {}  # the stages share includes: resolve each path once per map

    def add(path: Path, role: Role) -> Path:
        p = normed.get(path)
        if p is None:
            p = normed[path] = _norm(path)
        roles.setdefault(p, set()).add(role)
        return p

    add(effect.spec.path, Role.EFFECT)
    for sub in effect.spec.subgraphs:  # a used chain's yaml: editing it reloads the host
        add(sub.path, Role.EFFECT)
    for pass_name, ps in effect.sources.items():
        for src in ps.stages().values():
            for dep in src.dependencies:
                passes.setdefault(add(dep, Role.SHADER), set()).add(pass_name)
    for res in effect.spec.resources.values():
        for f in res.file or ():
            add(root / f, Role.TEXTURE)
        if res.generator == "distmap":  # a distance volume's heightmaps
            from fxlab.distmap.resource import height_files

            for f in height_files(res.args):
                add(root / f, Role.TEXTURE)
        for key in GENERATOR_FILE_ARGS.get(res.generator or "", ()):
            if isinstance(res.args.get(key), str):
                add(root / str(res.args[key]), Role.TEXTURE)  # regenerated when the file changes
    for mesh in effect.spec.meshes.values():
        if mesh.file:
            add(root / mesh.file, Role.MESH)
    for p in effect.params:
        if not p.glsl.is_sampler:
            continue
        for candidate in _texture_paths(p.texture, (values or {}).get(p.name)):
            add(root / candidate, Role.TEXTURE)
    dirs = tuple(_norm(d) for d in preset_dirs(root, preset_roots, effect.name))
    return DependencyMap(
        root=root,
        roles={k: frozenset(v) for k, v in roles.items()},
        passes={k: frozenset(v) for k, v in passes.items()},
        preset_dirs=dirs,
    )


def _texture_paths(default: str | None, value: Value) -> Iterable[str]:
    if default:
        yield default
    if isinstance(value, str) and value and value != default:
        yield value
