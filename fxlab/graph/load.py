"""Reading effect.yaml into an EffectSpec, collecting every problem with its line.

The structure and types of each key are checked here; cross-references (a pass reading a
resource that does not exist, an unknown mesh) are the compiler's job, so that hand-built
specs are checked the same way.
"""

from __future__ import annotations

from pathlib import Path
from types import MappingProxyType
from typing import Any

from fxlab.graph import spec as s
from fxlab.graph.errors import GraphDiagnostic, GraphError, did_you_mean
from fxlab.graph.reader import IDENT, Reader, describe, is_num, plain
from fxlab.sandbox import effect_folders
from fxlab.yamlio import LinedDict, LinedList, YamlError
from fxlab.yamlio import load as load_yaml

_TOP_KEYS = ("name", "description", "output", "include_paths", "allow_outside", "defines", "camera",
             "meshes", "resources", "passes", "snapshot", "inputs", "uses", "readouts")  # fmt: skip
_CAMERA_KEYS = ("type", "fov", "extent", "near", "far", "target", "distance", "yaw", "pitch", "up")
_MESH_KEYS = ("generator", "file", "translate", "rotate", "scale", "enabled_by", "lod_error")
_RESOURCE_KEYS = ("kind", "format", "size", "layers", "filter", "wrap", "mipmaps", "compare",
                  "persistent", "file", "generator", "args", "clear", "samples")  # fmt: skip
_PASS_KEYS = ("name", "vertex", "geometry", "fragment", "defines", "draw", "writes", "reads", "clear",
              "blend", "depth", "cull", "polygon_offset", "color_mask", "viewport", "faces", "layer",
              "repeat", "enabled_by", "cube_origin", "cube_origin_param", "cube_near",
              "cube_far", "seamless", "polygon_offset_params", "seamless_param", "scene", "camera_near",
              "camera_far", "alpha_to_coverage")  # fmt: skip
_USE_KEYS = ("chain", "group", "bind", "output", "values")
_BLEND_KEYS = ("src", "dst", "op", "src_alpha", "dst_alpha", "op_alpha", "constant")
_SNAPSHOT_KEYS = ("size", "tolerance")
_MESH_EXTS = (".obj", ".gltf", ".glb")
_BUILTIN_SHADERS = Path(__file__).resolve().parent.parent / "shaders" / "lib"  # `fxlab/NAME` shaders


def _camera(r: Reader, top: LinedDict) -> s.CameraSpec:
    d = s.CameraSpec()
    m = r.mapping(top["camera"], top.line_of("camera"), "camera") if "camera" in top else None
    if m is None:
        return d
    w = "camera"
    r.keys(m, _CAMERA_KEYS, w)
    near = r.num(m, "near", w, d.near, lo=0.0, open_lo=True)
    far = r.num(m, "far", w, d.far, lo=0.0, open_lo=True)
    if far <= near:
        r.err(m.line_of("far"), f"camera: 'far' ({far:g}) must be greater than 'near' ({near:g})")
    ext = r.nums(m, "extent", w, 4)
    return s.CameraSpec(
        type=r.choice(m, "type", w, ("perspective", "orthographic"), d.type),
        fov=r.num(m, "fov", w, d.fov, lo=0.0, hi=179.0, open_lo=True),
        extent=(ext[0], ext[1], ext[2], ext[3]) if ext else d.extent,
        near=near, far=far,
        target=r.vec3(m, "target", w, d.target),
        distance=r.num(m, "distance", w, d.distance, lo=0.0, open_lo=True),
        yaw=r.num(m, "yaw", w, d.yaw), pitch=r.num(m, "pitch", w, d.pitch),
        up=r.vec3(m, "up", w, d.up),
    )  # fmt: skip


