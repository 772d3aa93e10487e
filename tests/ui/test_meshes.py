"""The designer's own mesh through the real window: the Meshes section's file picker, a drop, a save.

The workbench runs on a copy of tests/gl/data/meshslot (orthographic, looking down -z), so
the viewport must show the exact silhouette of the tetrahedron the test writes; the preset
saved afterwards must render the same image headless (`fxlab render --preset`).
"""

from __future__ import annotations

import shutil
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tests.helpers import run_fxlab
from tests.mesh_files import silhouette, write_tetra_obj, write_tetra_ply
from tests.ui.kit import REPO, SHOTS, HookClient, click_rect, launched_workbench

N = 128
Bench = tuple[HookClient, Path]


@pytest.fixture(scope="module")
def meshbench(xvfb: str, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Bench]:
    SHOTS.mkdir(parents=True, exist_ok=True)
    base = tmp_path_factory.mktemp("meshes")
    effect = Path(shutil.copytree(REPO / "tests" / "gl" / "data" / "meshslot", base / "meshslot"))
    (effect / "presets").mkdir()
    with launched_workbench(effect, base, xvfb, f"{N}x{N}", "mesh_rects", "meshes-stderr.txt") as client:
        yield client, effect



def _covered(image: np.ndarray) -> np.ndarray:
    return np.asarray(image, dtype=np.int32).sum(axis=2) > 0


def test_a_picked_obj_and_a_dropped_ply_are_drawn_and_saved_with_the_preset(
        meshbench: Bench, xdo: Callable[..., None], tmp_path: Path) -> None:
    client, effect = meshbench
    write_tetra_obj(effect / "tetra.obj")
    want = silhouette(N)
    before = _covered(client.viewport("meshes-01-own"))
    assert (before != want).sum() > 0.15 * N * N  # the effect's own sphere
    st = client.state()
    click_rect(xdo, st, st["mesh_rects"]["model"])  # the slot's button opens the mesh picker
    st = client.wait_for(lambda s: "tetra.obj" in s["mesh_picker"])
    client.window("meshes-02-picker")
    click_rect(xdo, st, st["mesh_picker"]["tetra.obj"])
    client.wait_for(lambda s: s["meshes"] == {"model": "tetra.obj"} and not s["broken"], timeout=30)
    picked = _covered(client.viewport("meshes-03-obj"))
    assert (picked != want).sum() <= N // 4  # the tetrahedron's silhouette, to a few edge pixels

    ply = write_tetra_ply(tmp_path / "mirrored.ply", mirrored=True)  # outside the effect folder: allowed
    assert client.call("drop", paths=[str(ply)])["ok"]  # what glfw's drop callback hands over
    client.wait_for(lambda s: s["meshes"].get("model") == str(ply.resolve()), timeout=30)
    dropped = client.viewport("meshes-04-ply")
    assert (_covered(dropped) != want[:, ::-1]).sum() <= N // 4
    assert client.call("drop", paths=[str(effect / "effect.yaml")])["ok"]  # not a mesh: a warning, nothing lost
    st = client.wait_for(lambda s: any("not a mesh file" in e["text"] for e in s["log"]))
    assert st["meshes"]["model"] == str(ply.resolve())

    saved = client.call("save_preset", name="mine")
    assert saved["ok"]
    assert f"meshes:\n  model: {ply.resolve()}\n" in Path(saved["path"]).read_text()
    out = tmp_path / "headless.png"
    res = run_fxlab("render", str(effect), "--preset", saved["path"], "--size", f"{N}x{N}", "--out", str(out))
    assert res.returncode == 0, res.stderr
    headless = np.asarray(Image.open(out).convert("RGB"), dtype=np.int16)
    assert np.abs(headless - dropped).max() <= 2
