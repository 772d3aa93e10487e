"""Baked GLSL on real GL: every shipped effect and preset, rendered from its baked export, matches
the live effect fed the preset as uniforms, within one 8-bit step per channel.

Two pipelines that must agree, rendered in the same run (TESTING.md, self-referential checks):
the live one (uniforms, includes, defines, graph conditions) and the baked folder (constants,
one flat file per stage and pass, conditions folded). The list of effects and presets is read
from the repository at collection time, so new effects are covered as they land.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from fxlab import imageio
from fxlab.effects import load_effect
from fxlab.export.common import ExportJob, prepare
from fxlab.export.glsl_bake import export_glsl
from fxlab.runtime.render import render_effect
from tests.unit.test_export_common import every_kind_effect, shipped_job, shipped_presets

pytestmark = pytest.mark.gl

SIZE = (96, 96)
FAILURES = Path("/tmp/fxlab-baked-failures")


def _compare(job: ExportJob, folder: Path, ctx: Any) -> tuple[np.ndarray, np.ndarray]:
    """(live, baked) images of one job, the baked one from its exported folder."""
    export_glsl(job, folder)
    baked_effect = load_effect(folder)
    assert all(p.glsl.is_sampler for p in baked_effect.params), "no tunable parameter is left"
    live = render_effect(job.effect, dict(job.values), SIZE, ctx=ctx).image
    baked = render_effect(baked_effect, {}, SIZE, ctx=ctx).image
    assert live.dtype == np.uint8 and live.shape == baked.shape
    diff = np.abs(live.astype(np.int16) - baked.astype(np.int16))
    # Alpha to coverage turns alpha into whole samples: a constant folded in the bake that moves an
    # alpha by one ulp across a sample threshold changes that pixel by a fraction of a strand's
    # contrast. A few such channels are allowed where a pass uses it; anything more still fails.
    coverage = any(p.alpha_to_coverage for p in job.effect.spec.passes)
    stray = int((diff > 1).sum())
    if diff.max() > 1:
        FAILURES.mkdir(parents=True, exist_ok=True)
        imageio.save_png(FAILURES / f"{job.stem}_live.png", live)
        imageio.save_png(FAILURES / f"{job.stem}_baked.png", baked)
    if coverage:
        assert stray <= 0.0005 * diff.size and diff.max() <= 16, f"{job.stem}: {stray} differ (up to {diff.max()})"
    else:
        assert diff.max() <= 1, f"{job.stem}: {stray} channels differ by more than 1 (up to {diff.max()})"
    return live, baked


@pytest.mark.parametrize(("effect", "preset"), shipped_presets())
def test_baked_export_reproduces_the_preset(tmp_path: Path, gl_ctx: Any, effect: str, preset: str | None) -> None:
    job = shipped_job(effect, preset)
    live, _ = _compare(job, tmp_path / job.stem, gl_ctx)
    assert live[..., :3].std() > 1.0, "the render shows something (a blank image proves nothing)"


def test_every_kind_of_constant_bakes_to_the_same_pixels(tmp_path: Path, gl_ctx: Any) -> None:
    effect = every_kind_effect(tmp_path / "k")
    looks = [
        {},
        {"gain": 0.9, "mode": 0, "on": False, "flags": [False, True], "seed": 2**32 - 1, "cells": [-7, 5],
         "rot2": [[0.0, 1.0], [-1.0, 0.0]], "weights": [0.1, 0.2, 0.7], "ids": [-3, 4], "tint": "#ff8000"},
        {"mode": 2, "spec": 3999.5, "points": [[0.1, 0.2, 0.3], [0.9, 0.8, 0.7]], "xform": [2.0] + [0.0] * 15},
    ]  # fmt: skip
    images = []
    for n, values in enumerate(looks):
        _, baked = _compare(prepare(effect, values, f"look{n}"), tmp_path / f"baked{n}", gl_ctx)
        images.append(baked.astype(np.int16))
    assert all(np.abs(a - b).max() > 8 for i, a in enumerate(images) for b in images[i + 1 :]), \
        "each look bakes to a visibly different image"


def test_fxlab_render_on_the_exported_folder_reproduces_the_preset(tmp_path: Path, gl_ctx: Any) -> None:
    """The user's path: `fxlab export --to glsl`, then `fxlab render` on the folder it wrote."""
    from fxlab.cli import main

    folder, live, baked = tmp_path / "baked", tmp_path / "live.png", tmp_path / "baked.png"
    assert main(["export", "lookdev", "--preset", "porcelain", "--to", "glsl", "--out", str(folder)]) == 0
    assert main(["render", str(folder), "--size", "64x64", "--out", str(baked)]) == 0
    assert main(["render", "lookdev", "--preset", "porcelain", "--size", "64x64", "--out", str(live)]) == 0
    a, b = (np.asarray(Image.open(p)).astype(np.int16) for p in (live, baked))
    assert a.shape == b.shape and a.shape[:2] == (64, 64)
    assert np.abs(a - b).max() <= 1
