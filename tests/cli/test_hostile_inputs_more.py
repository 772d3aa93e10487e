"""A second round of hostile inputs (#17), beyond the first list: numbers a 32-bit float cannot
hold, files that are FIFOs, and symbolic links that lead back to themselves. Each ends in a
message and no traceback, with nothing written that should not be."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from tests.cli.test_hostile_inputs import FLAT, flat_effect, refused, snapshot
from tests.helpers import REPO, run_fxlab


@pytest.mark.gl
def test_a_time_or_camera_beyond_float32_is_refused_not_cast_to_inf(tmp_path: Path) -> None:
    effect = flat_effect(tmp_path / "fx")
    refused(run_fxlab("render", str(effect), "--time", "1e308", "--out", str(tmp_path / "a.png")),
            "--time", "beyond the range of a 32-bit float")
    (tmp_path / "far.yaml").write_text("effect: fx\nversion: 1\ncamera: {distance: 1e300, target: [.nan, 0, 0]}\n"
                                       "values: {}\n")  # fmt: skip
    res = run_fxlab("render", str(effect), "--preset", str(tmp_path / "far.yaml"), "--out", str(tmp_path / "b.png"))
    refused(res, "far.yaml:3", "camera.distance must be a number (finite",
            "camera.target must be a list of 3 numbers (finite")
    assert "RuntimeWarning" not in res.stderr
    assert not (tmp_path / "a.png").exists() and not (tmp_path / "b.png").exists()


def test_sweep_times_must_be_finite_float32(tmp_path: Path) -> None:
    for extra in (["--vary", "time=0..1e300:2"], ["--vary", "time=0,1", "--time", "nan"],
                  ["--vary", "time=0,1", "--camera", "yaw=1e300"]):  # fmt: skip
        res = run_fxlab("sweep", "lookdev", *extra, "--size", "16x16", "--out", str(tmp_path / "sw"))
        refused(res)
        assert "finite" in res.stderr or "32-bit float" in res.stderr, res.stderr
        assert not (tmp_path / "sw").exists()


@pytest.mark.gl
def test_a_texture_that_is_a_fifo_is_refused_instead_of_blocking(tmp_path: Path) -> None:
    effect = shutil.copytree(REPO / "effects" / "lookdev", tmp_path / "lk")
    os.mkfifo(effect / "textures" / "pipe.png")
    (tmp_path / "p.yaml").write_text("effect: lookdev\nversion: 1\nvalues:\n  albedoMap: textures/pipe.png\n")
    res = run_fxlab("render", str(effect), "--preset", str(tmp_path / "p.yaml"), "--size", "16x16",
                    "--out", str(tmp_path / "a.png"), timeout=60)  # opening the FIFO blocked forever  # fmt: skip
    assert res.returncode == 0, res.stderr
    assert "pipe.png is a FIFO, not a regular file" in res.stderr and "using a placeholder" in res.stderr
    os.mkfifo(tmp_path / "height.png")
    refused(run_fxlab("distmap", str(tmp_path / "height.png"), "--out", str(tmp_path / "d.npy"), timeout=60),
            "height.png is a FIFO, not a regular file")


def test_symlink_loops_are_messages(tmp_path: Path) -> None:
    frag = FLAT.replace("void main", '#include "loop.glsl"\nvoid main', 1)
    effect = flat_effect(tmp_path / "fx", files={"main.frag": frag})
    (effect / "loop.glsl").symlink_to("loop.glsl")
    before = snapshot(effect)
    refused(run_fxlab("graph", str(effect)), "Symlink loop", "loop.glsl")
    presets = flat_effect(tmp_path / "fx2")
    (presets / "presets").symlink_to("presets")
    refused(run_fxlab("check", str(presets)), "Symlink loop", "presets")
    assert snapshot(effect) == before


def test_a_uniform_array_of_a_hundred_million_is_skipped_not_built(tmp_path: Path) -> None:
    frag = FLAT.replace("out vec4", "uniform float huge[100000000]; // @range(0, 1)\nout vec4", 1)
    effect = flat_effect(tmp_path / "fx", files={"main.frag": frag})
    res = run_fxlab("params", str(effect), timeout=60)  # it used to build 10^8 defaults: minutes, gigabytes
    assert res.returncode == 0 and "Traceback" not in res.stderr, res.stderr
    assert "the uniform array is 100,000,000 elements, over the limit of 16,384" in res.stderr
    assert "FXLAB_MAX_UNIFORM_ARRAY" in res.stderr and "huge" not in res.stdout
