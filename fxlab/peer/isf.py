"""ISF (Interactive Shader Format, spec v2): a .fs file whose leading comment is a JSON header.

INPUTS become uniforms with annotations (the same widgets as any effect), PASSES the render
graph, IMPORTED images input resources; TIME, RENDERSIZE and the IMG_* functions are macros
over fxlab's built-ins. The user's file is included unchanged, so driver errors name its lines.
"""

from __future__ import annotations

import ast
import json
import math
import re
from collections.abc import Callable, Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Any

from fxlab.graph import spec as s
from fxlab.peer.common import (
    LEGACY_SHIMS,
    GeneratedPass,
    PeerEffect,
    PeerFormatError,
    Stage,
    fragcolor_shim,
    glsl_float,
    glsl_string,
    include_root,
    named_include_folders,
    wire,
)

_HEADER = re.compile(r"\A(\s*/\*)(.*?)\*/", re.S)
_IDENT = re.compile(r"^[A-Za-z_]\w*$")
INPUT_TYPES = ("float", "long", "bool", "color", "point2D", "image", "event", "audio", "audioFFT")

BUILTIN_MACROS = """uniform float u_time;
uniform float u_timeDelta;
uniform int u_frame;
uniform vec4 u_date;
uniform vec2 u_resolution;
#define TIME u_time
#define TIMEDELTA u_timeDelta
#define FRAMEINDEX u_frame
#define DATE u_date
#define RENDERSIZE u_resolution
#define isf_FragNormCoord (gl_FragCoord.xy / u_resolution)
#define vv_FragNormCoord isf_FragNormCoord
#define IMG_SIZE(img) vec2(textureSize(img, 0))
#define IMG_NORM_PIXEL(img, coord) texture(img, coord)
#define IMG_PIXEL(img, coord) texture(img, (coord) / IMG_SIZE(img))
#define IMG_THIS_NORM_PIXEL(img) texture(img, isf_FragNormCoord)
#define IMG_THIS_PIXEL(img) texture(img, isf_FragNormCoord)
"""
EPILOGUE = ""
VERTEX_SHIMS = """#define varying out
#define attribute in
#define texture2D texture
#define texture2DLod textureLod
"""
VERTEX_INIT = """vec2 isf_FragNormCoord;
#define vv_FragNormCoord isf_FragNormCoord
void isf_vertShaderInit() {
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    isf_FragNormCoord = p;
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
#define vv_vertShaderInit isf_vertShaderInit
"""
"""A .vs file calls isf_vertShaderInit() for the fullscreen triangle fxlab draws, then sets its varyings."""


def vertex_prelude(fragment_prelude: str) -> str:
    """The ISF built-ins for a vertex stage: isf_FragNormCoord is a variable isf_vertShaderInit() sets."""
    keep = [ln for ln in BUILTIN_MACROS.splitlines(keepends=True)
            if not ln.startswith(("#define isf_FragNormCoord", "#define vv_FragNormCoord"))]  # fmt: skip
    return VERTEX_SHIMS + "".join(keep) + VERTEX_INIT + fragment_prelude


def read_header(path: Path, text: str) -> tuple[dict[str, Any], int]:
    """The JSON header and the line it starts on; a JSON error names the file's line."""
    m = _HEADER.match(text)
    if m is None:
        raise PeerFormatError([f"{path}:1: error: an ISF file starts with a /*{{ JSON }}*/ comment"])
    start = text[: m.start(2)].count("\n") + 1
    try:
        header = json.loads(m.group(2))
    except json.JSONDecodeError as exc:
        line = start + m.group(2)[: exc.pos].count("\n")
        raise PeerFormatError([f"{path}:{line}: error: ISF header: {exc.msg}"]) from None
    if not isinstance(header, dict):
        raise PeerFormatError([f"{path}:{start}: error: the ISF header must be a JSON object"])
    return header, start


def _key_lines(text: str, start: int) -> Callable[[str], int]:
    """The file line of the first `"KEY"` after the header start (good enough to point at it)."""
    lines = text.splitlines()

    def find(key: str) -> int:
        pat = re.compile(r'"' + re.escape(key) + r'"')
        for i in range(start - 1, len(lines)):
            if pat.search(lines[i]):
                return i + 1
        return start

    return find


def _nums(v: object, n: int) -> list[float] | None:
    if isinstance(v, list) and len(v) == n and all(isinstance(x, int | float) and not isinstance(x, bool) for x in v):
        return [float(x) for x in v]
    return None


def _num(v: object) -> float | None:
    return float(v) if isinstance(v, int | float) and not isinstance(v, bool) else None