def _mesh(r: Reader, name: str, m: LinedDict) -> s.MeshSpec:
    w = f"mesh '{name}'"
    gen, file = r.str_(m, "generator", w), r.str_(m, "file", w)
    args: dict[str, object] = {}
    if "generator" in m and "file" in m:
        r.err(m.line, f"{w}: give 'generator' or 'file', not both")
    elif "generator" not in m and "file" not in m:
        r.err(m.line, f"{w}: needs a 'generator' ({', '.join(s.MESH_GENERATORS)}) or a 'file'")
    if gen is not None:
        gen = r.choice(m, "generator", w, s.MESH_GENERATORS, gen)
        args = {k: plain(v) for k, v in m.items() if k not in _MESH_KEYS}  # generator arguments
    else:
        r.keys(m, _MESH_KEYS, w)
    lod: float | None = None
    if "lod_error" in m:
        lod = r.num(m, "lod_error", w, 0.0, lo=0.0, open_lo=True)
        if gen is None or not ({"detail", "segments"} & set(args)):
            r.err(m.line_of("lod_error"), f"{w}: 'lod_error' needs a generator given 'detail' or 'segments' "
                                           "(what the level of detail lowers)")  # fmt: skip
    if file is not None:
        if not file.lower().endswith(_MESH_EXTS):
            r.err(m.line_of("file"), f"{w}: '{file}' is not an OBJ or glTF/GLB file")
        r.file(file, m.line_of("file"), w)
    return s.MeshSpec(name, gen, file, MappingProxyType(args), r.vec3(m, "translate", w, (0.0, 0.0, 0.0)),
                      r.vec3(m, "rotate", w, (0.0, 0.0, 0.0)),
                      r.vec3(m, "scale", w, (1.0, 1.0, 1.0), scalar_ok=True), m.line,
                      enabled_by=_condition(r, m, w), lod_error=lod)  # fmt: skip


def _condition(r: Reader, m: LinedDict, w: str) -> str | None:
    """`enabled_by`: a bool parameter's name, or !name for "while it is false"."""
    cond = r.str_(m, "enabled_by", w)
    if cond is not None and not IDENT.match(s.condition_param(cond.strip())):
        r.err(m.line_of("enabled_by"), f"{w}: 'enabled_by' must be a bool parameter's name or !name, "
                                       f"not '{cond}'")  # fmt: skip
        return None
    return cond.strip() if cond is not None else None


def _size(r: Reader, m: LinedDict, w: str, kind: str) -> s.SizeSpec:
    if "size" not in m:
        return s.SizeSpec()
    v, line = m["size"], m.line_of("size")
    if is_num(v) and 0 < v <= s.MAX_FACTOR:
        return s.SizeSpec(float(v))
    if is_num(v) and v > s.MAX_FACTOR and float(v).is_integer():
        side = int(v)
        vals: list[Any] = [side, side, side] if kind == "3d" else [side, side]
    elif isinstance(v, list) and len(v) in (2, 3) and all(is_num(x) and float(x).is_integer() for x in v):
        vals = [int(x) for x in v]
        if len(vals) == 3 and kind != "3d":
            r.err(line, f"{w}: a size [w, h, d] is only for kind 3d (use 'layers' for a 2d_array)")
            return s.SizeSpec()
    else:
        r.err(line, f"{w}: 'size' must be a factor of the output (0 < f <= {s.MAX_FACTOR:g}), a whole "
                    f"number of pixels above {s.MAX_FACTOR:g}, or [w, h] / [w, h, d], not {describe(v)}")
        return s.SizeSpec()
    if any(x < 1 or x > s.MAX_SIDE for x in vals):
        r.err(line, f"{w}: each side of 'size' must be between 1 and {s.MAX_SIDE} pixels, not {v}")
        return s.SizeSpec()
    return s.SizeSpec(None, tuple(vals))


