"""fxlab installed from a built wheel, used from a user project outside the checkout.

The wheel is built from a copy of the sources (so the checkout gets no build/ folder) without
network (`--no-build-isolation`), installed with `--no-deps` into a fresh venv whose
dependencies come from the test environment's site-packages through a .pth path line (that
adds the folder to sys.path without running its .pth files, so the checkout's editable install
stays out). Then, from a temporary project: `fxlab init`, `new`, `list`, `check`, `render` of
a shipped effect, `snapshot --update` and `snapshot`, `export`, and pytest with the plugin —
all against the project's files, and the shipped ones from the wheel's package data.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

pytestmark = pytest.mark.gl

REPO = Path(__file__).resolve().parents[2]
SOURCES = ("pyproject.toml", "setup.py", "MANIFEST.in", "README.md", "fxlab", "effects", "presets")


def _run(cmd: list[str], cwd: Path, timeout: float = 120, **env: str) -> subprocess.CompletedProcess[str]:
    full = {k: v for k, v in os.environ.items() if k not in ("FXLAB_PROJECT", "FXLAB_EFFECTS_PATH", "PYTHONPATH")}
    full.update(EGL_PLATFORM="surfaceless", **env)
    return subprocess.run(cmd, cwd=cwd, env=full, capture_output=True, text=True, timeout=timeout)


def _ok(proc: subprocess.CompletedProcess[str]) -> str:
    assert proc.returncode == 0, f"{proc.args}\n{proc.stdout}\n{proc.stderr}"
    return proc.stdout


@pytest.fixture(scope="module")
def venv(tmp_path_factory: pytest.TempPathFactory) -> Path:
    work = tmp_path_factory.mktemp("wheel")
    src = work / "src"
    src.mkdir()
    for name in SOURCES:
        item = REPO / name
        if item.is_dir():
            shutil.copytree(item, src / name, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info", "_shipped"))
        else:
            shutil.copy(item, src / name)
    dist = work / "dist"
    _ok(_run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation", "-w", str(dist), "."],
             src))
    [wheel] = dist.glob("fxlab-*.whl")
    env = work / "venv"
    _ok(_run([sys.executable, "-m", "venv", "--without-pip", str(env)], work))
    site = Path(subprocess.check_output([str(env / "bin" / "python"), "-c",
                                         "import sysconfig; print(sysconfig.get_path('purelib'))"], text=True).strip())
    (site / "_fxlab_test_deps.pth").write_text(sysconfig.get_path("purelib") + "\n")
    _ok(_run([sys.executable, "-m", "pip", "--python", str(env / "bin" / "python"), "install", "-q", "--no-deps",
              "--no-index", str(wheel)], work))
    return env


def test_a_user_project_uses_its_own_files_and_the_wheels_library(venv: Path, tmp_path: Path) -> None:
    fxlab = str(venv / "bin" / "fxlab")
    game = tmp_path / "game"
    game.mkdir()
    info = json.loads(_ok(_run([fxlab, "info", "--json"], game)))
    package = Path(info["fxlab"]["package"])
    assert package.is_relative_to(venv) and not package.is_relative_to(REPO), package
    assert Path(info["library"]) == package / "_shipped" / "effects"
    assert {"suit", "iris", "lookdev", "indirect", "translucency"} <= set(info["library_effects"])

    _ok(_run([fxlab, "init"], game))
    _ok(_run([fxlab, "new", "glow", "--template", "post"], game))
    listing = _ok(_run([fxlab, "list"], game))
    assert listing.startswith("glow ") and "library: shipped with fxlab" in listing
    assert "glow: ok" in _ok(_run([fxlab, "check"], game))  # the project's effects only

    _ok(_run([fxlab, "render", "suit", "--preset", "chrome", "--size", "96x64", "--out", "suit.png"], game))
    assert (game / "suit.png").stat().st_size > 1000

    blessed = _ok(_run([fxlab, "snapshot", "--update"], game))
    assert (game / "tests" / "golden" / "glow" / "default.png").is_file(), blessed
    assert not (game / "tests" / "golden" / "suit").exists()  # the library's effects are not the project's
    assert "1 passed" in _ok(_run([fxlab, "snapshot"], game))

    _ok(_run([fxlab, "export", "glow", "--preset", "default", "--to", "json", "--out", "glow.json"], game))
    exported = json.loads((game / "glow.json").read_text())
    assert exported["effect"] == "glow"

    tests = _run([str(venv / "bin" / "python"), "-m", "pytest", "-q", "-p", "no:cacheprovider", "tests"], game)
    assert tests.returncode == 0 and "1 passed" in tests.stdout, tests.stdout + tests.stderr
    # a changed shader fails the project's golden test
    frag = game / "effects" / "glow" / "post.frag"
    frag.write_text(frag.read_text().replace("c *= clamp(", "c = vec3(1.0) - c;\n    c *= clamp("))
    failed = _run([str(venv / "bin" / "python"), "-m", "pytest", "-q", "-p", "no:cacheprovider", "tests"], game)
    assert failed.returncode == 1 and "1 failed" in failed.stdout, failed.stdout + failed.stderr


def test_a_project_beside_it_sees_neither_the_others_effects_nor_goldens(venv: Path, tmp_path: Path) -> None:
    fxlab = str(venv / "bin" / "fxlab")
    for side in ("a", "b"):
        (tmp_path / side).mkdir()
        _ok(_run([fxlab, "init"], tmp_path / side))
        _ok(_run([fxlab, "new", f"fx_{side}"], tmp_path / side))
    listing = _ok(_run([fxlab, "list"], tmp_path / "a"))
    assert "fx_a" in listing and "fx_b" not in listing
    refused = _run([fxlab, "render", "fx_b"], tmp_path / "a")
    assert refused.returncode == 2 and "unknown effect 'fx_b'" in refused.stderr
    assert "fx_b" in _ok(_run([fxlab, "--project", str(tmp_path / "b"), "list"], tmp_path / "a"))