def _uniform(inp: Mapping[str, Any], where: str, errors: list[str], warnings: list[str]) -> str:
    """The declaration line of one input (annotations as comments on the same line)."""
    name, kind = inp["NAME"], inp["TYPE"]
    label = inp.get("LABEL")
    notes = [f"@label({glsl_string(label)})"] if isinstance(label, str) and label else []
    if kind in ("float",):
        d, lo, hi = _num(inp.get("DEFAULT")), _num(inp.get("MIN")), _num(inp.get("MAX"))
        if lo is not None and hi is not None and hi > lo:
            notes.insert(0, f"@range({glsl_float(lo)}, {glsl_float(hi)})")
        value = d if d is not None else (lo if lo is not None else 0.0)
        return f"uniform float {name} = {glsl_float(value)};  // {' '.join(notes)}\n"
    if kind == "bool" or kind == "event":
        d = inp.get("DEFAULT", False)
        flag = "true" if (d is True or (isinstance(d, int | float) and d != 0)) and kind == "bool" else "false"
        if kind == "event":
            notes.append('@button @tip("ISF event: true for one frame after a click")')
        return f"uniform bool {name} = {flag};  // {' '.join(notes)}\n"
    if kind == "long":
        values, labels = inp.get("VALUES"), inp.get("LABELS")
        d = _num(inp.get("DEFAULT"))
        if isinstance(values, list) and values and all(isinstance(x, int) for x in values):
            names = labels if isinstance(labels, list) and len(labels) == len(values) else [str(x) for x in values]
            choices = ", ".join(glsl_string(str(x)) for x in names)
            index = values.index(int(d)) if d is not None and int(d) in values else 0
            if values == list(range(len(values))):
                return f"uniform int {name} = {index};  // @enum({choices}) {' '.join(notes)}\n"
            table = ", ".join(str(v) for v in values)  # VALUES that are not 0..n-1: pick by index
            return (f"uniform int {name}_choice = {index};  // @enum({choices}) {' '.join(notes)}\n"
                    f"#define {name} (int[{len(values)}]({table})[{name}_choice])\n")  # fmt: skip
        lo, hi = _num(inp.get("MIN")), _num(inp.get("MAX"))
        rng = f"@range({int(lo)}, {int(hi)})" if lo is not None and hi is not None and hi > lo else ""
        return f"uniform int {name} = {int(d or 0)};  // {rng} {' '.join(notes)}\n"
    if kind == "color":
        c = _nums(inp.get("DEFAULT"), 4) or [0.0, 0.0, 0.0, 1.0]
        return f"uniform vec4 {name} = vec4({', '.join(glsl_float(x) for x in c)});  // @color {' '.join(notes)}\n"
    if kind == "point2D":
        p = _nums(inp.get("DEFAULT"), 2) or [0.0, 0.0]
        lo2, hi2 = _nums(inp.get("MIN"), 2), _nums(inp.get("MAX"), 2)
        rng = ""
        if lo2 is not None and hi2 is not None and min(hi2[0] - lo2[0], hi2[1] - lo2[1]) > 0:
            rng = f"@range({glsl_float(min(lo2))}, {glsl_float(max(hi2))})"
        return f"uniform vec2 {name} = vec2({glsl_float(p[0])}, {glsl_float(p[1])});  // {rng} {' '.join(notes)}\n"
    # image, audio, audioFFT: a texture slot, a placeholder until a file is bound
    if kind in ("audio", "audioFFT"):  # fed from a bound WAV file at the frame's time, else silence
        return f'uniform sampler2D {name};  // @texture("") @audio({"fft" if kind == "audioFFT" else "wave"}) ' \
               f'{" ".join(notes)}\n'  # fmt: skip
    return f'uniform sampler2D {name};  // @texture("") {" ".join(notes)}\n'


