"""`fxlab distmap` through the installed console script: output, refusals, exit codes."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
from PIL import Image

from fxlab.commands.distmap import ProgressBar
from fxlab.distmap.build import build_volume
from fxlab.distmap.heightmap import load_heightmap
from tests.helpers import run_fxlab


def _png16(path: Path, n: int = 24) -> Path:
    y, x = np.mgrid[0:n, 0:n] / n
    h = 0.5 + 0.4 * np.sin(2 * np.pi * x) * np.cos(2 * np.pi * y)
    Image.fromarray(np.rint(h * 65535).astype(np.uint16)).save(path)
    return path


def test_builds_the_volume_of_a_16_bit_heightmap(tmp_path: Path) -> None:
    src = _png16(tmp_path / "h.png")
    out = tmp_path / "v.npy"
    r = run_fxlab("distmap", str(src), "--depth", "8", "--tile", "--check", "-o", str(out))
    assert r.returncode == 0, r.stderr
    assert "24x24x8 volume (Danielsson, tiled)" in r.stdout and "against the exact EDT: max" in r.stdout
    vol = np.load(out)
    assert vol.dtype == np.float32 and vol.shape == (8, 24, 24)
    np.testing.assert_array_equal(vol, build_volume(load_heightmap(src), 8, tile=True))
    exact = tmp_path / "e.npy"
    assert run_fxlab("distmap", str(src), "-D", "8", "--exact", "-o", str(exact)).returncode == 0
    np.testing.assert_array_equal(np.load(exact), build_volume(load_heightmap(src), 8, exact=True))


def test_a_generator_can_stand_in_for_the_file(tmp_path: Path) -> None:
    r = run_fxlab("distmap", "--generator", "rivets", "--size", "32", "-o", str(tmp_path / "r.npy"), "-q")
    assert r.returncode == 0, r.stderr
    assert np.load(tmp_path / "r.npy").shape == (16, 32, 32)


def test_refusals_exit_2_with_a_message_and_keep_files(tmp_path: Path) -> None:
    out = tmp_path / "v.npy"
    out.write_bytes(b"keep me")
    src = _png16(tmp_path / "h.png")
    for args, words in (
        ((str(src), "-o", str(out)), "pass --force"),
        ((str(tmp_path / "missing.png"), "-o", str(tmp_path / "n.npy")), "missing.png"),
        ((str(src), "-D", "1", "-o", str(tmp_path / "n.npy")), "depth D"),
        ((str(src), "-o", str(tmp_path / "n.png")), ".npy"),
        (("-o", str(tmp_path / "n.npy")), "heightmap file"),
    ):
        r = run_fxlab("distmap", *args)
        assert r.returncode == 2 and words in r.stderr and "Traceback" not in r.stderr, (args, r.stderr)
    assert out.read_bytes() == b"keep me"
    assert not (tmp_path / "n.npy").exists()
    assert run_fxlab("distmap", str(src), "-o", str(out), "--force").returncode == 0
    assert np.load(out).shape == (16, 24, 24)


def test_progress_bar_waits_for_a_second_then_draws_each_percent_once() -> None:
    quick = io.StringIO()
    bar = ProgressBar("x", quick, after=60.0)
    for k in range(1, 101):
        bar(k, 100)
    assert quick.getvalue() == "", "a build under the threshold shows nothing"
    slow = io.StringIO()
    bar = ProgressBar("x", slow, after=0.0)
    for k in range(1, 201):
        bar(k, 200)
    frames = slow.getvalue().split("\r")[1:]
    assert len(frames) == 101 and frames[-1].endswith("\n") and "100%" in frames[-1]
