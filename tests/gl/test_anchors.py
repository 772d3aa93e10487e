"""The machine anchors of tools/bench_all.py render what they claim, and the tool reports every part."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from fxlab.runtime.anchors import blinn_phong_reference, measure_anchors, with_anchor
from fxlab.runtime.render import render_effect, shared_context

REPO = Path(__file__).resolve().parents[2]


def _render(name: str, size: tuple[int, int]) -> np.ndarray:
    return with_anchor(name, lambda eff: render_effect(eff, None, size, ctx=shared_context()).image)


def test_fill_writes_its_colour_everywhere() -> None:
    img = _render("fill", (32, 24))
    assert (img.reshape(-1, 4) == [64, 128, 191, 255]).all()


def test_six_light_blinn_phong_matches_numpy() -> None:
    img = _render("blinn_phong", (64, 48))[..., :3].astype(float) / 255.0
    ref = np.clip(blinn_phong_reference((64, 48)), 0.0, 1.0)
    assert np.abs(img - ref).max() <= 2.0 / 255.0
    assert ref.max() > 0.5  # lit, not a black image that would match anything dark


def test_march_reads_the_volume() -> None:
    img = _render("march", (32, 24))
    # blue is tc.z: 1.0 before the march; every step moves it by the fetched distance
    assert img[..., 2].max() < 230
    w, h = 32, 24  # and red/green are no longer the unmarched fract(6 uv)
    u = (np.arange(w) + 0.5) / w
    unmarched = np.broadcast_to(np.modf(u * 6.0)[0] * 255.0, (h, w))
    assert np.abs(img[..., 0] - unmarched).mean() > 1.5  # 0.5 at most from rounding alone


def test_measure_anchors_gives_rates() -> None:
    (fill,) = measure_anchors(shared_context(), (16, 16), frames=1, names=("fill",))
    assert fill.name == "fill" and fill.size == (16, 16) and fill.ms > 0 and fill.mpixel_s > 0


def test_bench_all_json_has_anchors_effects_and_the_reload_split() -> None:
    env = dict(os.environ, EGL_PLATFORM=os.environ.get("EGL_PLATFORM", "surfaceless"))
    cmd = [sys.executable, str(REPO / "tools" / "bench_all.py"), "lookdev", "--scale", "0.05", "--frames", "1",
           "--no-startup", "--no-overhead", "--reload", "lookdev", "--edits", "1", "--json"]
    done = subprocess.run(cmd, cwd=REPO, env=env, capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert [a["name"] for a in result["anchors"]] == ["fill", "blinn_phong", "march"]
    assert [e["effect"] for e in result["effects"]] == ["lookdev"]
    (split,) = result["reload"]
    for setting in ("nopt", "optimised"):
        row = split[setting]
        assert "error" not in row, row
        parts = row["fxlab_ms"] + row["check_compile_ms"] + row["driver_compile_ms"]
        assert abs(parts - row["reload_ms"]) < 1e-6 and row["first_frame_ms"] >= row["jit_ms"] >= 0
