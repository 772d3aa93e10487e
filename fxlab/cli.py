"""The `fxlab` command line.

Every user mistake (unknown effect, broken shader, bad preset, bad graph) ends in a clear
message on stderr and a non-zero exit, never a traceback. Exit codes: 0 ok, 1 a check or
render failed, 2 bad usage or input.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

DEFAULT_EFFECT = "suit"


class CliError(Exception):
    """A user-facing failure: printed as is, exit code attached."""

    def __init__(self, message: str, code: int = 2) -> None:
        super().__init__(message)
        self.code = code


def _user_errors() -> tuple[type[BaseException], ...]:
    from fxlab.atomic import WriteError
    from fxlab.effects import EffectError
    from fxlab.gl.context import GLUnavailable
    from fxlab.graph.errors import GraphError
    from fxlab.presets.model import PresetError
    from fxlab.runtime.executor import RenderError
    from fxlab.yamlio import YamlError

    return (EffectError, GLUnavailable, GraphError, PresetError, RenderError, YamlError, WriteError)


def finite_float(text: str) -> float:
    """A float that is a number: `nan` and `inf` have no place in a frame time."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got '{text}'") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got '{text}'")
    return value


def parse_size(text: str) -> tuple[int, int]:
    try:
        w, _, h = text.lower().partition("x")
        size = (int(w), int(h or w))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must look like 512x512, got '{text}'") from None
    if not (1 <= size[0] <= 16384 and 1 <= size[1] <= 16384):
        raise argparse.ArgumentTypeError(f"size {text} is outside 1..16384")
    return size


# -- commands ---------------------------------------------------------------------------------


def cmd_list(args: argparse.Namespace) -> int:
    from fxlab.effects import list_effects
    from fxlab.graph.errors import GraphError
    from fxlab.graph.spec import load_effect_spec

    effects = list_effects()
    if not effects:
        print("no effects found")
        return 0
    width = max(len(n) for n in effects)
    for name, folder in effects.items():
        try:
            desc = load_effect_spec(folder).description
        except GraphError:
            desc = "(effect.yaml has errors: run fxlab check)"
        print(f"{name.ljust(width)}  {desc}")
    return 0


def cmd_params(args: argparse.Namespace) -> int:
    from fxlab.effects import load_effect
    from fxlab.runtime.introspect import mark_effect_active

    effect = load_effect(args.effect)
    params = effect.params
    note = ""
    if not args.no_gl:
        params, note = mark_effect_active(effect)
    rows = [_param_row(p) for p in params]
    if args.json:
        print(json.dumps({"effect": effect.name, "params": rows, "warnings": effect.warnings, "note": note}, indent=2))
    else:
        for w in effect.warnings:
            print(f"warning: {w}", file=sys.stderr)
        if note:
            print(f"note: {note}", file=sys.stderr)
        _print_param_table(rows)
    return 0


def _param_row(p: Any) -> dict[str, Any]:
    return {
        "name": p.name,
        "type": p.type,
        "array_size": p.array_size,
        "default": list(p.default) if isinstance(p.default, tuple) else p.default,
        "min": p.minimum,
        "max": p.maximum,
        "step": p.step,
        "log": p.log,
        "range_inferred": p.range_inferred,
        "choices": list(p.choices),
        "group": p.group,
        "label": p.display_label,
        "tip": p.tip,
        "widget": str(p.widget),
        "texture": p.texture,
        "hidden": p.hidden,
        "active": p.active,
        "inactive_reason": p.inactive_reason,
        "location": str(p.location) if p.location else None,
        "passes": list(p.passes),
    }


