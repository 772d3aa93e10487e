"""`fxlab export` / `fxlab import` as a user runs them: real files, the console script for the main
path and the same entry point (fxlab.cli.main) in-process for the rest, to keep the suite quick."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

from fxlab.cli import main
from fxlab.effects import load_effect
from fxlab.export.common import prepare
from fxlab.presets.model import load_preset
from tests.helpers import run_fxlab
from tests.unit.test_export_common import every_kind_effect, shipped_job


def _no_traceback(stderr: str) -> None:
    assert "Traceback" not in stderr, stderr


def fxlab(capsys: pytest.CaptureFixture[str], *args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    """Run `fxlab ARGS` through its entry point in this process; same result shape as run_fxlab."""
    old = Path.cwd()
    capsys.readouterr()
    try:
        if cwd is not None:
            os.chdir(cwd)
        try:
            code = main(list(args))
        except SystemExit as exc:  # argparse usage errors
            code = int(exc.code or 0)
    finally:
        os.chdir(old)
    out = capsys.readouterr()
    return subprocess.CompletedProcess(list(args), code, out.out, out.err)


def test_export_json_then_import_gives_the_preset_back(tmp_path: Path) -> None:
    out = tmp_path / "look.json"
    done = run_fxlab("export", "lookdev", "--preset", "porcelain", "--to", "json", "--out", str(out))
    assert done.returncode == 0, done.stderr
    assert f"wrote {out}" in done.stdout
    preset = tmp_path / "presets" / "lookdev" / "back.yaml"
    back = run_fxlab("import", str(out), "--effect", "lookdev", "--out", str(preset))
    assert back.returncode == 0, back.stderr
    effect = load_effect("lookdev")
    loaded, issues = load_preset(preset, effect.params, "lookdev", strict=True)
    assert issues == [] and dict(loaded.values) == dict(shipped_job("lookdev", "porcelain").values)
    again = run_fxlab("import", str(out), "--effect", "lookdev", "--out", str(preset))
    assert again.returncode == 2 and "--force" in again.stderr
    assert run_fxlab("import", str(out), "--effect", "lookdev", "--out", str(preset), "--force").returncode == 0


def test_a_preset_out_of_range_or_of_the_wrong_type_is_refused_by_key(tmp_path: Path) -> None:  # console script
    bad = tmp_path / "bad.yaml"
    bad.write_text("effect: lookdev\nversion: 1\nvalues:\n  rimBias: 1.5\n  keyColor: warm\n")
    done = run_fxlab("export", "lookdev", "--preset", str(bad), "--to", "unity", "--out", str(tmp_path / "u"))
    assert done.returncode == 2
    _no_traceback(done.stderr)
    assert f"{bad}:4" in done.stderr and "'rimBias'" in done.stderr and "above the maximum 1.0" in done.stderr
    assert f"{bad}:5" in done.stderr and "'keyColor'" in done.stderr and "vec3" in done.stderr
    assert not (tmp_path / "u").exists()


def test_what_a_format_cannot_hold_is_named_and_strict_fails(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    every_kind_effect(tmp_path / "kinds")
    args = ("export", str(tmp_path / "kinds"), "--to", "unity", "--out", str(tmp_path / "u"))
    done = fxlab(capsys, *args)
    assert done.returncode == 0, done.stderr
    for name in ("rot2", "rot3", "xform", "skew", "weights", "points", "ids"):
        assert f"warning: not expressible in unity, not exported: {name} (" in done.stderr
    assert fxlab(capsys, *args, "--strict").returncode == 1
    godot = fxlab(capsys, "export", str(tmp_path / "kinds"), "--to", "godot", "--out", str(tmp_path / "g"))
    assert "not exported: flags (bvec2)" in godot.stderr and "not exported: skew (mat2x3)" in godot.stderr


def test_every_format_from_the_command_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for fmt in ("glsl", "unity", "godot", "header"):
        done = fxlab(capsys, "export", "iris", "--preset", "hazel", "--to", fmt, cwd=tmp_path)
        assert done.returncode == 0, done.stderr
    assert (tmp_path / "exports/glsl/iris_hazel/effect.yaml").is_file()
    assert (tmp_path / "exports/unity/iris_hazel/iris_hazel.mat").is_file()
    assert (tmp_path / "exports/godot/iris_hazel/iris_hazel.tres").is_file()
    assert (tmp_path / "exports/header/iris_hazel.h").is_file()
    stdout = fxlab(capsys, "export", "iris", "--preset", "hazel", "--to", "json", "--out", "-")
    assert json.loads(stdout.stdout)["preset"] == "hazel"
    for mat, kind in (("exports/unity/iris_hazel/iris_hazel.mat", "unity"),
                      ("exports/godot/iris_hazel/iris_hazel.tres", "godot")):  # fmt: skip
        out = tmp_path / f"back_{kind}.yaml"
        back = fxlab(capsys, "import", mat, "--effect", "iris", "--out", str(out), cwd=tmp_path)
        assert back.returncode == 0, back.stderr
        effect = load_effect("iris")
        loaded, _ = load_preset(out, effect.params, "iris", strict=True)
        expected = dict(prepare(effect, shipped_job("iris", "hazel").values).values)
        if kind == "godot":  # Godot holds no shadow sampler; the export reports it by name
            expected = {k: v for k, v in expected.items() if "Shadow" not in getattr(effect.param(k), "type", "")}
        assert dict(loaded.values) == expected


def test_user_mistakes_end_in_one_clear_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cases = [
        (("export", "lookdevv", "--to", "json"), "Did you mean 'lookdev'"),
        (("export", "lookdev", "--to", "fbx"), "invalid choice: 'fbx'"),
        (("export", "lookdev", "--preset", "porcelian", "--to", "json"), "did you mean 'porcelain'"),
        (("import", str(tmp_path / "x.txt"), "--effect", "lookdev", "--out", str(tmp_path / "p.yaml")),
         "cannot tell the format"),
        (("import", str(tmp_path / "none.json"), "--effect", "lookdev", "--out", str(tmp_path / "p.yaml")),
         "no such file"),
    ]  # fmt: skip
    for args, words in cases:
        done = fxlab(capsys, *args, cwd=tmp_path)
        assert done.returncode == 2, (args, done.stderr)
        _no_traceback(done.stderr)
        assert words in done.stderr, done.stderr
