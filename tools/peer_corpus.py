"""How much of a folder of other people's shaders fxlab opens: check, a headless render, ISF inputs.

    EGL_PLATFORM=surfaceless .venv/bin/python tools/peer_corpus.py DIR [--size 128] [--json FILE] [-v]

Every ISF, Shadertoy or glslViewer shader under DIR (found by fxlab.peer.detect; `.vs` files and
include-only files are skipped) is opened like `fxlab check X` (translate, graph, compile every
pass) and rendered at --size² for three frames at TIME 1.0 through fxlab.runtime.render. A render is
"non-blank" when its pixels are finite and not all one colour. For ISF files the JSON header is read
here, independently of the translator, and every INPUT must be a parameter of the right type
(float, int/enum, bool, vec4 colour, vec2 point, texture slot) with the header's DEFAULT, MIN/MAX
and LABEL. ISF files with audio/audioFFT inputs are counted apart (the goal excludes them).

Shares are reported per group: the first folder under DIR (e.g. isf/, glslviewer/, lygia/,
shadertoy/), else the detected format. Each failure gets a class (the first error, with paths,
numbers and names blanked) so the most common classes can be fixed first.
"""



import argparse
import json
import re
import sys
from collections import Counter, defaultdict
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

ISF_TYPES = {"float": ("float",), "long": ("int",), "bool": ("bool",), "event": ("bool",),
             "color": ("vec4",), "point2D": ("vec2",), "image": ("sampler2D",), "audio": ("sampler2D",),
             "audioFFT": ("sampler2D",)}  # fmt: skip


@dataclass
class Outcome:
    path: str
    group: str
    format: str
    audio: bool = False
    checked: bool = False
    rendered: bool = False
    nonblank: bool = False
    inputs_ok: bool | None = None
    failure: str = ""
    klass: str = ""
    detail: list[str] = field(default_factory=list)
    image: Any = field(default=None, repr=False, compare=False)


def failure_class(message: str) -> str:
    """A message with its file paths, numbers and quoted names blanked: failures of one kind look alike."""
    first = message.splitlines()[0] if message else ""
    line = next((ln for ln in message.splitlines() if "error" in ln.lower()), first)
    line = line.split("error:", 1)[-1] if "error:" in line else line
    line = re.sub(r"'[^']*'", "'…'", line)
    line = re.sub(r"\"[^\"]*\"", '"…"', line)
    line = re.sub(r"\b\d+(\.\d+)?\b", "N", line)
    return re.sub(r"\s+", " ", line).strip()[:120]


def isf_header(path: Path) -> dict[str, Any] | None:
    m = re.match(r"\A\s*/\*(.*?)\*/", path.read_text(encoding="utf-8", errors="replace"), re.S)
    try:
        header = json.loads(m.group(1)) if m else None
    except json.JSONDecodeError:
        return None
    return header if isinstance(header, dict) else None


def check_inputs(header: dict[str, Any], params: list[Any]) -> list[str]:
    """What differs between the header's INPUTS and the effect's parameters (empty: all right)."""
    by_name = {p.name: p for p in params}
    wrong = []
    for inp in header.get("INPUTS", []) or []:
        if not isinstance(inp, dict):
            continue
        name, kind = inp.get("NAME"), inp.get("TYPE")
        p = by_name.get(str(name)) or by_name.get(f"{name}_choice")
        if p is None:
            wrong.append(f"input {name} ({kind}) is no parameter")
            continue
        want = ISF_TYPES.get(str(kind), ())
        if p.type not in want:
            wrong.append(f"input {name}: {kind} became {p.type}")
            continue
        if kind == "float":
            for key, got in (("MIN", p.minimum), ("MAX", p.maximum), ("DEFAULT", p.default)):
                v = inp.get(key)
                number = isinstance(v, int | float) and not isinstance(v, bool)
                if number and (got is None or abs(float(got) - float(v)) > 1e-6):
                    if key != "DEFAULT" and inp.get("MIN") == inp.get("MAX"):
                        continue
                    wrong.append(f"input {name}: {key} {v} became {got}")
        elif kind == "long" and isinstance(inp.get("VALUES"), list):
            labels = inp.get("LABELS") or [str(v) for v in inp["VALUES"]]
            if len(p.choices) != len(inp["VALUES"]) or [str(c) for c in p.choices] != [str(x) for x in labels]:
                wrong.append(f"input {name}: choices {list(p.choices)} for labels {labels}")
        elif kind in ("color", "point2D") and isinstance(inp.get("DEFAULT"), list):
            d = [float(x) for x in inp["DEFAULT"]]
            if not isinstance(p.default, tuple) or any(abs(a - b) > 1e-6 for a, b in zip(p.default, d, strict=False)):
                wrong.append(f"input {name}: DEFAULT {d} became {p.default}")
        elif kind == "bool" and "DEFAULT" in inp and bool(inp["DEFAULT"]) != bool(p.default):
            wrong.append(f"input {name}: DEFAULT {inp['DEFAULT']} became {p.default}")
        label = inp.get("LABEL")
        if isinstance(label, str) and label and p.display_label != label:
            wrong.append(f"input {name}: LABEL {label!r} became {p.display_label!r}")
    return wrong