def _resource(r: Reader, name: str, m: LinedDict) -> s.ResourceSpec:
    w = f"resource '{name}'"
    r.keys(m, _RESOURCE_KEYS, w)
    kind = r.choice(m, "kind", w, s.KINDS, "2d")
    depth = kind in s.DEPTH_KINDS
    fmts, other = (s.DEPTH_FORMATS, s.COLOR_FORMATS) if depth else (s.COLOR_FORMATS, s.DEPTH_FORMATS)
    default_fmt = "depth24" if depth else "rgba8"
    fmt = m.get("format", default_fmt)
    if isinstance(fmt, str) and fmt in other:
        fix = "kind: depth or depth_cube" if not depth else f"a depth format ({', '.join(s.DEPTH_FORMATS)})"
        r.err(m.line_of("format"), f"{w}: format '{fmt}' does not fit kind '{kind}'; use {fix}")
        fmt = default_fmt
    else:
        fmt = r.choice(m, "format", w, tuple(fmts), default_fmt)
    size = _size(r, m, w, kind)
    layers = r.int_(m, "layers", w, None, 1, 2048)
    if layers is not None and kind not in ("2d_array", "3d"):
        r.err(m.line_of("layers"), f"{w}: 'layers' is only for kind 2d_array or 3d")
    if kind == "3d" and size.absolute is not None and len(size.absolute) == 3:
        if layers is not None and layers != size.absolute[2]:
            r.err(m.line_of("layers"), f"{w}: 'layers' {layers} disagrees with the depth in 'size'")
        layers = size.absolute[2]
    file: tuple[str, ...] | None = None
    if "file" in m:
        fv = m["file"]
        if isinstance(fv, str) and fv:
            file = (fv,)
        elif isinstance(fv, list) and len(fv) == 6 and all(isinstance(x, str) and x for x in fv):
            file = tuple(fv)
            if not s.ResourceSpec(name, kind).is_cube:
                r.err(m.line_of("file"), f"{w}: six files are only for a cube")
        else:
            r.err(m.line_of("file"), f"{w}: 'file' must be a path or six paths [px, nx, py, ny, pz, nz]")
        for i, f in enumerate(file or ()):
            r.file(f, fv.line_of(i) if isinstance(fv, LinedList) else m.line_of("file"), w)
    gen = r.str_(m, "generator", w)
    args = r.mapping(m["args"], m.line_of("args"), f"{w}: 'args'") if "args" in m else None
    if args is not None and gen is None:
        r.err(m.line_of("args"), f"{w}: 'args' is only for a 'generator'")
    if gen == "equirect" and args is not None:  # the HDRI an effect names is one of its files (fxlab.sandbox)
        for key in s.GENERATOR_FILE_ARGS["equirect"]:
            if isinstance(args.get(key), str):
                r.file(args[key], args.line_of(key), f"{w}: '{key}'")
    persistent = r.bool_(m, "persistent", w, False)
    if file is not None and gen is not None:
        r.err(m.line, f"{w}: give 'file' or 'generator', not both")
    if (file is not None or gen is not None) and persistent:
        r.err(m.line_of("persistent"), f"{w}: an input (file or generator) cannot be persistent")
    is_input = file is not None or gen is not None
    if kind in ("cube", "depth_cube") and not is_input:
        a = size.absolute
        if a is None or a[0] != a[1]:
            r.err(m.line_of("size"), f"{w}: a cube target needs a square size in pixels, e.g. 'size: 256'")
    compare = r.choice(m, "compare", w, s.COMPARES, "none")
    if compare != "none" and not depth:
        r.err(m.line_of("compare"), f"{w}: 'compare' is only for kind depth or depth_cube")
    clear: tuple[float, ...] = ()
    if "clear" in m:
        cv = m["clear"]
        if not persistent:
            r.err(m.line_of("clear"), f"{w}: 'clear' (initial contents) is only for a persistent resource")
        elif depth and is_num(cv):
            clear = (float(cv),)
        elif not depth and (c4 := r.nums(m, "clear", w, 4)) is not None:
            clear = c4
        elif depth:
            r.err(m.line_of("clear"), f"{w}: 'clear' of a depth resource must be one number")
    lines = {k: m.line_of(k) for k in m}
    samples = _samples(r, m, w, kind, str(fmt), is_input, persistent)
    return s.ResourceSpec(
        name, kind, str(fmt), size, layers or 1, r.choice(m, "filter", w, s.FILTERS, "linear"),
        r.choice(m, "wrap", w, s.WRAPS, "clamp"), r.bool_(m, "mipmaps", w, False), compare,
        persistent, file, gen, plain(args or {}), m.line, clear, False, samples=samples, lines=MappingProxyType(lines),
    )  # fmt: skip


def _samples(r: Reader, m: LinedDict, w: str, kind: str, fmt: str, is_input: bool, persistent: bool) -> int:
    """`samples: 2|4|8`: an MSAA render target; refused where GL has no multisample renderbuffer for it."""
    if "samples" not in m:
        return 1
    v, line = m["samples"], m.line_of("samples")
    counts = ", ".join(map(str, s.SAMPLE_COUNTS))
    if not isinstance(v, int) or isinstance(v, bool) or v not in s.SAMPLE_COUNTS:
        r.err(line, f"{w}: 'samples' must be one of {counts} (samples per pixel), not {describe(v)}")
        return 1
    if v == 1:
        return 1
    if is_input:
        r.err(line, f"{w}: 'samples' is for render targets; an input (file or generator) is not drawn into")
    elif kind not in s.MULTISAMPLE_KINDS:
        r.err(line, f"{w}: 'samples' is only for kind 2d or depth: GL has no multisample {kind} render "
                    "target (render the faces or slices into a 2d target instead)")  # fmt: skip
    elif persistent:
        r.err(line, f"{w}: a persistent resource cannot have 'samples' (its samples are not kept across "
                    "frames); resolve into a persistent target with a copy pass instead")  # fmt: skip
    elif fmt == "depth32f":
        r.err(line, f"{w}: 'samples' needs format depth24 for a depth target (its resolve copies into a "
                    "depth24 texture)")  # fmt: skip
    else:
        return int(v)
    return 1


