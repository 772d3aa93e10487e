"""The pytest plugin, as a studio uses it: their own effect in their own folder, pytest alone.

Each run is a fresh pytest in a subprocess (pytester), so the plugin is found through its
`pytest11` entry point exactly as in a user's environment.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

pytestmark = pytest.mark.gl
pytest_plugins = ["pytester"]

FRAG = """\
in vec2 v_uv;
out vec4 fragColor;
uniform vec3 tint = vec3(1.0, 0.5, 0.2);  // @color
uniform float rings = 6.0;                // @range(1, 20)
void main() {
    float r = length(v_uv - 0.5);
    fragColor = vec4(tint * (0.5 + 0.5 * cos(r * rings * 6.2831853)), 1.0);
}
"""

TEST = """\
def test_warm(fxlab_snapshot):
    fxlab_snapshot.check("fx/rings", "warm")


def test_defaults_at_a_chosen_size(fxlab_snapshot):
    image = fxlab_snapshot.render("fx/rings", size=(24, 16))
    assert image.shape == (16, 24, 4)
    fxlab_snapshot.assert_matches(image, "rings/small")
"""


@pytest.fixture
def project(pytester: pytest.Pytester) -> pytest.Pytester:
    fx = pytester.path / "fx" / "rings"
    (fx / "presets").mkdir(parents=True)
    (fx / "effect.yaml").write_text("description: rings\nsnapshot:\n  size: 48\npasses:\n"
                                    "  - name: main\n    fragment: rings.frag\n")
    (fx / "rings.frag").write_text(FRAG)
    (fx / "presets" / "warm.yaml").write_text("effect: rings\nversion: 1\nvalues:\n  rings: 3.0\n")
    pytester.makepyfile(test_rings=TEST)
    return pytester


def _run(p: pytest.Pytester, *args: str) -> pytest.RunResult:
    return p.runpytest_subprocess("-p", "no:cacheprovider", "-W", "error::pytest.PytestUnknownMarkWarning", *args,
                                  timeout=120)


def test_a_users_effect_is_blessed_checked_and_caught_by_the_plugin(project: pytest.Pytester) -> None:
    golden = project.path / "golden"
    first = _run(project)
    first.assert_outcomes(failed=2)  # no goldens yet: a failure that writes the candidate
    first.stdout.fnmatch_lines(["*rings/warm new: no golden image*", "*fxlab snapshot report:*index.html*"])
    report = project.path / "out" / "snapshot-report"
    assert (report / "rings" / "warm" / "actual.png").is_file() and (report / "index.html").is_file()

    bless = _run(project, "--fxlab-update-goldens")
    bless.assert_outcomes(passed=2)
    assert (golden / "rings" / "warm.png").is_file() and (golden / "rings" / "small.png").is_file()
    manifest = json.loads((golden / "manifest.json").read_text())
    assert set(manifest["goldens"]) == {"rings/warm", "rings/small"}
    assert manifest["goldens"]["rings/warm"]["size"] == [48, 48]  # the effect's snapshot size
    assert "llvmpipe" in manifest["reference"]["renderer"]

    _run(project).assert_outcomes(passed=2)
    assert not report.exists() or not any(report.rglob("metrics.json"))  # the old failures were cleared

    frag = project.path / "fx" / "rings" / "rings.frag"
    frag.write_text(FRAG.replace("6.2831853", "6.0"))
    broken = _run(project)
    broken.assert_outcomes(failed=2)
    broken.stdout.fnmatch_lines(["*rings/warm failed: *of pixels differ by more than 2*"])
    case = report / "rings" / "warm"
    assert {p.name for p in case.iterdir()} == {"actual.png", "expected.png", "diff.png", "heat.png", "metrics.json"}
    metrics = json.loads((case / "metrics.json").read_text())
    assert metrics["details"]["test"] == "test_rings.py::test_warm" and metrics["status"] == "failed"
    index = (report / "index.html").read_text()
    assert "rings/warm" in index and "rings/small" in index
    # a run that never uses the fixture leaves the report alone
    _run(project, "-k", "no_such_test").assert_outcomes(deselected=2)
    assert (case / "diff.png").is_file() and (report / "index.html").read_text() == index


def test_per_test_tolerance_and_the_golden_dir_option(project: pytest.Pytester) -> None:
    project.makeini("[pytest]\nfxlab_golden_dir = looks\n")
    project.makepyfile(test_rings="""\
        def test_loose(fxlab_snapshot):
            fxlab_snapshot.check("fx/rings", "warm", tolerance={"channel": 255, "share": 0, "max": 255, "rms": 255})
        """)
    _run(project, "--fxlab-update-goldens").assert_outcomes(passed=1)
    assert (project.path / "looks" / "rings" / "warm.png").is_file()
    frag = project.path / "fx" / "rings" / "rings.frag"
    frag.write_text(FRAG.replace("0.5 + 0.5", "0.4 + 0.5"))
    _run(project).assert_outcomes(passed=1)  # everything is within that tolerance


def test_without_gl_the_tests_skip_and_pytest_still_works(project: pytest.Pytester,
                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    # no EGL vendor library at all: what a machine without a GL driver looks like to moderngl
    monkeypatch.setenv("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/egl_vendor.json")
    monkeypatch.setenv("LIBGL_DRIVERS_PATH", "/nonexistent")
    monkeypatch.delenv("FXLAB_REQUIRE_GL", raising=False)
    run = _run(project, "-rs")
    run.assert_outcomes(skipped=2)
    run.stdout.fnmatch_lines(["*SKIPPED*no GL context*"])
    monkeypatch.setenv("FXLAB_REQUIRE_GL", "1")
    required = _run(project)
    required.assert_outcomes(failed=2)
    required.stdout.fnmatch_lines(["*FXLAB_REQUIRE_GL is set but there is no GL context*"])


def test_the_plugin_imports_nothing_heavy() -> None:
    code = ("import sys, fxlab.testing.plugin; "
            "print(sorted(m for m in ('numpy', 'moderngl', 'PIL', 'yaml', 'fxlab.effects') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                         env=dict(os.environ))
    assert out.returncode == 0 and out.stdout.strip() == "[]", out.stderr
