"""`fxlab export --to glsl`: the effect with a preset baked in, as a folder that is itself an effect.

The talk's advice: give every constant a slider while the look is found, then bake the values
in once it is final. The exported folder holds one flattened shader per stage and pass (no
includes, no defines left to inject, every parameter a `const`), the graph description
rewritten to point at them, and every texture and mesh file the effect uses. `fxlab render`
on the folder reproduces the preset; an engine can take the shaders as they are.

Graph rewrites: include paths and defines go (they are in the text now); a pass gated by a
bool parameter is kept when the value is true and removed when false, and a resource only
that pass wrote becomes `persistent`, so readers still see it cleared, as the live effect
shows them; a mesh switched off leaves the draw lists; a cube origin read from a parameter
becomes a fixed `cube_origin`.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import yaml

from fxlab import yamlio
from fxlab.atomic import atomic_write_text
from fxlab.effects import EffectError, load_effect
from fxlab.export.common import (
    ExportError,
    ExportJob,
    ExportResult,
    asset_target,
    copy_asset,
    display_path,
    prepare_folder,
    texture_values,
)
from fxlab.export.flatten import finish_flat, flatten_uses
from fxlab.export.glsl_source import bake_text
from fxlab.graph.spec import GENERATOR_FILE_ARGS, condition_holds
from fxlab.shaders.source import ExpandedSource

STAGE_SUFFIX = {"vertex": "vert", "fragment": "frag", "geometry": "geom"}
_SAFE = re.compile(r"[^A-Za-z0-9_.-]")


def _plain(v: Any) -> Any:
    if isinstance(v, dict):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_plain(x) for x in v]
    return v


def _shader_text(job: ExportJob, src: ExpandedSource, where: str, textures: dict[str, str | None]) -> str:
    def locate(source: int, line: int) -> str:
        loc = src.locate(source, line)
        return f"{display_path(job.effect, loc.path)}:{loc.line}"

    params = {p.name: p for p in job.effect.params}
    text = bake_text(src.text, params, job.values, textures, where, locate)
    first, _, rest = text.partition("\n")
    banner = (f"// Baked by fxlab from effect '{job.effect.name}', preset '{job.preset}': every parameter is "
              "a constant; built-in uniforms and samplers stay uniforms.")  # fmt: skip
    return f"{first}\n{banner}\n{rest}"


def _copy_mesh(job: ExportJob, rel: str, out_dir: Path, result: ExportResult, what: str) -> str:
    """Copy a mesh file and the files it names (glTF buffers and images, an OBJ's mtllib)."""
    src, inside = asset_target(job.effect, rel)
    if not copy_asset(src, out_dir, inside, result, what):
        return inside
    extra: list[str] = []
    try:
        if src.suffix.lower() == ".gltf":
            doc = json.loads(src.read_text(encoding="utf-8"))
            extra = [x["uri"] for key in ("buffers", "images") for x in doc.get(key, []) if "uri" in x]
        elif src.suffix.lower() == ".obj":
            extra = [ln.split(None, 1)[1].strip() for ln in src.read_text(errors="replace").splitlines()
                     if ln.startswith("mtllib ") and len(ln.split(None, 1)) == 2]  # fmt: skip
    except (OSError, ValueError, TypeError, KeyError) as exc:
        result.notes.append(f"{what}: could not read '{rel}' for the files it names ({exc})")
    for uri in extra:
        if uri.startswith("data:") or "://" in uri:
            continue
        companion = Path(inside).parent / uri
        copy_asset(src.parent / uri, out_dir, companion.as_posix(), result, f"{what} ({uri})")
    return inside


def _resources(job: ExportJob, doc: dict[str, Any], out_dir: Path, result: ExportResult) -> None:
    for name, res in (doc.get("resources") or {}).items():
        if isinstance(res, dict) and isinstance(res.get("args"), dict):
            for key in GENERATOR_FILE_ARGS.get(str(res.get("generator")), ()):
                if isinstance(res["args"].get(key), str):
                    src, inside = asset_target(job.effect, res["args"][key])
                    copy_asset(src, out_dir, inside, result, f"resource '{name}' ({key})")
                    res["args"][key] = inside
        if not isinstance(res, dict) or "file" not in res:
            continue
        files = res["file"] if isinstance(res["file"], list) else [res["file"]]
        moved = []
        for f in files:
            src, inside = asset_target(job.effect, str(f))
            copy_asset(src, out_dir, inside, result, f"resource '{name}'")
            moved.append(inside)
        res["file"] = moved if isinstance(res["file"], list) else moved[0]
    for name, mesh in (doc.get("meshes") or {}).items():
        if isinstance(mesh, dict) and "file" in mesh:
            mesh["file"] = _copy_mesh(job, str(mesh["file"]), out_dir, result, f"mesh '{name}'")


def _fold_meshes(job: ExportJob, doc: dict[str, Any], result: ExportResult) -> dict[str, str]:
    """Meshes switched off by their condition leave the draw lists; returns passes left with none.

    The live renderer skips such a mesh but keeps the others' `u_meshIndex`; a pass whose shaders
    read that built-in and whose later meshes would move up cannot be folded, and says so.
    """
    spec = job.effect.spec
    values = dict(job.values)
    off = {n for n, m in spec.meshes.items() if m.enabled_by and not condition_holds(m.enabled_by, values)}
    for mesh in (doc.get("meshes") or {}).values():
        if isinstance(mesh, dict):
            mesh.pop("enabled_by", None)
    if not off:
        return {}
    emptied: dict[str, str] = {}
    for raw in doc.get("passes", []):
        p = spec.pass_named(str(raw.get("name")))
        if p is None or p.draw.kind != "meshes" or not off & set(p.draw.meshes):
            continue
        kept = [m for m in p.draw.meshes if m not in off]
        reads_index = any(d.name == "u_meshIndex" for d in job.effect.uniforms.get(p.name, []))
        if reads_index and any(p.draw.meshes.index(m) != i for i, m in enumerate(kept)):
            raise ExportError([f"pass '{p.name}' reads u_meshIndex and the preset switches off "
                               f"{', '.join(sorted(off & set(p.draw.meshes)))}: the other meshes' indices "
                               "would change, so the pass cannot be baked"])  # fmt: skip
        if kept:
            raw["draw"] = {"meshes": kept}
        else:
            emptied[p.name] = f"every mesh it draws is off ({', '.join(p.draw.meshes)})"
    still_drawn = {m for raw in doc.get("passes", []) if raw.get("name") not in emptied
                   for m in (raw.get("draw") or {}).get("meshes", []) if isinstance(raw.get("draw"), dict)}  # fmt: skip
    for name in sorted(off):
        if name not in still_drawn:
            (doc.get("meshes") or {}).pop(name, None)
        result.notes.append(f"mesh '{name}' is off in the preset: left out of the draw lists")
    return emptied


def _fold_conditions(job: ExportJob, doc: dict[str, Any], result: ExportResult) -> None:
    """Fold what the graph reads from parameters, since none are left in the baked effect.

    `enabled_by` on a pass: the pass stays (condition dropped) or goes; a resource only the
    removed passes wrote becomes persistent, which reads as cleared, as the live skip leaves it.
    On a mesh: see _fold_meshes. `cube_origin_param` becomes `cube_origin`, `polygon_offset_params`
    `polygon_offset` and `seamless_param` `seamless`.
    """
    spec = job.effect.spec
    values = dict(job.values)
    removed = {p.name: f"its condition '{p.enabled_by}' is off in the preset"
               for p in spec.passes if p.enabled_by and not condition_holds(p.enabled_by, values)}  # fmt: skip
    for raw in doc.get("passes", []):
        raw.pop("enabled_by", None)
        origin = raw.pop("cube_origin_param", None)
        if isinstance(origin, str) and isinstance(values.get(origin), tuple):
            raw["cube_origin"] = list(values[origin])  # type: ignore[arg-type]
        offsets = raw.pop("polygon_offset_params", None)
        if isinstance(offsets, list):
            raw["polygon_offset"] = [float(values.get(n, 0.0)) for n in offsets]  # type: ignore[arg-type]
        seamless = raw.pop("seamless_param", None)
        if isinstance(seamless, str):
            raw["seamless"] = bool(values.get(seamless, True))
    removed.update({k: v for k, v in _fold_meshes(job, doc, result).items() if k not in removed})
    _fold_readouts(job, doc)
    if not removed:
        return
    doc["passes"] = [raw for raw in doc["passes"] if raw.get("name") not in removed]
    if not doc["passes"]:
        raise ExportError([f"the preset turns off every pass ({', '.join(sorted(removed))}); nothing to bake"])
    kept_writes = {r for p in spec.passes if p.name not in removed for r in p.writes}
    orphans = {r for p in spec.passes if p.name in removed for r in p.writes} - kept_writes
    resources = doc.get("resources") or {}
    doc["resources"] = resources
    for res in sorted(orphans):
        resources.setdefault(res, {})["persistent"] = True
        resources[res].pop("samples", None)  # a persistent target has one sample; it only reads as cleared
    for name, why in removed.items():
        result.notes.append(f"pass '{name}' removed: {why}")


def _fold_readouts(job: ExportJob, doc: dict[str, Any]) -> None:
    """Readouts whose `enabled_by` is off go (with the meshes the bake removed); the others lose the condition."""
    block = doc.get("readouts")
    if not isinstance(block, dict):
        return
    values = dict(job.values)
    meshes = doc.get("meshes") or {}
    for label, raw in list(block.items()):
        cond = raw.get("enabled_by") if isinstance(raw, dict) else None
        gone = isinstance(raw, dict) and "mesh" in raw and raw["mesh"] not in meshes
        if gone or (isinstance(cond, str) and not condition_holds(cond, values)):
            del block[label]
        elif isinstance(raw, dict):
            raw.pop("enabled_by", None)
    if not block:
        doc.pop("readouts")


def export_glsl(job: ExportJob, out_dir: Path) -> ExportResult:
    """Write the baked effect folder; raises ExportError if it would not be a valid effect."""
    effect = job.effect
    if effect.peer_format is not None:
        raise ExportError([f"{effect.spec.path}: a {effect.peer_format} shader has no effect.yaml to bake; "
                           "export it --to json, unity, godot or header"])  # fmt: skip
    result = ExportResult()
    prepare_folder(out_dir)
    textures: dict[str, str | None] = {}
    for name, rel in texture_values(job).items():
        if rel is None:
            textures[name] = None
            continue
        src, inside = asset_target(effect, rel)
        copy_asset(src, out_dir, inside, result, f"texture '{name}'")
        textures[name] = inside

    doc = _plain(yamlio.load(effect.spec.path))
    if not isinstance(doc, dict) or not isinstance(doc.get("passes"), list):
        raise ExportError([f"{effect.spec.path}: cannot read the passes to rewrite them"])
    doc = flatten_uses(effect.spec, doc)  # used chains become passes of the baked folder
    raw_passes = {str(p.get("name")): p for p in doc["passes"] if isinstance(p, dict)}
    for p in effect.spec.passes:
        raw = raw_passes[p.name]
        raw.pop("defines", None)
        for stage, expanded in effect.sources[p.name].stages().items():
            file_name = f"{_SAFE.sub('_', p.name)}.{STAGE_SUFFIX[stage]}"
            text = _shader_text(job, expanded, f"pass '{p.name}' ({stage})", textures)
            path = out_dir / file_name
            path.write_text(text, encoding="utf-8")
            result.files.append(path)
            raw[stage] = file_name
    doc.pop("include_paths", None)
    doc.pop("defines", None)
    doc["name"] = out_dir.name
    described = f" ({doc['description']})" if doc.get("description") else ""
    doc["description"] = f"{effect.name} with preset '{job.preset}' baked in{described}"
    _fold_conditions(job, doc, result)
    _resources(job, doc, out_dir, result)
    finish_flat(doc, job.values)
    header = (f"# Baked by fxlab export from effect '{effect.name}', preset '{job.preset}'.\n"
              "# No tunable parameters are left; render it with `fxlab render <this folder>`.\n")  # fmt: skip
    yaml_path = out_dir / "effect.yaml"
    atomic_write_text(yaml_path, header + yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=100))
    result.files.insert(0, yaml_path)
    _self_check(out_dir)
    return result


def _self_check(out_dir: Path) -> None:
    """The folder must load as an effect whose only parameters are texture slots."""
    try:
        baked = load_effect(out_dir)
    except EffectError as exc:
        raise ExportError([f"baked effect in {out_dir} does not load: {m}" for m in exc.messages]) from None
    left = [p.name for p in baked.params if not p.glsl.is_sampler]
    if left:
        raise ExportError([f"baked effect in {out_dir} still has tunable parameters: {', '.join(left)}"])