def _named(r: Reader, top: LinedDict, key: str) -> list[tuple[str, LinedDict]]:
    block = r.mapping(top[key], top.line_of(key), f"'{key}'") if key in top else None
    out = []
    for name, v in (block or {}).items():
        line = block.line_of(name) if block is not None else 0
        if not IDENT.match(name):
            r.err(line, f"{key}: '{name}' is not a valid name (letters, digits and _)")
        elif (m := r.mapping(v, line, f"{key[:-1]} '{name}'")) is not None:
            out.append((name, m))
    return out


def _names(r: Reader, v: object, line: int, what: str) -> list[tuple[str, int]]:
    """A list of resource or mesh names, each with its line."""
    if not isinstance(v, LinedList) or not all(isinstance(x, str) and x for x in v):
        r.err(line, f"{what} must be a list of names, not {describe(v)}")
        return []
    return [(x, v.line_of(i)) for i, x in enumerate(v)]


def _draw(r: Reader, m: LinedDict, w: str, lines: dict[str, int]) -> s.DrawSpec:
    v, line = m.get("draw", "fullscreen"), m.line_of("draw")
    if v == "fullscreen":
        return s.DrawSpec()
    if isinstance(v, LinedDict) and ("mesh" in v) != ("meshes" in v) and set(v) <= {"mesh", "meshes", "instances"}:
        if "mesh" in v:
            names = [(v["mesh"], v.line_of("mesh"))] if isinstance(v["mesh"], str) and v["mesh"] else []
            if not names:
                r.err(v.line_of("mesh"), f"{w}: 'draw.mesh' must be a mesh name")
        else:
            names = _names(r, v["meshes"], v.line_of("meshes"), f"{w}: 'draw.meshes'")
        for n, ln in names:
            lines[f"draw.{n}"] = ln
        instances = r.int_(v, "instances", f"{w}: 'draw'", 1, 1, s.MAX_INSTANCES) or 1
        return s.DrawSpec("meshes", tuple(n for n, _ in names), instances) if names else s.DrawSpec()
    if isinstance(v, LinedDict):
        r.keys(v, ("mesh" if "meshes" not in v else "meshes", "instances"), f"{w}: 'draw'")
    hint = f" (did you mean {{mesh: {v}}}?)" if isinstance(v, str) else ""
    shape = "fullscreen, {mesh: NAME} or {meshes: [A, B]} (with optional instances: N)"
    r.err(line, f"{w}: 'draw' must be {shape}, not {describe(v)}{hint}")
    return s.DrawSpec()


def _writes(r: Reader, m: LinedDict, w: str, output: str,
            lines: dict[str, int]) -> tuple[tuple[str, ...], str | None]:  # fmt: skip
    if "writes" not in m:
        return (output,), None  # a pass that names no target draws into the effect's output
    v, line = m["writes"], m.line_of("writes")
    color: list[tuple[str, int]] = []
    depth: str | None = None
    if isinstance(v, LinedDict):
        r.keys(v, ("color", "depth"), f"{w}: 'writes'")
        if "color" in v:
            color = _names(r, v["color"], v.line_of("color"), f"{w}: 'writes.color'")
        if "depth" in v:
            depth = r.str_(v, "depth", f"{w}: 'writes'")
            if depth is not None:
                lines[f"writes.{depth}"] = v.line_of("depth")
    else:
        color = _names(r, v, line, f"{w}: 'writes' (or {{color: [..], depth: NAME}})")
    seen: set[str] = set()
    for n, ln in color:
        if n in seen or n == depth:
            r.err(ln, f"{w}: writes '{n}' twice")
        seen.add(n)
        lines[f"writes.{n}"] = ln
    if not color and depth is None:
        r.err(line, f"{w}: 'writes' names nothing to write")
    return tuple(dict.fromkeys(n for n, _ in color)), depth


def _reads(r: Reader, m: LinedDict, w: str, lines: dict[str, int]) -> tuple[tuple[str, str], ...]:
    v = r.mapping(m["reads"], m.line_of("reads"), f"{w}: 'reads'") if "reads" in m else None
    out: list[tuple[str, str]] = []
    for uniform, res in (v or {}).items():
        line = v.line_of(uniform) if v is not None else None
        if not IDENT.match(uniform):
            r.err(line, f"{w}: '{uniform}' in 'reads' is not a GLSL sampler uniform name")
        elif not isinstance(res, str) or not res:
            r.err(line, f"{w}: 'reads.{uniform}' must name a resource, not {describe(res)}")
        else:
            out.append((uniform, res))
            lines[f"reads.{uniform}"] = line or m.line
    return tuple(out)