def _print_param_table(rows: list[dict[str, Any]]) -> None:
    header = ("name", "type", "default", "range", "group", "widget", "active")
    table = []
    for r in rows:
        rng = "" if r["min"] is None else f"{r['min']:g}..{r['max']:g}" + (" log" if r["log"] else "")
        if r["range_inferred"] and rng:
            rng += " (inferred)"
        table.append(
            (
                r["name"],
                r["type"],
                _short(r["default"]),
                rng,
                r["group"],
                r["widget"],
                "yes" if r["active"] else "no",
            )
        )
    widths = [
        max(len(h), *(len(str(t[i])) for t in table)) if table else len(h) for i, h in enumerate(header)
    ]
    print("  ".join(h.ljust(w) for h, w in zip(header, widths, strict=True)))
    for t in table:
        print("  ".join(str(c).ljust(w) for c, w in zip(t, widths, strict=True)))


def _short(v: Any) -> str:
    if isinstance(v, list):
        return "(" + ", ".join(f"{x:g}" if isinstance(x, float) else str(x) for x in v) + ")"
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def cmd_check(args: argparse.Namespace) -> int:
    from fxlab.runtime.check import check_effects

    ok = check_effects(args.effects, gl=not args.no_gl, out=sys.stdout)
    return 0 if ok else 1


def cmd_graph(args: argparse.Namespace) -> int:
    from fxlab.effects import load_effect
    from fxlab.graph.compile import compile_plan
    from fxlab.graph.dot import plan_to_dot

    effect = load_effect(args.effect)
    plan = compile_plan(effect.spec, effect.shader_interfaces(), effect.bool_params())
    if args.dot:
        text = plan_to_dot(plan)
        if args.dot == "-":
            print(text)
        else:
            from fxlab.atomic import atomic_write_text, is_stream

            atomic_write_text(Path(args.dot), text + "\n")
            print(f"wrote {args.dot}", file=sys.stderr if is_stream(args.dot) else sys.stdout)
        return 0
    print(plan.describe(args.size))
    return 0


def cmd_render(args: argparse.Namespace) -> int:
    import numpy as np

    from fxlab import imageio
    from fxlab.effects import load_effect
    from fxlab.runtime.frame import FrameInputs
    from fxlab.runtime.render import load_values, render_effect

    effect = load_effect(args.effect)
    values, warnings = load_values(effect, args.preset)
    for w in effect.warnings + warnings:
        print(f"warning: {w}", file=sys.stderr)
    inputs = FrameInputs(time=args.time, frame=args.frame)
    outcome = render_effect(
        effect, values, args.size, inputs, capture_pass=args.pass_name, frames=args.frames
    )
    for w in outcome.warnings[len(effect.warnings) :]:
        print(f"warning: {w}", file=sys.stderr)
    data = outcome.image
    if args.raw:
        imageio.save_npy(args.raw, data.astype(np.float32) if data.dtype != np.uint8 else data)
        print(f"wrote {args.raw} (shape {tuple(data.shape)}, {data.dtype})", file=_note_stream(args.raw))
    if args.out or not args.raw:
        out = Path(args.out or f"out/{effect.name}.png")
        image = _to_picture(data, normalize=args.normalize)
        imageio.save_png(out, image)
        print(f"wrote {out} ({image.shape[1]}x{image.shape[0]})", file=_note_stream(out))
    return 0


def _note_stream(out: str | Path) -> Any:
    """Where to say 'wrote': stderr when the data itself went to stdout or a device."""
    from fxlab.atomic import is_stream

    return sys.stderr if is_stream(out) else sys.stdout


def _to_picture(data: Any, normalize: bool) -> Any:
    """Cube faces and 3d slices side by side; float data optionally mapped min..max to 0..1."""
    import numpy as np

    arr = np.asarray(data)
    if arr.ndim == 4:  # [faces or slices][h][w][c] -> one strip, left to right
        arr = np.concatenate(list(arr), axis=1)
    if normalize and arr.dtype != np.uint8:
        finite = np.isfinite(arr)
        lo = float(arr[finite].min()) if finite.any() else 0.0
        hi = float(arr[finite].max()) if finite.any() else 1.0
        arr = (arr - lo) / (hi - lo) if hi > lo else np.zeros_like(arr)
    if arr.shape[-1] == 1:
        arr = np.repeat(arr, 3, axis=-1)
    return arr