CARD_NAME = ".peer_corpus_card.png"
"""The test card bound to image inputs, written beside the shader (texture paths stay inside its folder)."""


def test_card(folder: Path) -> str:
    """A 256² picture with gradients, rings and edges: what a host would feed a filter, not a flat colour."""
    import numpy as np

    from fxlab import imageio

    path = folder / CARD_NAME
    if not path.exists():
        y, x = (np.mgrid[0:256, 0:256] + 0.5) / 256.0
        r = np.hypot(x - 0.5, y - 0.5)
        img = np.stack([x, y, 0.5 + 0.5 * np.cos(40.0 * r), np.ones_like(x)], axis=-1)
        img[(np.abs(x - 0.3) < 0.08) & (np.abs(y - 0.7) < 0.08)] = (1.0, 1.0, 1.0, 1.0)
        imageio.save_png(path, (np.clip(img, 0, 1) * 255).astype(np.uint8))
    return CARD_NAME


def run_one(path: Path, group: str, fmt: str, size: int, card: bool = True) -> Outcome:
    from fxlab.app.opening import open_effect
    from fxlab.commands.check import check_one
    from fxlab.effects import EffectError
    from fxlab.runtime.frame import FrameInputs
    from fxlab.runtime.render import render_effect

    out = Outcome(str(path), group, fmt)
    header = isf_header(path) if fmt == "isf" else None
    if header:
        inputs = header.get("INPUTS", []) or []
        out.audio = any(isinstance(i, dict) and i.get("TYPE") in ("audio", "audioFFT") for i in inputs)
    try:
        problems, _notes = check_one(str(path), gl=True)
    except Exception as exc:  # noqa: BLE001 - a crash is a failure class of its own
        problems = [f"crash: {type(exc).__name__}: {exc}"]
    if problems:
        out.failure, out.klass, out.detail = "check", failure_class(problems[0]), problems[:3]
        return out
    out.checked = True
    try:
        effect = open_effect(str(path)).effect
        values: dict[str, Any] = {}
        if card:
            values = {p.name: test_card(path.parent) for p in effect.params
                      if p.type == "sampler2D" and not p.texture and not p.hidden}  # fmt: skip
        image = render_effect(effect, values or None, (size, size), FrameInputs(time=1.0), frames=3).image
    except (EffectError, Exception) as exc:  # noqa: BLE001
        msg = "\n".join(getattr(exc, "messages", [])) or f"{type(exc).__name__}: {exc}"
        out.failure, out.klass, out.detail = "render", failure_class(msg), [msg[:2000]]
        return out
    out.rendered = True
    import numpy as np

    data = np.asarray(image, dtype=np.float64)
    out.image = data[..., :4] / (255.0 if image.dtype == np.uint8 else 1.0)
    flat = data.reshape(-1, data.shape[-1])
    out.nonblank = bool(np.isfinite(flat).all() and float(np.ptp(flat[:, :3], axis=0).max()) > 1.0 / 255.0)
    if not out.nonblank:
        out.failure, out.klass = "blank", "render is one colour or not finite"
    if header is not None:
        wrong = check_inputs(header, list(effect.params))
        out.inputs_ok = not wrong
        if wrong and not out.failure:
            out.failure, out.klass, out.detail = "inputs", failure_class(wrong[0]), wrong[:3]
    return out