def _clear(r: Reader, m: LinedDict, w: str) -> s.ClearSpec | None:
    if "clear" not in m:
        return None
    v = m["clear"]
    if isinstance(v, bool):
        return s.ClearSpec() if v else s.ClearSpec(None, None)
    c = r.mapping(v, m.line_of("clear"), f"{w}: 'clear' (true, false or {{color: [r, g, b, a], depth: d}})")
    if c is None:
        return None
    r.keys(c, ("color", "depth"), f"{w}: 'clear'")
    col = r.nums(c, "color", f"{w}: 'clear'", 4)
    depth = r.num(c, "depth", f"{w}: 'clear'", 1.0, 0.0, 1.0) if "depth" in c else None
    return s.ClearSpec((col[0], col[1], col[2], col[3]) if col else None, depth)


def _blend(r: Reader, m: LinedDict, w: str) -> s.BlendSpec | None:
    if "blend" not in m:
        return None
    v = m["blend"]
    if isinstance(v, str):
        preset = s.BLEND_PRESETS.get(v)
        if preset is None:
            names = ", ".join(s.BLEND_PRESETS)
            r.err(m.line_of("blend"), f"{w}: unknown blend '{v}' (one of {names}, or a mapping)"
                                      f"{did_you_mean(v, s.BLEND_PRESETS)}")  # fmt: skip
        return preset
    b = r.mapping(v, m.line_of("blend"), f"{w}: 'blend' (a preset name or {{src: .., dst: .., op: ..}})")
    if b is None:
        return None
    bw = f"{w}: 'blend'"
    r.keys(b, _BLEND_KEYS, bw)
    src, dst = r.choice(b, "src", bw, s.BLEND_FACTORS, "one"), r.choice(b, "dst", bw, s.BLEND_FACTORS, "zero")
    op = r.choice(b, "op", bw, s.BLEND_OPS, "add")
    const = r.nums(b, "constant", bw, 4)
    return s.BlendSpec(
        src, dst, op, r.choice(b, "src_alpha", bw, s.BLEND_FACTORS, src),
        r.choice(b, "dst_alpha", bw, s.BLEND_FACTORS, dst), r.choice(b, "op_alpha", bw, s.BLEND_OPS, op),
        (const[0], const[1], const[2], const[3]) if const else (0.0, 0.0, 0.0, 0.0),
    )  # fmt: skip


def _depth(r: Reader, m: LinedDict, w: str) -> s.DepthSpec:
    d = r.mapping(m["depth"], m.line_of("depth"), f"{w}: 'depth'") if "depth" in m else None
    if d is None:
        return s.DepthSpec()
    dw = f"{w}: 'depth'"
    r.keys(d, ("test", "func", "write"), dw)
    test = r.bool_(d, "test", dw, False) if "test" in d else None
    return s.DepthSpec(test, r.choice(d, "func", dw, s.DEPTH_FUNCS, "less"), r.bool_(d, "write", dw, True))


def _faces(r: Reader, m: LinedDict, w: str) -> tuple[int, ...] | None:
    v = m.get("faces")
    if v is None and "faces" not in m:
        return None
    if v == "all":
        return s.CUBE_FACES
    ints = isinstance(v, list) and all(isinstance(x, int) and not isinstance(x, bool) for x in v)
    if not isinstance(v, list) or not ints or not v or len(set(v)) != len(v) or not set(v) <= {*s.CUBE_FACES}:
        r.err(m.line_of("faces"), f"{w}: 'faces' must be all or a list of distinct face indices 0..5")
        return None
    return tuple(v)


def _bools(r: Reader, m: LinedDict, key: str, w: str) -> tuple[bool, bool, bool, bool]:
    v = m.get(key, [True] * 4)
    if isinstance(v, list) and len(v) == 4 and all(isinstance(x, bool) for x in v):
        return (v[0], v[1], v[2], v[3])
    r.err(m.line_of(key), f"{w}: '{key}' must be a list of 4 true/false values")
    return (True, True, True, True)


