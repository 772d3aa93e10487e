"""Manifest rules without GL: who may bless, when a comparison binds, and that crashes always fail."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from fxlab import imageio
from fxlab.testing.compare import SnapshotSettingsError, Tolerance
from fxlab.testing.golden import bless, judge
from fxlab.testing.manifest import Blessing, Manifest
from fxlab.testing.runner import Rendered

LLVMPIPE = {"renderer": "llvmpipe (LLVM 15.0.6, 256 bits)", "version": "4.5 (Core Profile) Mesa 22.3.6",
            "mesa": "22.3.6"}
NEWER_MESA = dict(LLVMPIPE, version="4.5 (Core Profile) Mesa 24.0.1", mesa="24.0.1")
GPU = {"renderer": "NVIDIA GeForce RTX 4090/PCIe/SSE2", "version": "4.6.0 NVIDIA 550.54", "mesa": None}


def _image(value: int) -> np.ndarray:
    img = np.full((8, 8, 4), value, dtype=np.uint8)
    img[..., 3] = 255
    return img


def _blessed(tmp_path: Path, renderer: dict[str, str | None]) -> Manifest:
    manifest = Manifest(tmp_path)
    outcome = judge("fx/p", Rendered("fx/p", _image(100), renderer=renderer), tmp_path / "fx" / "p.png",
                    Tolerance(), manifest)
    assert outcome.status == "new" and outcome.failing
    bless(outcome, manifest, {"size": [8, 8]})
    manifest.save()
    return Manifest(tmp_path)


def test_a_new_set_is_blessed_only_on_llvmpipe(tmp_path: Path) -> None:
    empty = Manifest(tmp_path)
    assert empty.may_bless(Blessing.from_info(LLVMPIPE)) == (True, "")
    allowed, why = empty.may_bless(Blessing.from_info(GPU))
    assert not allowed and "reference rasterizer (llvmpipe)" in why and "NVIDIA" in why


def test_comparisons_bind_only_on_the_blessing_renderer(tmp_path: Path) -> None:
    manifest = _blessed(tmp_path, LLVMPIPE)
    assert manifest.binding("fx/p", Blessing.from_info(LLVMPIPE)) == (True, "")
    binding, why = manifest.binding("fx/p", Blessing.from_info(GPU))
    assert not binding and "golden blessed on llvmpipe (LLVM 15.0.6, 256 bits), Mesa 22.3.6" in why
    # another llvmpipe is the reference rasterizer: it binds, with a note, unless accepted
    binding, why = manifest.binding("fx/p", Blessing.from_info(NEWER_MESA))
    assert binding and "compared strictly" in why and "Mesa 24.0.1" in why
    assert not manifest.may_bless(Blessing.from_info(NEWER_MESA))[0]  # a Mesa upgrade needs --force
    record = json.loads((tmp_path / "manifest.json").read_text())["goldens"]["fx/p"]
    assert record["renderer"] == LLVMPIPE["renderer"] and record["mesa"] == "22.3.6" and record["size"] == [8, 8]


def test_differences_are_advisory_elsewhere_but_crashes_always_fail(tmp_path: Path) -> None:
    manifest = _blessed(tmp_path, LLVMPIPE)
    golden = tmp_path / "fx" / "p.png"
    on_gpu = judge("fx/p", Rendered("fx/p", _image(140), renderer=GPU), golden, Tolerance(), manifest)
    assert on_gpu.status == "advisory" and not on_gpu.failing and "NVIDIA" in on_gpu.advisory
    here = judge("fx/p", Rendered("fx/p", _image(140), renderer=LLVMPIPE), golden, Tolerance(), manifest)
    assert here.status == "failed"
    crashed = judge("fx/p", Rendered("fx/p", None, error="pass 'main': shader build failed", renderer=GPU),
                    golden, Tolerance(), manifest)
    assert crashed.status == "failed" and "shader build failed" in crashed.reasons[0]


def test_a_golden_replaced_by_hand_gets_a_note(tmp_path: Path) -> None:
    manifest = _blessed(tmp_path, LLVMPIPE)
    golden = tmp_path / "fx" / "p.png"
    imageio.save_png(golden, _image(101))
    outcome = judge("fx/p", Rendered("fx/p", _image(101), renderer=LLVMPIPE), golden, Tolerance(), manifest)
    assert outcome.status == "passed" and "replaced by hand" in outcome.notes[0]


def test_unreadable_manifests_are_clear_errors(tmp_path: Path) -> None:
    (tmp_path / "manifest.json").write_text('{"goldens": {}, "format": 1,\n oops}')
    with pytest.raises(SnapshotSettingsError, match=r"manifest.json:2: not valid JSON"):
        Manifest(tmp_path)
    (tmp_path / "manifest.json").write_text('{"format": 9, "goldens": {}}')
    with pytest.raises(SnapshotSettingsError, match="format 9 is newer"):
        Manifest(tmp_path)


def _bless_one(folder: str, key: str) -> None:
    import time

    with Manifest.updating(Path(folder)) as manifest:
        png = Path(folder) / f"{key}.png"
        png.parent.mkdir(parents=True, exist_ok=True)
        imageio.save_png(png, _image(7))
        time.sleep(0.05)  # widen the window between reading and saving the manifest
        manifest.record(key, png, Blessing.from_info(LLVMPIPE), {})


def test_parallel_blessings_into_one_folder_keep_every_record(tmp_path: Path) -> None:
    # pytest-xdist workers bless goldens into one folder at the same time: none may lose another's record
    import multiprocessing

    keys = [f"fx/p{i}" for i in range(6)]
    context = multiprocessing.get_context("spawn")
    procs = [context.Process(target=_bless_one, args=(str(tmp_path), k)) for k in keys]
    for p in procs:
        p.start()
    for p in procs:
        p.join(30)
    assert [p.exitcode for p in procs] == [0] * len(keys)
    assert sorted(Manifest(tmp_path).goldens) == keys
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fx", "manifest.json"]  # no lock file left


def test_a_foreign_manifest_fails_on_the_reference_rasterizer_unless_accepted(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A manifest naming another renderer must not turn every failure into an advisory (#17.7)."""
    monkeypatch.delenv("FXLAB_ACCEPT_RENDERER", raising=False)
    manifest = _blessed(tmp_path, GPU)
    golden = tmp_path / "fx" / "p.png"
    here = judge("fx/p", Rendered("fx/p", _image(140), renderer=LLVMPIPE), golden, Tolerance(), manifest)
    assert here.status == "failed" and here.failing and here.binding
    assert any("golden blessed on NVIDIA" in n for n in here.notes)
    manifest.accept_renderer = True
    accepted = judge("fx/p", Rendered("fx/p", _image(140), renderer=LLVMPIPE), golden, Tolerance(), manifest)
    assert accepted.status == "advisory" and not accepted.failing and not accepted.binding
    monkeypatch.setenv("FXLAB_ACCEPT_RENDERER", "1")
    assert Manifest(tmp_path).accept_renderer