class _SizeEval(ast.NodeVisitor):
    """Evaluates a PASSES WIDTH/HEIGHT expression: numbers, $WIDTH, $HEIGHT, inputs, + - * / and a few functions."""

    FUNCS: Mapping[str, Callable[..., float]] = MappingProxyType({
        "floor": math.floor, "ceil": math.ceil, "round": round, "abs": abs, "min": min, "max": max,
        "pow": math.pow, "sqrt": math.sqrt, "clamp": lambda x, a, b: min(max(x, a), b),
    })  # fmt: skip

    def __init__(self, names: Mapping[str, float]) -> None:
        self.names = names

    def run(self, expr: str) -> float:
        tree = ast.parse(expr.replace("$", "S_"), mode="eval")
        return float(self.visit(tree.body))

    def visit_Constant(self, node: ast.Constant) -> float:  # noqa: N802 - ast visitor names
        if isinstance(node.value, int | float) and not isinstance(node.value, bool):
            return float(node.value)
        raise ValueError("not a number")

    def visit_Name(self, node: ast.Name) -> float:  # noqa: N802
        key = node.id[2:] if node.id.startswith("S_") else node.id
        if key not in self.names:
            raise ValueError(f"unknown name '${key}'")
        return float(self.names[key])

    def visit_BinOp(self, node: ast.BinOp) -> float:  # noqa: N802
        a, b = float(self.visit(node.left)), float(self.visit(node.right))
        ops: dict[type, Callable[[float, float], float]] = {
            ast.Add: lambda x, y: x + y, ast.Sub: lambda x, y: x - y, ast.Mult: lambda x, y: x * y,
            ast.Div: lambda x, y: x / y, ast.Pow: lambda x, y: x**y}  # fmt: skip
        op = ops.get(type(node.op))
        if op is None:
            raise ValueError("unsupported operator")
        return op(a, b)

    def visit_UnaryOp(self, node: ast.UnaryOp) -> float:  # noqa: N802
        v = float(self.visit(node.operand))
        if isinstance(node.op, ast.USub):
            return -v
        if isinstance(node.op, ast.UAdd):
            return v
        raise ValueError("unsupported operator")

    def visit_Call(self, node: ast.Call) -> float:  # noqa: N802
        if not isinstance(node.func, ast.Name) or node.func.id not in self.FUNCS:
            raise ValueError("unsupported function")
        return float(self.FUNCS[node.func.id](*(self.visit(a) for a in node.args)))

    def generic_visit(self, node: ast.AST) -> float:
        raise ValueError(f"unsupported expression ({type(node).__name__})")


def _pass_size(p: Mapping[str, Any], defaults: Mapping[str, float], where: str, errors: list[str]) -> s.SizeSpec:
    """A target's size: a factor of the output when WIDTH/HEIGHT scale with it, else pixels at the defaults."""
    exprs = [p.get("WIDTH", "$WIDTH"), p.get("HEIGHT", "$HEIGHT")]
    if exprs == ["$WIDTH", "$HEIGHT"]:
        return s.SizeSpec()
    try:
        at = [[_SizeEval({**defaults, "WIDTH": w, "HEIGHT": w}).run(str(e)) for e in exprs] for w in (1000.0, 2000.0)]
    except (ValueError, SyntaxError, TypeError, ZeroDivisionError, OverflowError) as exc:
        errors.append(f"{where}: error: WIDTH/HEIGHT {exprs}: {exc}")
        return s.SizeSpec()
    (w1, h1), (w2, h2) = at
    if abs(w2 - 2 * w1) < 1.0 and abs(h2 - 2 * h1) < 1.0 and abs(w1 - h1) < 1.0 and w1 > 0:
        return s.SizeSpec(min(max(w1 / 1000.0, 1e-3), s.MAX_FACTOR))
    if abs(w2 - w1) < 0.5 and abs(h2 - h1) < 0.5:
        return s.SizeSpec(None, (max(1, min(int(w1), s.MAX_SIDE)), max(1, min(int(h1), s.MAX_SIDE))))
    errors.append(f"{where}: error: WIDTH/HEIGHT {exprs} scale differently with the output; fxlab sizes a "
                  "target by one factor of the output or in pixels")  # fmt: skip
    return s.SizeSpec()