def _param_names(r: Reader, m: LinedDict, key: str, w: str, n: int) -> tuple[str, ...] | None:
    """`n` parameter names (one bare name when n is 1), checked as identifiers; types are load_effect's job."""
    if key not in m:
        return None
    raw = m[key]
    names = [raw] if n == 1 and isinstance(raw, str) else raw
    if not isinstance(names, list) or len(names) != n or not all(isinstance(x, str) and IDENT.match(x) for x in names):
        what = "a parameter name" if n == 1 else f"a list of {n} parameter names"
        r.err(m.line_of(key), f"{w}: '{key}' must be {what}, not {describe(raw)}")
        return None
    return tuple(names)


def _plane(r: Reader, m: LinedDict, key: str, w: str) -> float | str | None:
    """`camera_near` / `camera_far`: a positive number, or the name of a float parameter."""
    if key not in m:
        return None
    v = m[key]
    if isinstance(v, str) and IDENT.match(v):
        return v
    if is_num(v) and v > 0:
        return float(v)
    r.err(m.line_of(key), f"{w}: '{key}' must be a positive number or a float parameter's name, not {describe(v)}")
    return None


def _inputs(r: Reader, top: LinedDict) -> dict[str, s.InputSpec]:
    """`inputs:` of a chain: NAME: {kind: scene | 2d | depth | ...}."""
    out: dict[str, s.InputSpec] = {}
    for name, m in _named(r, top, "inputs"):
        w = f"input '{name}'"
        r.keys(m, ("kind",), w)
        out[name] = s.InputSpec(name, r.choice(m, "kind", w, s.INPUT_KINDS, "2d"), m.line)
    return out


def _uses(r: Reader, top: LinedDict) -> tuple[s.UseSpec, ...]:
    """`uses:` PREFIX: {chain: NAME_OR_FOLDER, group: .., bind: {input: host name}, output: host resource}."""
    out: list[s.UseSpec] = []
    for prefix, m in _named(r, top, "uses"):
        w = f"use '{prefix}'"
        r.keys(m, _USE_KEYS, w)
        chain = r.str_(m, "chain", w, required=True)
        bind: dict[str, str] = {}
        lines = {k: m.line_of(k) for k in m}
        b = r.mapping(m["bind"], m.line_of("bind"), f"{w}: 'bind'") if "bind" in m else None
        for k, v in (b or {}).items():
            if not isinstance(v, str) or not v:
                r.err(b.line_of(k) if b is not None else m.line, f"{w}: 'bind.{k}' must name a host resource or "
                                                                 f"pass, not {describe(v)}")  # fmt: skip
                continue
            bind[k] = v
            lines[f"bind.{k}"] = b.line_of(k) if b is not None else m.line
        vals = r.mapping(m["values"], m.line_of("values"), f"{w}: 'values'") if "values" in m else None
        for k in vals or {}:
            lines[f"values.{k}"] = vals.line_of(k) if vals is not None else m.line
        if chain is not None:
            block = top["uses"]
            line = block.line_of(prefix) if isinstance(block, LinedDict) else m.line  # the `PREFIX:` line
            out.append(s.UseSpec(prefix, chain, r.str_(m, "group", w), MappingProxyType(bind),
                                 r.str_(m, "output", w), plain(vals or {}), line, MappingProxyType(lines)))  # fmt: skip
    return tuple(out)


def _readouts(r: Reader, top: LinedDict) -> tuple[s.ReadoutSpec, ...]:
    """`readouts:` LABEL: {count: RESOURCE, column: N, channel: r|g|b|a, above: X} or {mesh: NAME, arg: ARG}."""
    block = r.mapping(top["readouts"], top.line_of("readouts"), "'readouts'") if "readouts" in top else None
    out: list[s.ReadoutSpec] = []
    for label, v in (block or {}).items():
        line = block.line_of(label) if block is not None else 0
        w = f"readout '{label}'"
        m = r.mapping(v, line, w)
        if m is None:
            continue
        cond = _condition(r, m, w)
        if "count" in m:
            r.keys(m, ("count", "column", "channel", "above", "enabled_by"), w)
            res = r.str_(m, "count", w)
            channel = r.choice(m, "channel", w, s.CHANNELS, "r")
            above = r.num(m, "above", w, 0.0)
            column = r.int_(m, "column", w, None, 0, s.MAX_SIDE - 1)
            out.append(s.ReadoutSpec(str(label), resource=res, column=column, channel=s.CHANNELS.index(channel),
                                     above=above, enabled_by=cond, line=line))  # fmt: skip
        elif "mesh" in m:
            r.keys(m, ("mesh", "arg", "enabled_by"), w)
            out.append(s.ReadoutSpec(str(label), mesh=r.str_(m, "mesh", w), arg=r.str_(m, "arg", w, required=True),
                                     enabled_by=cond, line=line))  # fmt: skip
        else:
            r.err(line, f"{w}: give 'count: RESOURCE' (texels above a value) or 'mesh: NAME' with 'arg'")
    return tuple(out)