def find_shaders(root: Path) -> list[tuple[Path, str, str]]:
    from fxlab.peer.detect import detect, tab_files

    found = []
    folders = {p.parent for p in root.rglob("*") if p.is_file()}
    tabbed = {f for f in folders if "image" in tab_files(f)}
    for p in sorted(root.rglob("*")):
        if p.is_dir() and p in tabbed:
            fmt = "shadertoy"
        elif p.is_file() and p.parent not in tabbed and (fmt := detect(p) or "") and p.suffix != ".vs":
            pass
        else:
            continue
        rel = p.relative_to(root)
        group = rel.parts[0] if len(rel.parts) > 1 else fmt
        found.append((p, group, fmt))
    return found


def summarise(outcomes: list[Outcome]) -> list[str]:
    lines = []
    groups: dict[str, list[Outcome]] = defaultdict(list)
    for o in outcomes:
        groups[o.group].append(o)
    for group, items in sorted(groups.items()):
        counted = [o for o in items if not o.audio]
        n = len(counted)

        def share(k: int, total: int = n) -> str:
            return f"{k}/{total} ({100.0 * k / total:.0f}%)" if total else "0/0"

        checked = sum(o.checked for o in counted)
        nonblank = sum(o.nonblank for o in counted)
        line = f"{group}: {len(items)} files"
        if len(counted) != len(items):
            line += f" ({len(items) - len(counted)} with audio inputs, counted apart)"
        line += f"; check {share(checked)}; render non-blank {share(nonblank)}"
        isf = [o for o in counted if o.inputs_ok is not None or o.format == "isf"]
        if isf:
            full = sum(o.checked and o.nonblank and bool(o.inputs_ok) for o in isf)
            line += f"; check + non-blank + inputs right {share(full, len(isf))}"
        lines.append(line)
        audio = [o for o in items if o.audio]
        if audio:
            lines.append(f"  audio files: check {sum(o.checked for o in audio)}/{len(audio)}, "
                         f"non-blank {sum(o.nonblank for o in audio)}/{len(audio)}")  # fmt: skip
        classes = Counter((o.failure, o.klass) for o in items if o.failure)
        for (stage, klass), count in classes.most_common():
            names = [Path(o.path).name for o in items if (o.failure, o.klass) == (stage, klass)]
            lines.append(f"  {count} x {stage}: {klass}  [{', '.join(names[:4])}{', ...' if len(names) > 4 else ''}]")
    return lines


def write_sheet(path: Path, outcomes: list[Outcome], size: int, per_row: int = 8) -> None:
    import numpy as np

    from fxlab import imageio

    rows = max(1, -(-len(outcomes) // per_row))
    sheet = np.zeros((rows * size, per_row * size, 4), dtype=np.float64)
    for i, o in enumerate(outcomes):
        r, c = divmod(i, per_row)
        img = np.asarray(o.image) if o.image.shape[:2] == (size, size) else np.zeros((size, size, 4))
        r = rows - 1 - r  # GL order: the first row goes at the top of the picture
        sheet[r * size:(r + 1) * size, c * size:(c + 1) * size] = img
    sheet[..., 3] = 1.0
    imageio.save_png(path, (np.clip(sheet, 0.0, 1.0) * 255).astype(np.uint8))
    print(f"wrote {path}: " + ", ".join(Path(o.path).name for o in outcomes))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", type=Path)
    ap.add_argument("--size", type=int, default=128)
    ap.add_argument("--json", type=Path, help="write every file's outcome here")
    ap.add_argument("--no-card", action="store_true", help="leave image inputs on the placeholder")
    ap.add_argument("--sheet", type=Path, help="write every render side by side as one PNG, to look at")
    ap.add_argument("-v", "--verbose", action="store_true", help="print each failure's first messages")
    args = ap.parse_args(argv)
    if not args.dir.is_dir():
        print(f"peer_corpus: {args.dir} is not a folder", file=sys.stderr)
        return 2
    outcomes = []
    for path, group, fmt in find_shaders(args.dir):
        o = run_one(path, group, fmt, args.size, card=not args.no_card)
        outcomes.append(o)
        if args.verbose and o.failure:
            detail = " | ".join(d[:300] for d in o.detail)
            print(f"{path.relative_to(args.dir)}: {o.failure}: {detail}", file=sys.stderr)
    for line in summarise(outcomes):
        print(line)
    if args.json:
        rows = [{k: v for k, v in asdict(o).items() if k != "image"} for o in outcomes]
        args.json.write_text(json.dumps(rows, indent=1))
    if args.sheet:
        write_sheet(args.sheet, [o for o in outcomes if o.image is not None], args.size)
    return 0 if outcomes else 1


if __name__ == "__main__":
    sys.exit(main())
