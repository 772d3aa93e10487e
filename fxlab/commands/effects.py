"""`fxlab start`, `list`, `params`, `graph` and `render`: looking at effects and rendering them."""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from fxlab.app.usage import MAX_FRAMES, finite_float, note_stream, parse_size, whole_number

DEFAULT_EFFECT = "suit"
TONEMAPS = ("clamp", "reinhard", "filmic", "aces")  # fxlab.viewtransform.TONEMAPS (no numpy at start-up)


def cmd_list(args: argparse.Namespace) -> int:
    from fxlab.project import current_project

    project = current_project()
    own, library = project.own_effects(), project.library_effects()
    if not own and not library:
        print(f"no effects found (looked in {', '.join(map(str, project.search_dirs())) or 'no folders'})")
        return 0
    width = max(len(n) for n in [*own, *library])
    if own:
        _list_block(own, width)
    else:
        print(f"no effects in this project (looked in {', '.join(map(str, project.search_dirs()))})")
    if library:
        print(f"\nlibrary: shipped with fxlab ({project.library.effects if project.library else ''}), "
              "used where the project has no effect of the name")
        _list_block(library, width)
    return 0


def _list_block(effects: dict[str, Path], width: int) -> None:
    from fxlab.graph.errors import GraphError
    from fxlab.graph.spec import load_effect_spec
    from fxlab.peer.common import PeerFormatError
    from fxlab.peer.detect import detect
    from fxlab.peer.translate import translate

    for name, folder in effects.items():
        kind = detect(folder)
        try:
            if kind is None:
                desc = load_effect_spec(folder).description
            else:  # a peer-format shader: its format, ISF's CATEGORIES and CREDIT
                peer = translate(folder)
                extra = [f"[{kind}]", *([f"({', '.join(peer.categories)})"] if peer.categories else []),
                         *([f"by {peer.credit}"] if peer.credit else [])]  # fmt: skip
                desc = " ".join([peer.spec.description, *extra]).strip()
        except GraphError:
            desc = "(effect.yaml has errors: run fxlab check)"
        except PeerFormatError:
            desc = f"({kind} shader has errors: run fxlab check)"
        print(f"{name.ljust(width)}  {desc}")


def cmd_params(args: argparse.Namespace) -> int:
    from fxlab.app.opening import open_effect
    from fxlab.runtime.introspect import mark_effect_active

    effect = open_effect(args.effect).effect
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


def cmd_graph(args: argparse.Namespace) -> int:
    from fxlab.app.opening import open_effect
    from fxlab.graph.compile import compile_plan
    from fxlab.graph.dot import plan_to_dot

    effect = open_effect(args.effect).effect
    plan = compile_plan(effect.spec, effect.shader_interfaces(), effect.bool_params())
    if args.dot:
        text = plan_to_dot(plan)
        if args.dot == "-":
            print(text)
        else:
            from fxlab.atomic import atomic_write_text

            atomic_write_text(Path(args.dot), text + "\n")
            print(f"wrote {args.dot}", file=note_stream(args.dot))
        return 0
    print(plan.describe(args.size))
    return 0


def cmd_render(args: argparse.Namespace) -> int:
    import numpy as np

    from fxlab import imageio
    from fxlab.app.opening import open_effect, preset_camera
    from fxlab.runtime.frame import FrameInputs
    from fxlab.runtime.render import render_effect
    from fxlab.runtime.supersample import SupersampleError, supersampled_size
    from fxlab.viewtransform import apply_view

    try:
        supersampled_size(args.size, args.ss)
    except SupersampleError as exc:
        print(f"fxlab render: {exc}", file=sys.stderr)
        return 2
    opened = open_effect(args.effect, args.preset)
    effect, values = opened.effect, opened.values
    if getattr(args, "env", None):
        from fxlab.app.env_override import EnvOverrideError, parse_override, with_environments

        try:
            overrides = {}
            for item in args.env:
                name, sep, file = item.partition("=")
                if not sep or not name or not file:
                    raise EnvOverrideError(f"--env {item!r}: expected RESOURCE=FILE, e.g. --env env=sky.hdr")
                overrides[name] = parse_override(f"--env {name}", file)
            effect = with_environments(effect, overrides)
        except EnvOverrideError as exc:
            print(f"fxlab render: {exc}", file=sys.stderr)
            return 2
    for w in opened.warnings:
        print(f"warning: {w}", file=sys.stderr)
    inputs = FrameInputs(time=args.time, frame=args.frame, camera=preset_camera(effect, opened.preset))
    outcome = render_effect(
        effect, values, args.size, inputs, capture_pass=args.pass_name, frames=args.frames, ss=args.ss
    )
    for w in outcome.warnings[len(effect.warnings) :]:
        print(f"warning: {w}", file=sys.stderr)
    data = outcome.image
    if args.raw:
        imageio.save_npy(args.raw, data.astype(np.float32) if data.dtype != np.uint8 else data)
        print(f"wrote {args.raw} (shape {tuple(data.shape)}, {data.dtype})", file=note_stream(args.raw))
    if args.out or not args.raw:
        out = Path(args.out or f"out/{effect.name}.png")
        if out.suffix.lower() in (".exr", ".npy"):  # the linear image, unmapped
            linear = _to_picture(data, normalize=False, grey_to_rgb=False)
            imageio.save_linear(out, linear)
            print(f"wrote {out} ({linear.shape[1]}x{linear.shape[0]}, linear {linear.dtype})", file=note_stream(out))
            return 0
        image = _to_picture(data, normalize=args.normalize)
        view = _view(args, data)
        if view is not None:
            image = apply_view(image, view)
        imageio.save_png(out, image)
        print(f"wrote {out} ({image.shape[1]}x{image.shape[0]})", file=note_stream(out))
    return 0