def cmd_start(args: argparse.Namespace) -> int:
    """The README's main job: the workbench where there is a display, a PNG where there is none."""
    effect = args.effect or DEFAULT_EFFECT
    if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
        from fxlab.ui.app import run_workbench, window_problem

        problem = window_problem()
        if problem is None:
            return run_workbench(effect, preset=args.preset)
        print(f"{problem}: rendering headlessly instead of opening the workbench")
    else:
        print("no display: rendering headlessly instead of opening the workbench")
    ns = argparse.Namespace(
        effect=effect,
        preset=args.preset,
        size=(960, 540),
        time=0.0,
        frame=0,
        out=args.out or f"out/{effect}.png",
        raw=None,
        pass_name=None,
        frames=1,
        normalize=False,
    )
    return cmd_render(ns)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="fxlab", description="Live shader workbench: effects, presets, renders."
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    def add(name: str, func: Callable[[argparse.Namespace], int], help: str) -> argparse.ArgumentParser:
        p = sub.add_parser(name, help=help, description=help)
        p.set_defaults(func=func)
        return p

    p = add(
        "start",
        cmd_start,
        "open the workbench on the default effect, or render it to a PNG without a display",
    )
    p.add_argument("effect", nargs="?")
    p.add_argument("--preset")
    p.add_argument("--out")

    add("list", cmd_list, "list effects with a one-line description")

    p = add("params", cmd_params, "list an effect's parameters")
    p.add_argument("effect")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.add_argument("--no-gl", action="store_true", help="skip compiling (active flags stay unknown/true)")

    p = add("check", cmd_check, "compile every shader and validate every preset")
    p.add_argument("effects", nargs="*", help="effects to check (default: all)")
    p.add_argument("--no-gl", action="store_true", help="validate without compiling")

    p = add("graph", cmd_graph, "print an effect's compiled render graph")
    p.add_argument("effect")
    p.add_argument("--size", type=parse_size, default=(1280, 720), help="output size for byte figures")
    p.add_argument("--dot", metavar="FILE", help="write Graphviz instead ('-' for stdout)")

    p = add("render", cmd_render, "render an effect headlessly to PNG (or raw .npy)")
    p.add_argument("effect")
    p.add_argument("--preset", help="preset name of the effect or a path to a preset file")
    p.add_argument("--size", type=parse_size, default=(512, 512), metavar="WxH")
    p.add_argument("--time", type=finite_float, default=0.0)
    p.add_argument("--frame", type=int, default=0)
    p.add_argument("--frames", type=int, default=1, help="frames to run (for persistent resources)")
    p.add_argument("--out", help="PNG path (default out/EFFECT.png)")
    p.add_argument("--pass", dest="pass_name", metavar="NAME", help="dump what this pass writes instead")
    p.add_argument("--raw", metavar="FILE.npy", help="write the data unquantised as .npy")
    p.add_argument("--normalize", action="store_true", help="map float data min..max to the PNG range")

    for extra in _extension_commands():
        extra(sub)
    return parser


def _extension_commands() -> list[Callable[[Any], None]]:
    """Commands that live with their feature (bench, snapshot, export, open...)."""
    found: list[Callable[[Any], None]] = []
    for module in (
        "fxlab.runtime.bench",
        "fxlab.ui.commands",
        "fxlab.testing.commands",
        "fxlab.export.commands",
        "fxlab.lift",
    ):
        try:
            mod = __import__(module, fromlist=["register"])
        except ModuleNotFoundError as exc:
            if exc.name != module:  # a real bug inside the module must not be hidden
                raise
            continue
        register = getattr(mod, "register", None)
        if register is not None:
            found.append(register)
    return found


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    errors = _user_errors() + (CliError,)
    try:
        return int(args.func(args))
    except errors as exc:
        print(f"fxlab {args.command}: {exc}", file=sys.stderr)
        return getattr(exc, "code", 2) if isinstance(exc, CliError) else 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
