"""Find the tunable float literals of a shader and rewrite them as annotated uniforms.

A literal is tunable when changing it at run time is legal and meaningful: inside a function
body, outside loop headers (`for`/`while` conditions decide trip counts and unrolling), array
indices and `const` declarations (those need constant expressions), not 0 or ±1 (structure,
not look) and not a mathematical constant such as pi. Global `const float NAME = literal;`
declarations become `uniform float NAME` when nothing needs NAME as a constant expression.
`vec2/3/4(...)` constructors whose arguments are all literals become one vector uniform.
Names come from the context (`k_<function>_<assigned variable>_<callee>`, numbered where they
repeat); the default is the literal exactly as written, so the lifted shader renders the same.
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Collection, Mapping
from dataclasses import dataclass, field

from fxlab.lift.scan import COLOR_WORDS, Candidate, Skipped, scan
from fxlab.lift.tokens import Token, tokenize
from fxlab.params.build import infer_range
from fxlab.params.spec import GLSL_TYPES

__all__ = ["LiftResult", "Lifted", "Skipped", "lift_source"]


@dataclass(frozen=True)
class Lifted:
    """One new uniform: its declaration and where its value came from."""

    name: str
    type: str  # float, vec2, vec3 or vec4
    value: tuple[float, ...]
    initializer: str  # GLSL text of the default, the literal(s) as written
    line: int
    function: str | None  # None for a global const
    context: str  # the source line, trimmed
    color: bool
    minimum: float
    maximum: float


@dataclass
class LiftResult:
    """The rewritten shader, the uniforms it gained and the literals it kept (with reasons)."""

    text: str
    lifted: list[Lifted] = field(default_factory=list)
    skipped: list[Skipped] = field(default_factory=list)


def _names(candidates: list[Candidate], taken: set[str], prefix: str) -> list[str]:
    """Deterministic names: prefix_function_target_callee, numbered in source order where they repeat."""
    bases: list[str] = []
    for c in candidates:
        if c.const_name is not None:
            bases.append(c.const_name)
            continue
        parts = [prefix, c.function or "global", c.target or "", c.callee or ""]
        base = re.sub(r"_+", "_", "_".join(p for p in parts if p)).strip("_")
        bases.append(base)
    counts = Counter(b for b, c in zip(bases, candidates, strict=True) if c.const_name is None)
    seen: Counter[str] = Counter()
    names: list[str] = []
    for base, c in zip(bases, candidates, strict=True):
        if c.const_name is not None:
            names.append(base)
            continue
        seen[base] += 1
        name = f"{base}_{seen[base]}" if counts[base] > 1 else base
        while name in taken:
            seen[base] += 1
            name = f"{base}_{seen[base]}"
        taken.add(name)
        names.append(name)
    return names


def _fmt(x: float) -> str:
    return f"{x:.6g}"


def _lifted(c: Candidate, name: str, context: str) -> Lifted:
    gtype = "float" if len(c.value) == 1 else f"vec{len(c.value)}"
    hint = " ".join(x for x in (c.target, c.callee, name) if x)
    color = gtype in ("vec3", "vec4") and bool(COLOR_WORDS.search(hint)) and all(0 <= v <= 1 for v in c.value)
    default = c.value[0] if len(c.value) == 1 else c.value
    lo, hi = infer_range(GLSL_TYPES[gtype], default, color) or (0.0, 1.0)
    return Lifted(name, gtype, c.value, c.initializer, c.line, c.function, context, color, lo, hi)


def _annotations(item: Lifted) -> str:
    group = f"{item.function}()" if item.function else "Constants"
    color = " @color" if item.color else ""
    return f"// @range({_fmt(item.minimum)}, {_fmt(item.maximum)}){color} @group(\"{group}\")"


def _insert_at(tokens: list[Token]) -> int:
    """Token index after the header (#version, #extension, leading precision statements)."""
    at = 0
    k = 0
    lead = next((i for i, t in enumerate(tokens) if t.kind not in ("ws", "nl")), None)
    if lead is not None and tokens[lead].kind == "comment" and re.match(r"/\*\s*\{", tokens[lead].text):
        k = lead + 1  # an ISF file's JSON header must stay its first comment
        at = k + 1 if k < len(tokens) and tokens[k].kind == "nl" else k
    while k < len(tokens):
        t = tokens[k]
        if t.kind in ("ws", "nl", "comment"):
            k += 1
        elif t.kind == "directive" and re.match(r"#\s*(version|extension|pragma)\b", t.text):
            k += 1
            at = k + 1 if k < len(tokens) and tokens[k].kind == "nl" else k
        elif t.kind == "id" and t.text == "precision":
            while k < len(tokens) and tokens[k].text != ";":
                k += 1
            k += 1
            at = k + 1 if k < len(tokens) and tokens[k].kind == "nl" else k
        else:
            break
    return at


def lift_source(text: str, name: str = "<shader>", lift_all: bool = False, prefix: str = "k",
                only: Collection[int] | None = None, why: Mapping[int, str] | None = None) -> LiftResult:  # fmt: skip
    """Rewrite `text`: every tunable literal becomes a uniform declared after the header.

    `only` keeps the candidates at those positions (in source order, as `lifted` lists them when
    `only` is None) and leaves the others as written, reported as "over the cap" (or `why[i]`)."""
    tokens = tokenize(text, name)
    walker = scan(tokens, lift_all)
    candidates = walker.candidates
    if only is not None:
        keep = set(only)
        for i, c in enumerate(candidates):
            if i not in keep:
                walker.skipped.append(Skipped(c.line, c.initializer, (why or {}).get(i, "over the cap")))
        candidates = [c for i, c in enumerate(candidates) if i in keep]
    taken = {t.text for t in tokens if t.kind == "id"}
    names = _names(candidates, taken, prefix)
    lines = text.splitlines()
    edits: dict[int, tuple[int, str]] = {}  # first token index -> (last token index, replacement)
    lifted: list[Lifted] = []
    for c, uname in zip(candidates, names, strict=True):
        context = lines[c.line - 1].strip() if c.line - 1 < len(lines) else ""
        item = _lifted(c, uname, context)
        lifted.append(item)
        first, last = walker.position[c.first], walker.position[c.last]
        if c.const_name is not None:
            semi = next(i for i in range(first, len(tokens)) if tokens[i].text == ";")
            edits[first] = (first, "uniform")
            edits[semi] = (semi, f";  {_annotations(item)}")
        else:
            edits[first] = (last, uname)
    moved = len([x for x in lifted if x.function])
    header = [f"// {moved} constants lifted to uniforms by `fxlab lift` from {name}"]
    for item in lifted:
        if item.function is None:
            continue
        where = re.sub(r"\s+", " ", item.context).replace("@", "(at)")[:90]
        header.append(f"/// line {item.line}: {where}")
        header.append(f"uniform {item.type} {item.name} = {item.initializer};  {_annotations(item)}")
    out: list[str] = []
    at = _insert_at(tokens)
    i = 0
    while i < len(tokens):
        if i == at and len(header) > 1:
            out.append("\n".join(header) + "\n\n")
        if i in edits:
            last, replacement = edits[i]
            out.append(replacement)
            i = last + 1
            continue
        out.append(tokens[i].text)
        i += 1
    if at >= len(tokens) and len(header) > 1:
        out.append("\n" + "\n".join(header) + "\n")
    return LiftResult("".join(out), lifted, walker.skipped)
