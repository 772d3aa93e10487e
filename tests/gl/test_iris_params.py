"""Every slider of the eye moves the image (TESTING.md: catches uniforms the compiler dropped or
that were never wired). Each parameter is pushed to the far end of its range on one reused
renderer and the HDR target and the tone-mapped output are compared with the defaults' render;
the HDR target must stay finite there.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from fxlab.params.spec import ParamSpec, Value
from fxlab.runtime.executor import Renderer

pytestmark = pytest.mark.gl

# Parameters that only act together with another one: the other is set for both renders.
# The sclera's highlight lobe shows only once the gaze turns the iris away from the highlights;
# the lids follow only a gaze that looks up or down.
NEEDS: dict[str, dict[str, Value]] = {"irisMapPupil": {"useIrisMap": True}, "scleraSpecular": {"gaze": (45.0, 0.0)},
                                      "scleraExponent": {"gaze": (45.0, 0.0)},
                                      "lidFollow": {"gaze": (0.0, -20.0)}}  # fmt: skip
# samplers the graph binds, not sliders
GRAPH_BOUND = {"shadowMap", "envMap", "veinMap", "irisPatternMap", "shadowBakeMap"}
# A speed switch whose result equals the exact path's (tests/gl/test_iris.py checks that instead).
SAME_IMAGE = {"pcfEarlyOut"}


def _far(p: ParamSpec) -> Value:
    if p.type == "bool":
        return not p.default
    if p.choices:
        return 1 if p.default == 0 else 0
    lo, hi = p.minimum, p.maximum
    assert lo is not None and hi is not None, p.name
    if isinstance(p.default, tuple):
        return tuple(float(hi) if abs(float(d) - float(hi)) > 1e-6 else float(lo) for d in p.default)
    assert isinstance(p.default, int | float)
    return float(hi) if abs(float(p.default) - float(hi)) > 1e-6 else float(lo)


def test_every_parameter_moves_the_image(gl_ctx: Any) -> None:
    effect = load_effect("iris")
    renderer = Renderer(gl_ctx, effect, (96, 96))
    try:
        def frame(values: dict[str, Value]) -> tuple[np.ndarray, np.ndarray]:
            renderer.render(values)
            return renderer.read("hdr").copy(), renderer.output_image().copy()

        bases: dict[str, tuple[np.ndarray, np.ndarray]] = {}

        def base_for(values: dict[str, Value]) -> tuple[np.ndarray, np.ndarray]:
            key = repr(sorted(values.items()))
            if key not in bases:
                bases[key] = frame(values)
            return bases[key]

        still = []
        tried = []
        broken = []  # NaN or Inf in the HDR target at the far end of a range
        for p in effect.params:
            if p.name in GRAPH_BOUND | SAME_IMAGE:
                continue
            if p.glsl.is_sampler:  # the iris texture slot: another picture must change the iris
                base = base_for({"useIrisMap": True})
                moved = frame({"useIrisMap": True, p.name: "../suit/textures/color.png"})
            else:
                extra = NEEDS.get(p.name, {})
                base = base_for(dict(extra))
                moved = frame({**extra, p.name: _far(p)})
            tried.append(p.name)
            if not np.isfinite(moved[0]).all():
                broken.append(p.name)
            if p.minimum is not None and p.maximum is not None and not p.choices and p.type != "bool":
                for end in (p.minimum, p.maximum):  # both ends of every range stay finite
                    value = tuple(float(end) for _ in p.default) if isinstance(p.default, tuple) else float(end)
                    if not np.isfinite(frame({**NEEDS.get(p.name, {}), p.name: value})[0]).all():
                        broken.append(f"{p.name}={end}")
            if all(np.array_equal(a, b) for a, b in zip(base, moved, strict=True)):
                still.append(p.name)
        assert len(tried) >= 45
        assert still == [] and broken == []
    finally:
        renderer.release()
