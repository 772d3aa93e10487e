"""`fxlab snapshot` end to end, on a copy of the shipped effects, presets and goldens.

The copy is a temporary project folder (found from the working folder, without a project
file), so editing a shader there is exactly what a designer does in their own repository: the
run must fail for the affected presets only, with diff images that
show where, and pass again after `--update`.
"""

from __future__ import annotations

import json
import os
import pty
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fxlab import imageio

pytestmark = pytest.mark.gl

REPO = Path(__file__).resolve().parents[2]
EFFECTS = ("iris", "lookdev")
VEIN = "vec3(0.7, 0.12, 0.1)"  # the vein colour in iris/eye.frag: only presets with showVeins see it
IRIS_PRESETS = ["default", "hazel"]  # the copy keeps two of the eye's presets: the runs stay short
VEINED = [n for n in IRIS_PRESETS if "showVeins: false" not in (REPO / "presets" / "iris" / f"{n}.yaml").read_text()]
CASES = len(IRIS_PRESETS) + len(list((REPO / "presets" / "lookdev").glob("*.yaml")))


@pytest.fixture
def home(tmp_path: Path) -> Path:
    for name in EFFECTS:
        shutil.copytree(REPO / "effects" / name, tmp_path / "effects" / name)
        shutil.copytree(REPO / "presets" / name, tmp_path / "presets" / name)
        shutil.copytree(REPO / "tests" / "golden" / name, tmp_path / "tests" / "golden" / name)
    for extra in (tmp_path / "presets" / "iris").glob("*.yaml"):
        if extra.stem not in IRIS_PRESETS:
            extra.unlink()
            (tmp_path / "tests" / "golden" / "iris" / f"{extra.stem}.png").unlink()
    manifest = json.loads((REPO / "tests" / "golden" / "manifest.json").read_text())
    manifest["goldens"] = {k: v for k, v in manifest["goldens"].items()
                           if not k.startswith("iris/") or k.removeprefix("iris/") in IRIS_PRESETS}  # fmt: skip
    (tmp_path / "tests" / "golden" / "manifest.json").write_text(json.dumps(manifest, indent=2))
    return tmp_path


def _env(home: Path, **extra: str) -> dict[str, str]:
    env = dict(os.environ, EGL_PLATFORM="surfaceless", **extra)
    env.pop("FXLAB_EFFECTS_PATH", None)
    env.pop("FXLAB_PROJECT", None)
    return env


def snapshot(home: Path, *args: str, **env: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "fxlab.cli", "snapshot", *args], cwd=home, env=_env(home, **env),
                          capture_output=True, text=True, timeout=120)


def _manifest(home: Path) -> dict[str, dict[str, object]]:
    data = json.loads((home / "tests" / "golden" / "manifest.json").read_text())
    return dict(data["goldens"])


def test_clean_copy_passes_quietly(home: Path) -> None:
    run = snapshot(home)
    assert run.returncode == 0, run.stdout + run.stderr
    # not a terminal: no progress, no table, one summary line
    assert run.stdout.splitlines()[-1].startswith(f"snapshot: {CASES} passed, 0 failed, 0 new, 0 advisory")
    assert len(run.stdout.splitlines()) == 1 and run.stderr == ""
    assert not (home / "out" / "snapshot-report").exists()


