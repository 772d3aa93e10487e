"""The designer's own HDRI through the real window: the Environments section's picker, then a save.

The workbench runs on a copy of tests/gl/data/envprobe, whose output is its environment cube
laid out face by face (+X, -X, +Y, -Y, +Z, -Z), so the face that holds an HDRI's bright spot
shows where the picked file went; the saved preset must render the same headless.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tests.gl.test_env_override import _probe_dirs, _sky_with_spot, _write_exr
from tests.helpers import run_fxlab
from tests.ui.kit import REPO, SHOTS, HookClient, click_rect, launched_workbench

W, H = 192, 32
Bench = tuple[HookClient, Path]


@pytest.fixture(scope="module")
def envbench(xvfb: str, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Bench]:
    SHOTS.mkdir(parents=True, exist_ok=True)
    base = tmp_path_factory.mktemp("environments")
    effect = Path(shutil.copytree(REPO / "tests" / "gl" / "data" / "envprobe", base / "envprobe"))
    _write_exr(effect / "sky.exr", _sky_with_spot(np.array([1.0, 0.0, 0.0]), w=64, radius_deg=10.0))
    _write_exr(effect / "other.exr", _sky_with_spot(np.array([-1.0, 0.0, 0.0]), w=64, radius_deg=10.0))
    np.save(effect / "dirs.npy", _probe_dirs(0))
    (effect / "presets").mkdir()
    with launched_workbench(effect, base, xvfb, f"{W}x{H}", "env_rects", "environments-stderr.txt") as client:
        yield client, effect



def _brightest_face(image: np.ndarray) -> int:
    lum = np.asarray(image, dtype=np.int32)[..., :3].sum(-1)
    return int(np.unravel_index(int(lum.argmax()), lum.shape)[1]) * 6 // lum.shape[1]


def test_a_picked_hdri_fills_the_cube_and_is_saved_with_the_preset(
        envbench: Bench, xdo: Callable[..., None], tmp_path: Path) -> None:
    client, effect = envbench
    assert _brightest_face(client.viewport("environments-01-own")) == 0  # the effect's own sky.exr: +X
    st = client.state()
    click_rect(xdo, st, st["env_rects"]["env"])  # the cube's button opens the HDRI picker
    st = client.wait_for(lambda s: "other.exr" in s["env_picker"])
    client.window("environments-02-picker")
    click_rect(xdo, st, st["env_picker"]["other.exr"])
    client.wait_for(lambda s: s["environments"] == {"env": {"file": "other.exr"}} and not s["broken"], timeout=30)
    picked = client.viewport("environments-03-other")
    assert _brightest_face(picked) == 1  # other.exr's spot: -X

    saved = client.call("save_preset", name="mine")
    assert saved["ok"]
    assert "environments:\n  env: {file: other.exr}\n" in Path(saved["path"]).read_text()
    out = tmp_path / "headless.png"
    res = run_fxlab("render", str(effect), "--preset", saved["path"], "--size", f"{W}x{H}", "--out", str(out))
    assert res.returncode == 0, res.stderr
    assert _brightest_face(np.asarray(Image.open(out).convert("RGB"))) == 1