def read_pass(r: Reader, item: object, line: int, index: int, output: str) -> s.PassSpec | None:
    """One entry of `passes`, or None when it is not even a mapping."""
    m = r.mapping(item, line, f"passes[{index}]")
    if m is None:
        return None
    name = r.str_(m, "name", f"passes[{index}]", required=True)
    if name is not None and not IDENT.match(name):
        r.err(m.line_of("name"), f"pass name '{name}' must be letters, digits and _")
    w = f"pass '{name}'" if name else f"passes[{index}]"
    r.keys(m, _PASS_KEYS, w)
    scene = r.str_(m, "scene", w)
    if scene is not None:  # the shaders, draw list and reads come from the host pass bound to this input
        for k in ("vertex", "geometry", "fragment", "draw"):
            if k in m:
                r.err(m.line_of(k), f"{w}: '{k}' comes from the host pass bound to 'scene: {scene}'; remove it")
    shaders = {k: r.str_(m, k, w, required=k == "fragment" and scene is None)
               for k in ("vertex", "geometry", "fragment")}  # fmt: skip
    for k, rel in shaders.items():
        builtin = rel is not None and rel.startswith("fxlab/") and (_BUILTIN_SHADERS / rel[6:]).is_file()
        if rel is not None and not builtin:
            r.file(rel, m.line_of(k), f"{w}: '{k}'")
    lines = {k: m.line_of(k) for k in m}
    color, depth_write = _writes(r, m, w, output, lines)
    vp = r.nums(m, "viewport", w, 4)
    if vp is not None and (any(not x.is_integer() or x < 0 for x in vp) or vp[2] < 1 or vp[3] < 1):
        r.err(m.line_of("viewport"), f"{w}: 'viewport' must be whole pixels [x, y, width, height]")
        vp = None
    po = r.nums(m, "polygon_offset", w, 2)
    po_params = _param_names(r, m, "polygon_offset_params", w, 2)
    if po is not None and "polygon_offset_params" in m:
        r.err(m.line_of("polygon_offset_params"), f"{w}: give 'polygon_offset' or 'polygon_offset_params', not both")
    seamless_param = _param_names(r, m, "seamless_param", w, 1)
    origin = r.nums(m, "cube_origin", w, 3)
    origin_param = r.str_(m, "cube_origin_param", w)
    if origin_param is not None and not IDENT.match(origin_param):
        r.err(m.line_of("cube_origin_param"), f"{w}: 'cube_origin_param' must name a vec3 parameter, "
                                              f"not '{origin_param}'")  # fmt: skip
        origin_param = None
    if origin is not None and origin_param is not None:
        r.err(m.line_of("cube_origin_param"), f"{w}: give 'cube_origin' or 'cube_origin_param', not both")
    near = r.num(m, "cube_near", w, 0.05, 0.0, open_lo=True)
    far = r.num(m, "cube_far", w, 100.0, 0.0, open_lo=True)
    if far <= near:
        r.err(m.line_of("cube_far"), f"{w}: 'cube_far' ({far:g}) must be greater than 'cube_near' ({near:g})")
    return s.PassSpec(
        name=name or f"passes[{index}]", vertex=shaders["vertex"], geometry=shaders["geometry"],
        fragment=shaders["fragment"] or "", defines=r.defines(m, w), draw=_draw(r, m, w, lines),
        reads=_reads(r, m, w, lines), color_writes=color, depth_write=depth_write, clear=_clear(r, m, w),
        blend=_blend(r, m, w), depth=_depth(r, m, w), cull=r.choice(m, "cull", w, s.CULLS, "none"),
        polygon_offset=(po[0], po[1]) if po else None, color_mask=_bools(r, m, "color_mask", w),
        viewport=(int(vp[0]), int(vp[1]), int(vp[2]), int(vp[3])) if vp else None, faces=_faces(r, m, w),
        layer=r.int_(m, "layer", w, None, 0, 2047), repeat=r.int_(m, "repeat", w, 1, 1, s.MAX_REPEAT) or 1,
        enabled_by=_condition(r, m, w),
        cube_origin=(origin[0], origin[1], origin[2]) if origin else None, cube_origin_param=origin_param,
        cube_near=near, cube_far=far, seamless=r.bool_(m, "seamless", w, True),
        polygon_offset_params=(po_params[0], po_params[1]) if po_params else None,
        seamless_param=seamless_param[0] if seamless_param else None,
        scene=scene, camera_near=_plane(r, m, "camera_near", w), camera_far=_plane(r, m, "camera_far", w),
        alpha_to_coverage=r.bool_(m, "alpha_to_coverage", w, False),
        line=line, lines=MappingProxyType(lines),
    )  # fmt: skip


