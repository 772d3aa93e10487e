"""`fxlab lift` on a shader fxlab can render: literals ranked by what they do to the image, and a
check that the lifted shader renders bit-identically at its defaults.

A shader with hundreds of literals should not become hundreds of sliders. When the shader is a
peer-format file (Shadertoy, glslViewer, ISF) with no #include, every lifted uniform is nudged
by a quarter of its range and the mean change of a small render measures its visual effect;
the cap keeps the strongest. The same renders compare the original and the lifted shader at
the defaults: lift claims "renders identically" only when every pixel is equal.
"""

from __future__ import annotations

import re
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fxlab.lift.rewrite import LiftResult
from fxlab.params.spec import Value

SIZE = (48, 48)
TIME = 1.0
MAX_MEASURED = 400  # a shader with more candidates is ranked in source order beyond these
_INCLUDE = re.compile(r"^\s*#\s*include\b", re.M)


@dataclass
class Check:
    """What rendering found: the effect of each lifted uniform (None: not measured) and identity."""

    effects: list[float] | None
    identical: bool | None  # None: not rendered (not a peer shader, no GL, or it failed)
    differing: int = 0  # pixels that differ at the defaults
    note: str = ""


def _render(path: Path, values: dict[str, Value] | None = None) -> np.ndarray:
    from fxlab.app.opening import open_effect
    from fxlab.runtime.frame import FrameInputs
    from fxlab.runtime.render import render_effect

    effect = open_effect(path).effect
    return np.asarray(render_effect(effect, values, SIZE, FrameInputs(time=TIME)).image, dtype=np.float64)


def renderable(shader: Path, text: str) -> str:
    """'' when lift can render the shader and its lifted text; else why not."""
    from fxlab.peer.detect import detect

    if (shader.parent / "effect.yaml").exists():
        return "it is a pass of an effect (render the effect to compare)"
    if detect(shader) is None:
        return "not an ISF, Shadertoy or glslViewer file fxlab renders on its own"
    if _INCLUDE.search(text):
        return "it includes other files"
    return ""


def check_lift(shader: Path, original: str, result: LiftResult, measure: bool) -> Check:
    """Render original and lifted at the defaults (and, with `measure`, each uniform nudged)."""
    from fxlab.effects import EffectError
    from fxlab.gl.context import GLUnavailable

    why = renderable(shader, original)
    if why:
        return Check(None, None, note=why)
    try:
        with tempfile.TemporaryDirectory(prefix="fxlab-lift-") as tmp:
            before, after = Path(tmp) / f"original{shader.suffix}", Path(tmp) / f"lifted{shader.suffix}"
            before.write_text(original, encoding="utf-8")
            after.write_text(result.text, encoding="utf-8")
            base = _render(before)
            lifted = _render(after)
            differing = int(np.any(base != lifted, axis=-1).sum())
            effects: list[float] | None = None
            if measure:
                effects = []
                for i, item in enumerate(result.lifted):
                    if i >= MAX_MEASURED:
                        effects.append(0.0)
                        continue
                    step = 0.25 * (item.maximum - item.minimum) or 0.25
                    nudged = tuple(v + step if v + step <= item.maximum else v - step for v in item.value)
                    value: Value = nudged[0] if len(nudged) == 1 else nudged
                    effects.append(float(np.abs(_render(after, {item.name: value}) - lifted).mean()))
            return Check(effects, differing == 0, differing)
    except (EffectError, GLUnavailable, OSError) as exc:
        return Check(None, None, note=f"cannot render it ({_first_line(exc)})")
    except Exception as exc:  # noqa: BLE001 - a shader that fails to build or render is only not checked
        return Check(None, None, note=f"cannot render it ({type(exc).__name__}: {_first_line(exc)})")


def _first_line(exc: BaseException) -> str:
    text = "\n".join(getattr(exc, "messages", [])) or str(exc)
    return text.strip().splitlines()[0] if text.strip() else type(exc).__name__


def identical_subset(shader: Path, original: str, keep: list[int], relift: Callable[..., LiftResult],
                     rounds: int = 3) -> tuple[list[int], list[int]]:  # fmt: skip
    """`keep` less the literals whose uniform changes pixels at the default (found by bisection).

    A uniform is not folded or contracted into fused multiply-adds as the constant was, and a
    ray marcher or a hash can turn that last-bit difference into different pixels; such literals
    stay as written. Returns (kept, dropped); `relift(positions)` lifts just those candidates."""
    with tempfile.TemporaryDirectory(prefix="fxlab-lift-") as tmp:
        before = Path(tmp) / f"original{shader.suffix}"
        before.write_text(original, encoding="utf-8")
        base = _render(before)
        n = 0

        def same(subset: list[int]) -> bool:
            nonlocal n
            n += 1
            path = Path(tmp) / f"try{n}{shader.suffix}"
            path.write_text(relift(subset).text, encoding="utf-8")
            return bool(np.array_equal(_render(path), base))

        def culprits(subset: list[int]) -> list[int]:
            if not subset or same(subset):
                return []
            if len(subset) == 1:
                return subset
            half = len(subset) // 2
            return culprits(subset[:half]) + culprits(subset[half:])

        dropped: list[int] = []
        kept = list(keep)
        for _ in range(rounds):
            bad = culprits(kept)
            if not bad:
                break
            dropped += bad
            kept = [i for i in kept if i not in bad]
        return kept, dropped


def fit_lift(shader: Path, result: LiftResult, cap: int, render: bool, *, lift_all: bool, prefix: str
             ) -> tuple[LiftResult, Check | None, str]:  # fmt: skip
    """The cap, the ranking and the identity check around one lift: (result, check, what was capped)."""
    from fxlab.lift.rewrite import lift_source

    text = shader.read_text(encoding="utf-8")  # lift_file read it within the size limit

    def relift(only: list[int], why: dict[int, str] | None = None) -> LiftResult:
        return lift_source(text, shader.name, lift_all=lift_all, prefix=prefix, only=only, why=why)

    everything = len(result.lifted)
    keep = list(range(everything))
    capped = ""
    if cap and everything > cap:
        ranked = check_lift(shader, text, result, measure=True).effects if render else None
        keep = strongest(ranked, cap) if ranked else keep[:cap]
        how = "largest visual effect" if ranked else "first in the source"
        capped = f"{everything} literals; kept the {cap} with the {how} (--max N, or --all for every one)"
        result = relift(keep)
    if not render:
        return result, None, capped
    checked = check_lift(shader, text, result, measure=False)
    if checked.identical is False:  # leave alone the literals whose uniform changes pixels
        kept, dropped = identical_subset(shader, text, keep, relift)
        result = relift(kept, dict.fromkeys(dropped, "changes pixels as a uniform"))
        checked = check_lift(shader, text, result, measure=False)
    return result, checked, capped


def strongest(effects: list[float], cap: int) -> list[int]:
    """Positions of the `cap` largest effects, in source order (ties keep the earlier literal)."""
    order = sorted(range(len(effects)), key=lambda i: (-effects[i], i))[:cap]
    return sorted(order)