def _view(args: argparse.Namespace, data: Any) -> Any:
    """The view transform for the PNG: always for a float output, for a pass's data only when asked."""
    from fxlab.viewtransform import View

    asked = getattr(args, "tonemap", None) is not None or getattr(args, "exposure", None) is not None \
        or getattr(args, "false_colour", False)
    if getattr(args, "normalize", False) or data.dtype.kind != "f" or not (asked or args.pass_name is None):
        return None
    return View(exposure=args.exposure or 0.0, tonemap=args.tonemap or "clamp",
                false_colour=bool(getattr(args, "false_colour", False)))


def _to_picture(data: Any, normalize: bool, grey_to_rgb: bool = True) -> Any:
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
    if arr.shape[-1] == 1 and grey_to_rgb:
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
        ss=1,
    )
    return cmd_render(ns)


def register(sub: Any) -> None:
    """Add start, list, params, graph and render."""

    def add(name: str, func: Callable[[argparse.Namespace], int], help: str) -> argparse.ArgumentParser:
        p: argparse.ArgumentParser = sub.add_parser(name, help=help, description=help)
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

    p = add("graph", cmd_graph, "print an effect's compiled render graph")
    p.add_argument("effect")
    p.add_argument("--size", type=parse_size, default=(1280, 720), help="output size for byte figures")
    p.add_argument("--dot", metavar="FILE", help="write Graphviz instead ('-' for stdout)")

    p = add("render", cmd_render, "render an effect headlessly to PNG (or raw .npy)")
    p.add_argument("effect")
    p.add_argument("--preset", help="preset name of the effect or a path to a preset file")
    p.add_argument("--size", type=parse_size, default=(512, 512), metavar="WxH")
    p.add_argument("--time", type=finite_float, default=0.0)
    p.add_argument("--frame", type=whole_number(0, 2**31 - 1), default=0)
    p.add_argument("--frames", type=whole_number(1, MAX_FRAMES), default=1,
                   help=f"frames to run (for persistent resources), 1..{MAX_FRAMES}")
    p.add_argument("--out", help="PNG path (default out/EFFECT.png); .exr or .npy: the linear image, unmapped")
    p.add_argument("--pass", dest="pass_name", metavar="NAME", help="dump what this pass writes instead")
    p.add_argument("--raw", metavar="FILE.npy", help="write the data unquantised as .npy")
    p.add_argument("--normalize", action="store_true", help="map float data min..max to the PNG range")
    p.add_argument("--ss", type=int, choices=(1, 2, 4), default=1, metavar="N",
                   help="supersample: render at N times the size and average N x N blocks (1, 2 or 4)")
    p.add_argument("--tonemap", choices=TONEMAPS,
                   help="view transform of float data in the PNG: exposure, this tone map, sRGB (default clamp; "
                        "a float output always goes through it, a --pass only when a view option is given)")
    p.add_argument("--exposure", type=finite_float, metavar="STOPS", help="scale float data by 2^STOPS for the PNG")
    p.add_argument("--false-colour", action="store_true",
                   help="PNG of float data in false colour: clipped red, crushed blue, grey elsewhere")
    p.add_argument("--env", action="append", default=[], metavar="RESOURCE=FILE",
                   help="draw the environment cube RESOURCE from an equirect .hdr or .exr file (repeatable)")
