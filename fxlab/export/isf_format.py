"""`fxlab export --to isf`: a single-pass fullscreen effect written back as an ISF v2 file.

What ISF cannot hold is refused by name (meshes, several passes, graph textures, a built-in
ISF has no counterpart for, a vec3 colour): the file must open in any ISF host as it is.
The preset's values become the inputs' DEFAULTs; fxlab's built-ins become ISF's by macro.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

from fxlab.atomic import atomic_write_text
from fxlab.export.common import ExportError, ExportJob, ExportResult
from fxlab.params.spec import Widget

# fxlab built-in -> ISF expression
BUILTINS = {"u_time": "TIME", "u_timeDelta": "TIMEDELTA", "u_frame": "FRAMEINDEX", "u_date": "DATE",
            "u_resolution": "RENDERSIZE", "u_outputResolution": "RENDERSIZE",
            "u_texelSize": "(1.0 / RENDERSIZE)"}  # fmt: skip
_DECL = re.compile(r"^\s*uniform\s+(?:(?:lowp|mediump|highp)\s+)?\w+\s+(\w+)\s*(?:=[^;]*)?;\s*(?://.*|/\*.*\*/\s*)?$")
_OUT = re.compile(r"^\s*(?:layout\s*\([^)]*\)\s*)?out\s+vec4\s+(\w+)\s*;\s*(?://.*)?$")
_UNIFORM_NAME = re.compile(r"\buniform\b[^;]*?\b(\w+)\s*(?:\[[^\]]*\])?\s*(?:=[^;]*)?;", re.S)


def _num(v: Any) -> Any:
    return float(v) if isinstance(v, float) else v


def _input(p: Any, value: Any, problems: list[str]) -> dict[str, Any] | None:
    out: dict[str, Any] = {"NAME": p.name}
    if p.label:
        out["LABEL"] = p.label
    if p.type == "float":
        out.update(TYPE="float", DEFAULT=float(value))
        if p.minimum is not None and p.maximum is not None:
            out.update(MIN=float(p.minimum), MAX=float(p.maximum))
    elif p.type == "bool" and p.widget == Widget.BUTTON:
        out.update(TYPE="event")  # a momentary @button is ISF's event
    elif p.type == "bool":
        out.update(TYPE="bool", DEFAULT=bool(value))
    elif p.type == "int" and p.choices:
        out.update(TYPE="long", VALUES=list(range(len(p.choices))), LABELS=list(p.choices), DEFAULT=int(value))
    elif p.type == "int":
        out.update(TYPE="long", DEFAULT=int(value))
        if p.minimum is not None and p.maximum is not None:
            out.update(MIN=int(p.minimum), MAX=int(p.maximum))
    elif p.type == "vec4" and p.widget == "color":
        out.update(TYPE="color", DEFAULT=[float(x) for x in value])
    elif p.type == "vec2" and p.array_size is None:
        out.update(TYPE="point2D", DEFAULT=[float(x) for x in value])
        if p.minimum is not None and p.maximum is not None:
            out.update(MIN=[float(p.minimum)] * 2, MAX=[float(p.maximum)] * 2)
    elif p.type == "sampler2D":
        out.update(TYPE="image")
    else:
        problems.append(f"parameter '{p.name}' ({p.type}{'[]' if p.array_size else ''}) has no ISF input type")
        return None
    return out


def isf_text(job: ExportJob) -> str:
    """The ISF file's text; raises ExportError listing everything that does not fit ISF's model."""
    effect = job.effect
    spec = effect.spec
    problems: list[str] = []
    if len(spec.passes) != 1:
        problems.append(f"{len(spec.passes)} passes: ISF export takes a single-pass effect")
    p = spec.passes[0]
    if p.draw.kind != "fullscreen" or p.vertex is not None or p.geometry is not None:
        problems.append(f"pass '{p.name}' draws meshes or has its own vertex/geometry shader")
    if p.reads or p.color_writes != (spec.output,) or p.depth_write is not None:
        problems.append(f"pass '{p.name}' reads or writes graph resources besides the output")
    src = effect.sources[p.name].fragment
    used = {d.name for d in effect.uniforms[p.name]}
    params = {q.name: q for q in effect.params}
    for name in sorted(used - set(params)):
        if name not in BUILTINS:
            problems.append(f"built-in '{name}' has no ISF counterpart")
    inputs = [i for q in effect.params if (i := _input(q, job.values[q.name], problems)) is not None]
    lines: list[str] = []
    output: str | None = None
    removed: set[str] = set()
    for line in src.text.split("\n"):
        s = line.strip()
        if s.startswith("#version") or s.startswith("#line"):
            continue
        d = _DECL.match(line)
        if d is not None and d.group(1) in used:
            removed.add(d.group(1))
            continue
        o = _OUT.match(line)
        if o is not None and output is None:
            output = o.group(1)
            continue
        lines.append(line)
    for name in sorted(used - removed):
        problems.append(f"uniform '{name}' is not declared on a line of its own; ISF declares inputs itself")
    if output is None:
        problems.append("no 'out vec4 NAME;' line: the colour output is not found")
    if problems:
        raise ExportError([f"{spec.path}: cannot export to ISF: {m}" for m in problems])
    header = {"ISFVSN": "2", "DESCRIPTION": job.description or spec.description, "CREDIT": "exported by fxlab",
              "CATEGORIES": ["fxlab"], "INPUTS": inputs}  # fmt: skip
    macros = [f"#define {n} {BUILTINS[n]}" for n in sorted(used) if n in BUILTINS]
    macros.append(f"#define {output} gl_FragColor")
    body = "\n".join(lines).strip("\n")
    return f"/*{json.dumps(header, indent=4)}*/\n\n" + "\n".join(macros) + "\n\n" + body + "\n"


def export_isf(job: ExportJob, out: Path) -> ExportResult:
    text = isf_text(job)
    out.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out, text)
    return ExportResult(files=[out])
