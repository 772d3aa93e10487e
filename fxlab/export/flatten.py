"""An effect that uses chains, written back as one plain effect.yaml document (for the baked export).

The baked folder must load on its own, so its graph cannot point at chain folders: the
expanded passes, resources and meshes a `uses:` entry brought in are written out as declared
YAML, their prefixed names (`dof.far`) spelled `dof__far` (a declared name has no dots), and
`camera_near` / `camera_far` read from parameters become the preset's numbers.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from fxlab.graph.spec import EffectSpec, MeshSpec, PassSpec, ResourceSpec
from fxlab.params.spec import Value


def flat_name(name: str) -> str:
    return name.replace(".", "__")


def _resource(r: ResourceSpec) -> dict[str, Any]:
    size: Any = r.size.factor if r.size.absolute is None else list(r.size.absolute)
    out: dict[str, Any] = {"kind": r.kind, "format": r.format, "size": size}
    if r.kind in ("2d_array", "3d") and r.size.absolute is None:
        out["layers"] = r.layers
    out.update(filter=r.filter, wrap=r.wrap, mipmaps=r.mipmaps)
    if r.is_depth:
        out["compare"] = r.compare
    if r.persistent:
        out["persistent"] = True
        if r.clear:
            out["clear"] = r.clear[0] if r.is_depth else list(r.clear)
    if r.multisampled:
        out["samples"] = r.samples
    if r.file is not None:
        out["file"] = list(r.file) if len(r.file) > 1 else r.file[0]
    if r.generator is not None:
        out["generator"] = r.generator
        out["args"] = _plain(r.args)
    return out


def _mesh(m: MeshSpec) -> dict[str, Any]:
    out: dict[str, Any] = {"file": m.file} if m.file else {"generator": m.generator, **_plain(m.args)}
    out.update(translate=list(m.translate), rotate=list(m.rotate), scale=list(m.scale))
    if m.enabled_by:
        out["enabled_by"] = m.enabled_by
    if m.lod_error is not None:
        out["lod_error"] = m.lod_error
    return out


def _plain(v: Any) -> Any:
    if isinstance(v, Mapping):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, tuple | list):
        return [_plain(x) for x in v]
    return v


def _pass(p: PassSpec) -> dict[str, Any]:
    out: dict[str, Any] = {"name": p.name, "fragment": p.fragment}
    if p.vertex:
        out["vertex"] = p.vertex
    if p.geometry:
        out["geometry"] = p.geometry
    if p.draw.kind == "meshes":
        out["draw"] = {"meshes": list(p.draw.meshes)}
        if p.draw.instances > 1:
            out["draw"]["instances"] = p.draw.instances
    if p.reads:
        out["reads"] = dict(p.reads)
    out["writes"] = {"color": list(p.color_writes), "depth": p.depth_write} if p.depth_write else list(p.color_writes)
    if p.clear is not None:
        if p.clear.color is None and p.clear.depth is None:
            out["clear"] = False
        else:
            out["clear"] = {k: v for k, v in (("color", list(p.clear.color) if p.clear.color else None),
                                              ("depth", p.clear.depth)) if v is not None}  # fmt: skip
    if p.blend is not None:
        b = p.blend
        out["blend"] = {"src": b.src, "dst": b.dst, "op": b.op, "src_alpha": b.src_alpha, "dst_alpha": b.dst_alpha,
                        "op_alpha": b.op_alpha, "constant": list(b.constant)}  # fmt: skip
    depth: dict[str, Any] = {"func": p.depth.func, "write": p.depth.write}
    if p.depth.test is not None:
        depth["test"] = p.depth.test
    out["depth"] = depth
    out["cull"] = p.cull
    optional: dict[str, Any] = {
        "polygon_offset": list(p.polygon_offset) if p.polygon_offset else None,
        "color_mask": list(p.color_mask) if not all(p.color_mask) else None,
        "viewport": list(p.viewport) if p.viewport else None, "faces": list(p.faces) if p.faces else None,
        "layer": p.layer, "repeat": p.repeat if p.repeat > 1 else None, "enabled_by": p.enabled_by,
        "cube_origin": list(p.cube_origin) if p.cube_origin else None, "cube_origin_param": p.cube_origin_param,
        "camera_near": p.camera_near, "camera_far": p.camera_far,
        "alpha_to_coverage": True if p.alpha_to_coverage else None,
    }  # fmt: skip
    out.update({k: v for k, v in optional.items() if v is not None})
    if (p.cube_near, p.cube_far) != (0.05, 100.0):
        out.update(cube_near=p.cube_near, cube_far=p.cube_far)
    if not p.seamless:
        out["seamless"] = False
    return out


def flatten_uses(spec: EffectSpec, doc: dict[str, Any]) -> dict[str, Any]:
    """`doc` (the host's effect.yaml as plain data) with every `uses` entry written out in full."""
    if not spec.subgraphs:
        return doc
    doc.pop("uses", None)
    raw = {str(p.get("name")): p for p in doc.get("passes", []) if isinstance(p, dict)}
    doc["passes"] = [raw[p.name] if p.name in raw else _pass(p) for p in spec.passes]
    added_res = {x for sub in spec.subgraphs for x in sub.resources}
    resources = doc.get("resources") or {}
    resources.update({n: _resource(r) for n, r in spec.resources.items() if n in added_res})
    doc["resources"] = resources
    meshes = doc.get("meshes") or {}
    meshes.update({n: _mesh(m) for n, m in spec.meshes.items() if "." in n})
    if meshes:
        doc["meshes"] = meshes
    return doc


def finish_flat(doc: dict[str, Any], values: Mapping[str, Value]) -> None:
    """Spell prefixed names without dots, and turn parameter-driven camera planes into numbers."""
    for raw in doc.get("passes", []):
        raw["name"] = flat_name(str(raw["name"]))
        if isinstance(raw.get("reads"), dict):
            raw["reads"] = {u: flat_name(str(x)) for u, x in raw["reads"].items()}
        w = raw.get("writes")
        if isinstance(w, list):
            raw["writes"] = [flat_name(str(x)) for x in w]
        elif isinstance(w, dict):
            raw["writes"] = {k: [flat_name(str(x)) for x in v] if isinstance(v, list) else flat_name(str(v))
                             for k, v in w.items()}  # fmt: skip
        if isinstance(raw.get("draw"), dict) and isinstance(raw["draw"].get("meshes"), list):
            raw["draw"]["meshes"] = [flat_name(str(m)) for m in raw["draw"]["meshes"]]
        for key in ("camera_near", "camera_far"):
            v = raw.get(key)
            if isinstance(v, str):
                number = values.get(v)
                if isinstance(number, int | float) and not isinstance(number, bool) and number > 0:
                    raw[key] = float(number)
                elif key == "camera_near":
                    raw.pop(key)  # at or below 0: the camera's own near plane, as the live pass does
                else:
                    raw[key] = 1e-9  # kept just beyond the near plane by the executor: an empty layer
    for key in ("resources", "meshes"):
        if isinstance(doc.get(key), dict):
            doc[key] = {flat_name(str(n)): v for n, v in doc[key].items()}
    if isinstance(doc.get("output"), str):
        doc["output"] = flat_name(doc["output"])