def test_a_changed_constant_fails_exactly_the_presets_it_affects(home: Path) -> None:
    frag = home / "effects" / "iris" / "eye.frag"
    text = frag.read_text()
    assert text.count(VEIN) == 1
    frag.write_text(text.replace(VEIN, "vec3(0.7, 0.12, 0.6)"))
    # the copy holds only EFFECTS; --update drops manifest entries of effects that are gone
    before = {k: v for k, v in _manifest(home).items() if k.split("/")[0] in EFFECTS}

    run = snapshot(home, "--report", "rep")
    assert run.returncode == 1
    assert f"{CASES - len(VEINED)} passed, {len(VEINED)} failed, 0 new, 0 advisory" in run.stdout
    failed = [ln.split(":")[0] for ln in run.stdout.splitlines() if ln.startswith(("FAILED", "NEW", "ADVISORY"))]
    assert "hazel" not in VEINED and "default" in VEINED
    assert failed == [f"FAILED iris/{n}" for n in VEINED]  # hazel has no veins; lookdev does not include eye.frag

    rep = home / "rep"
    index = (rep / "index.html").read_text()
    assert "iris/default" in index and "iris/hazel" not in index and "lookdev" not in index
    case = rep / "iris" / "default"
    assert {p.name for p in case.iterdir()} == {"actual.png", "expected.png", "diff.png", "heat.png", "metrics.json"}
    actual, expected = (np.rint(imageio.load_image(case / n) * 255).astype(int) for n in ("actual.png", "expected.png"))
    changed = np.any(actual != expected, axis=2)
    diff = imageio.load_image(case / "diff.png")
    heat = np.rint(imageio.load_image(case / "heat.png") * 255).astype(int)
    # the diff lights up exactly the pixels that changed, the heat map marks them in colour
    assert np.array_equal(np.any(diff[..., :3] > 0, axis=2), changed)
    coloured = (heat[..., 0] != heat[..., 1]) | (heat[..., 1] != heat[..., 2])
    assert np.array_equal(coloured, changed)
    # ...and they are veins on the white of the eye: none on the iris in the middle, none off the ball
    h, w = changed.shape
    yy, xx = np.mgrid[0:h, 0:w]
    r = np.hypot(xx - (w - 1) / 2, yy - (h - 1) / 2) / (w / 2)
    assert changed.sum() > 20 and not changed[r < 0.25].any() and not changed[r > 0.9].any()
    # the red channel of the vein colour was unchanged: the difference is in green/blue only
    assert not np.any(actual[..., 0] != expected[..., 0])
    metrics = json.loads((case / "metrics.json").read_text())
    assert metrics["status"] == "failed" and metrics["metrics"]["differing_pixels"] == int(changed.sum())
    assert metrics["tolerance"] == {"channel": 2, "share": 0.9995, "max": 32, "rms": 1.0}

    update = snapshot(home, "--update")
    assert update.returncode == 0, update.stdout + update.stderr
    assert "updated" in update.stdout and "iris/default.png" in update.stdout
    after = _manifest(home)
    assert [k for k in before if before[k]["sha256"] != after[k]["sha256"]] == [f"iris/{n}" for n in VEINED]
    again = snapshot(home)
    assert again.returncode == 0 and f"{CASES} passed" in again.stdout


def test_missing_golden_fails_and_writes_the_candidate_stale_ones_are_pruned(home: Path) -> None:
    golden = home / "tests" / "golden" / "lookdev" / "porcelain.png"
    blessed = imageio.load_image(golden)
    golden.unlink()
    stale = home / "tests" / "golden" / "lookdev" / "renamed.png"
    shutil.copy(home / "tests" / "golden" / "lookdev" / "default.png", stale)

    run = snapshot(home)
    assert run.returncode == 1
    assert "NEW lookdev/porcelain" in run.stdout and f"{CASES - 1} passed, 0 failed, 1 new" in run.stdout
    assert f"golden stale (no preset renders it; --update removes it): {stale}" in run.stdout
    candidate = home / "out" / "snapshot-report" / "lookdev" / "porcelain" / "actual.png"
    assert np.array_equal(imageio.load_image(candidate), blessed)
    assert "report: out/snapshot-report/index.html" in run.stdout

    update = snapshot(home, "--update", "lookdev")
    assert update.returncode == 0 and f"golden removed: {stale}" in update.stdout
    assert golden.is_file() and not stale.exists()
    assert np.array_equal(imageio.load_image(golden), blessed)
    assert "lookdev/renamed" not in _manifest(home)


def test_terminal_shows_progress_and_a_summary_table(home: Path) -> None:
    main, child = pty.openpty()
    proc = subprocess.Popen([sys.executable, "-m", "fxlab.cli", "snapshot", "--jobs", "2"], cwd=home,
                            env=_env(home), stdin=child, stdout=child, stderr=child)
    os.close(child)
    chunks = []
    while True:
        try:
            data = os.read(main, 4096)
        except OSError:  # the child closed the terminal
            break
        if not data:
            break
        chunks.append(data)
    os.close(main)
    assert proc.wait(timeout=120) == 0
    text = b"".join(chunks).decode()
    assert f"[{CASES}/{CASES}]" in text and "elapsed" in text and "left" in text and "\r" in text
    table = [ln.split() for ln in text.replace("\r\x1b[K", "\n").splitlines() if ln.strip()]
    assert ["effect", "passed", "failed", "new", "advisory"] in table
    assert ["iris", str(len(IRIS_PRESETS)), "0", "0", "0"] in table and ["total", str(CASES), "0", "0", "0"] in table


