"""The hair effect in the real window (Xvfb): the strand-count readout and the hair's resource views
(the Marschner tables, one opacity shadow slice out of its RGBA target)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fxlab.effects import load_effect
from fxlab.runtime.executor import Renderer
from tests.ui.test_compare import opened

pytestmark = [pytest.mark.ui, pytest.mark.gl]


def _headless_counts(ctx: Any) -> tuple[int, int]:
    """Strands shown and computed, from the strands pass itself (what tools/bench_hair.py counts)."""
    r = Renderer(ctx, load_effect("hair"), (64, 64), keep=("strands_luna",))
    try:
        pts = np.asarray(r.render(capture=("strands_luna",)).captures["strands_luna"])
    finally:
        r.release()
    return int((pts[:, 0, 3] > 0.5).sum()), int((pts[:, 0, 3] >= 0).sum())


def _crop(window: np.ndarray, rect: list[float]) -> np.ndarray:
    x0, y0, x1, y1 = (int(round(v)) for v in rect)
    return window[y0 + 2 : y1 - 2, x0 + 2 : x1 - 2]


def test_the_strand_counts_and_the_hair_resources_are_shown(xvfb: str, tmp_path: Path, gl_ctx: Any) -> None:
    shown, computed = _headless_counts(gl_ctx)
    assert 1000 < shown < computed <= 8192
    with opened(xvfb, tmp_path, "hair", "--size", "96x96") as client:
        st = client.wait_for(lambda s: s["rendered_frames"] >= 1 and s["readouts"], timeout=120)
        assert st["readouts"] == {"Luna strands shown": str(shown), "Luna strands computed": str(computed),
                                  "Luna segments per strand": "16"}  # fmt: skip
        assert client.call("set", name="beard", value=True)["ok"]
        st = client.wait_for(lambda s: "Mike strands shown" in s["readouts"], timeout=60)
        assert set(st["readouts"]) == {"Mike strands shown", "Mike strands computed", "Mike segments per strand"}
        assert client.call("set", name="beard", value=False)["ok"]
        client.wait_for(lambda s: "Luna strands shown" in s["readouts"], timeout=60)

        views = {}
        shown = (("slice0", "osm1", "red"), ("slice2", "osm1", "blue"), ("mtable", "mTable", "rgb"))
        for name, resource, channel in shown:
            assert client.call("view", resource=resource, channel=channel)["ok"]
            st = client.wait_for(lambda s, r=resource, c=channel: s["viewer"]["resource"] == r
                                 and s["viewer"]["channel"] == c, timeout=30)  # fmt: skip
            client.call("state")  # one more frame: the view is drawn
            views[name] = _crop(client.window(f"hair-{name}"), st["image_rect"]).astype(np.int64)
    for name in ("slice0", "slice2"):  # one slice alone is grey, with structure (the hair's shadow)
        v = views[name]
        assert np.abs(v[..., 0] - v[..., 1]).max() <= 1 and np.abs(v[..., 1] - v[..., 2]).max() <= 1, name
        assert v[..., 0].std() > 5, name
    assert np.abs(views["slice0"] - views["slice2"]).mean() > 2  # two slices, two pictures
    m = views["mtable"]
    assert m.std() > 5 and np.abs(m[..., 0] - m[..., 2]).mean() > 2  # the M table's lobes in colour