def read_effect_spec(folder_or_yaml: Path) -> s.EffectSpec:
    """Read effect.yaml (or the one in a folder); raise GraphError with every problem found."""
    path = folder_or_yaml / "effect.yaml" if folder_or_yaml.is_dir() else folder_or_yaml
    if not path.exists() and (path.parent / "chain.yaml").is_file():  # a post-chain folder
        path = path.parent / "chain.yaml"
    try:
        doc = load_yaml(path)
    except YamlError as exc:
        raise GraphError([GraphDiagnostic(exc.path, exc.line, exc.message)]) from None
    r = Reader(path)
    top = r.mapping(doc, getattr(doc, "line", 1), "effect.yaml")
    if top is None:
        r.diags.raise_if_errors()
        raise AssertionError("unreachable")
    r.keys(top, _TOP_KEYS, "effect.yaml")
    output = r.str_(top, "output", "effect.yaml") or "output"
    includes: list[Path] = []
    inc = top.get("include_paths", [])
    if not isinstance(inc, list) or not all(isinstance(x, str) for x in inc):
        r.err(top.line_of("include_paths"), "'include_paths' must be a list of folder paths")
    else:
        for i, rel in enumerate(inc):
            p = (path.parent / rel).resolve()
            if not p.is_dir():
                ln = inc.line_of(i) if isinstance(inc, LinedList) else None
                r.err(ln, f"include path '{rel}' is not a folder")
            includes.append(p)
    allow_outside = r.bool_(top, "allow_outside", "effect.yaml", False)
    r.folders = effect_folders(path.parent, includes, allow_outside)
    meshes = {n: _mesh(r, n, m) for n, m in _named(r, top, "meshes")}
    resources = {n: _resource(r, n, m) for n, m in _named(r, top, "resources")}
    resources.setdefault("output", s.implicit_output())
    passes: list[s.PassSpec] = []
    pv = top.get("passes")
    if not isinstance(pv, LinedList) or not pv:
        r.err(top.line_of("passes"), "'passes' is required: a list of passes")
    else:
        for i, item in enumerate(pv):
            p = read_pass(r, item, pv.line_of(i), i, output)
            if p is not None:
                passes.append(p)
    snap = r.mapping(top["snapshot"], top.line_of("snapshot"), "'snapshot'") if "snapshot" in top else None
    if snap is not None:
        r.keys(snap, _SNAPSHOT_KEYS, "snapshot")
    name = r.str_(top, "name", "effect.yaml") or path.parent.resolve().name
    description = top.get("description", "")
    if not isinstance(description, str):
        r.err(top.line_of("description"), f"'description' must be a string, not {describe(description)}")
    defines, camera = r.defines(top, "effect.yaml"), _camera(r, top)
    inputs, uses = _inputs(r, top), _uses(r, top)
    readouts = _readouts(r, top)
    for p in passes:
        if p.scene is not None and (inputs.get(p.scene) is None or inputs[p.scene].kind != "scene"):
            scenes = [n for n, i in inputs.items() if i.kind == "scene"]
            r.err(p.line_of("scene"), f"pass '{p.name}': 'scene: {p.scene}' must name an input of kind scene"
                                      f"{did_you_mean(p.scene, scenes)}")  # fmt: skip
    r.diags.raise_if_errors()
    return s.EffectSpec(
        name=name,
        description=description if isinstance(description, str) else "",
        root=path.parent, path=path, output=output, include_paths=tuple(includes),
        allow_outside=allow_outside,
        defines=defines, camera=camera,
        meshes=MappingProxyType(meshes), resources=MappingProxyType(resources), passes=tuple(passes),
        snapshot=plain(snap or {}), warnings=r.diags.warnings,
        snapshot_source=top.get("snapshot"), snapshot_line=top.line_of("snapshot") if snap is not None else 0,
        inputs=MappingProxyType(inputs), uses=uses, readouts=readouts,
    )  # fmt: skip