def _softpipe_available() -> bool:
    code = "from fxlab.runtime.render import shared_context as s; print(s().info['GL_RENDERER'])"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                         env=dict(os.environ, GALLIUM_DRIVER="softpipe", EGL_PLATFORM="surfaceless"))
    return out.returncode == 0 and "softpipe" in out.stdout


def test_another_rasterizer_is_advisory_and_may_not_bless_without_force(home: Path) -> None:
    if not _softpipe_available():
        pytest.skip("Mesa softpipe is not installed here: no second rasterizer to compare with")
    run = snapshot(home, GALLIUM_DRIVER="softpipe")
    # softpipe filters textures differently (lookdev's checker; the eye's shadow map, cube and vein
    # map): those cases are outside the gates there, which is advisory, never a failure
    assert run.returncode == 0, run.stdout + run.stderr
    assert "ADVISORY lookdev/default" in run.stdout and " 0 failed" in run.stdout
    assert "ADVISORY lookdev/porcelain" not in run.stdout
    assert "this run is on softpipe" in run.stdout

    refused = snapshot(home, "--update", GALLIUM_DRIVER="softpipe")
    assert refused.returncode == 2 and "refusing to update goldens" in refused.stderr
    assert "--force" in refused.stderr

    forced = snapshot(home, "--update", "--force", "lookdev", GALLIUM_DRIVER="softpipe")
    assert forced.returncode == 0 and "blessed with --force" in forced.stdout
    record = _manifest(home)["lookdev/default"]
    assert record["renderer"] == "softpipe"
    # back on llvmpipe, the reference rasterizer, a golden blessed elsewhere still binds...
    back = snapshot(home)
    assert back.returncode == 1 and "FAILED lookdev/default" in back.stdout
    assert "golden blessed on softpipe" in back.stdout
    # ...unless the run accepts that renderer, and then the summary says what was not compared
    accepted = snapshot(home, "--accept-renderer")
    assert accepted.returncode == 0 and "ADVISORY lookdev/default" in accepted.stdout
    assert "not really compared" in accepted.stdout


def test_usage_mistakes_end_in_a_message(home: Path) -> None:
    run = snapshot(home, "irsi")
    assert run.returncode == 2 and "unknown effect 'irsi'" in run.stderr and "Did you mean 'iris'" in run.stderr
    assert "Traceback" not in run.stderr
    bad = snapshot(home, "--jobs", "x")
    assert bad.returncode == 2 and "--jobs takes a whole number" in bad.stderr
    for value in ("soon", "-1", "nan"):
        bad = snapshot(home, "--timeout", value)
        assert bad.returncode == 2 and "--timeout" in bad.stderr and "Traceback" not in bad.stderr, value
    (home / "tests" / "golden" / "manifest.json").write_text("{ nope")
    broken = snapshot(home)
    assert broken.returncode == 2 and "manifest.json:1: not valid JSON" in broken.stderr


def test_a_manifest_naming_another_renderer_cannot_turn_failures_green(home: Path) -> None:
    """Editing manifest.json to name a GPU must not make a broken golden pass on llvmpipe (#17.7)."""
    path = home / "tests" / "golden" / "manifest.json"
    data = json.loads(path.read_text())
    gpu = {"renderer": "NVIDIA GeForce RTX 4090/PCIe/SSE2", "version": "4.6.0 NVIDIA 550.54", "mesa": None}
    data["reference"] = gpu
    for record in data["goldens"].values():
        record.update(gpu)
    path.write_text(json.dumps(data))
    golden = home / "tests" / "golden" / "lookdev" / "default.png"
    imageio.save_png(golden, 1.0 - imageio.load_image(golden))
    run = snapshot(home, "lookdev")
    assert run.returncode == 1, run.stdout + run.stderr
    assert "FAILED lookdev/default" in run.stdout and "golden blessed on NVIDIA" in run.stdout
    accepted = snapshot(home, "lookdev", "--accept-renderer")
    assert accepted.returncode == 0, accepted.stdout + accepted.stderr
    assert "ADVISORY lookdev/default" in accepted.stdout
    summary = next(ln for ln in accepted.stdout.splitlines() if ln.startswith("snapshot:"))
    assert "2 of 2 not really compared" in summary