def translate(path: Path) -> PeerEffect:
    """The ISF file as an effect: spec, generated sources, warnings. Raises PeerFormatError."""
    text = path.read_text(encoding="utf-8")
    header, start = read_header(path, text)
    line_of = _key_lines(text, start)
    errors: list[str] = []
    warnings: list[str] = []
    decls: list[str] = []
    samplers: list[str] = []
    defaults: dict[str, float] = {}
    locations: dict[str, tuple[Path, int]] = {}
    inputs = header.get("INPUTS", [])
    if not isinstance(inputs, list):
        errors.append(f"{path}:{line_of('INPUTS')}: error: INPUTS must be a list")
        inputs = []
    seen: set[str] = set()
    for i, inp in enumerate(inputs):
        where = f"{path}:{line_of(inp.get('NAME', 'INPUTS')) if isinstance(inp, dict) else start}"
        if not isinstance(inp, dict) or not isinstance(inp.get("NAME"), str) or not _IDENT.match(inp["NAME"]):
            errors.append(f"{where}: error: INPUTS[{i}] needs a NAME that is a GLSL identifier")
            continue
        if inp.get("TYPE") not in INPUT_TYPES:
            errors.append(f"{where}: error: input '{inp['NAME']}': TYPE {inp.get('TYPE')!r} is not one of "
                          f"{', '.join(INPUT_TYPES)}")  # fmt: skip
            continue
        if inp["NAME"] in seen:
            errors.append(f"{where}: error: input '{inp['NAME']}' is declared twice")
            continue
        seen.add(inp["NAME"])
        locations[inp["NAME"]] = (path, line_of(inp["NAME"]))
        if inp["TYPE"] == "long" and "VALUES" in inp:
            locations[f"{inp['NAME']}_choice"] = locations[inp["NAME"]]
        decls.append(_uniform(inp, where, errors, warnings))
        if inp["TYPE"] in ("image", "audio", "audioFFT"):
            samplers.append(inp["NAME"])
        elif (d := _num(inp.get("DEFAULT"))) is not None:
            defaults[inp["NAME"]] = d
    imported: dict[str, s.ResourceSpec] = {}
    imp = header.get("IMPORTED", {})
    items = imp.items() if isinstance(imp, dict) else [(x.get("NAME"), x) for x in imp if isinstance(x, dict)] \
        if isinstance(imp, list) else []  # fmt: skip
    for name, v in items:
        where = f"{path}:{line_of(str(name))}"
        file = v.get("PATH") if isinstance(v, dict) else None
        if not isinstance(name, str) or not _IDENT.match(name) or not isinstance(file, str):
            errors.append(f"{where}: error: IMPORTED '{name}' needs a NAME and a PATH")
            continue
        if not (path.parent / file).is_file():
            errors.append(f"{where}: error: IMPORTED '{name}': file '{file}' not found beside {path.name}")
            continue
        imported[name] = s.ResourceSpec(name, file=(file,), wrap="clamp", line=line_of(name))
    passes = header.get("PASSES") or [{}]
    if not isinstance(passes, list) or not all(isinstance(p, dict) for p in passes):
        errors.append(f"{path}:{line_of('PASSES')}: error: PASSES must be a list of objects")
        passes = [{}]
    buffers: dict[str, s.ResourceSpec] = {}
    for i, p in enumerate(passes):
        target = p.get("TARGET")
        where = f"{path}:{line_of(str(target)) if target else line_of('PASSES')}"
        if target is None and i < len(passes) - 1:
            warnings.append(f"{where}: pass {i} has no TARGET; it draws into the output like the last one")
        if target is not None:
            if not isinstance(target, str) or not _IDENT.match(target) or target in buffers or target in seen:
                errors.append(f"{where}: error: pass {i}: TARGET {target!r} must be a new GLSL identifier")
                continue
            fmt = "rgba32f" if p.get("FLOAT") else "rgba8"
            buffers[target] = s.ResourceSpec(target, format=fmt, size=_pass_size(p, defaults, where, errors),
                                             line=line_of(target))  # fmt: skip
    if errors:
        raise PeerFormatError(errors)
    vs = path.with_suffix(".vs")
    has_vs = vs.is_file()
    user = text
    extra = [f"uniform sampler2D {n};\n" for n in [*buffers, *imported]]
    stages: list[Stage] = []
    for i, p in enumerate(passes):
        target = p.get("TARGET")
        prelude = (LEGACY_SHIMS + fragcolor_shim(user) + BUILTIN_MACROS + f"#define PASSINDEX {i}\n"
                   + "".join(decls) + "".join(extra))  # fmt: skip
        name = f"pass{i}" if not target else str(target)
        gen = GeneratedPass(include_root(prelude, path, EPILOGUE), f"{path.name}:{name}")
        if has_vs:  # the pair's vertex stage: same inputs and PASSINDEX, its varyings feed the fragment's
            per_pass = f"#define PASSINDEX {i}\n" + "".join(decls) + "".join(extra)
            gen = GeneratedPass(gen.fragment, gen.fragment_name, include_root(vertex_prelude(per_pass), vs, ""),
                                f"{vs.name}:{name}")  # fmt: skip
        reads = {n: n for n in [*buffers, *imported]}
        stages.append(Stage(name, target if target else None, reads, gen, line_of(str(target)) if target else 1))
    # persistent targets keep their contents across frames
    pers = {str(p.get("TARGET")) for p in passes if p.get("TARGET") and p.get("PERSISTENT")}
    old = header.get("PERSISTENT_BUFFERS", [])  # ISF v1 named them at the top level
    pers |= {str(n) for n in (old if isinstance(old, list) else [old])}
    buffers = {n: (s.ResourceSpec(r.name, r.kind, r.format, r.size, persistent=True, line=r.line) if n in pers else r)
               for n, r in buffers.items()}  # fmt: skip
    spec_passes, resources, code = wire(stages, buffers, imported, path)
    desc = header.get("DESCRIPTION", "")
    cats = header.get("CATEGORIES", [])
    credit = header.get("CREDIT", "")
    spec = s.EffectSpec(name=path.stem, description=desc if isinstance(desc, str) else "", root=path.parent,
                        path=path, resources=MappingProxyType(resources), passes=spec_passes,
                        include_paths=named_include_folders(path, text))  # fmt: skip
    return PeerEffect("isf", spec, code, warnings,
                      tuple(str(c) for c in cats) if isinstance(cats, list) else (), str(credit or ""), locations)
