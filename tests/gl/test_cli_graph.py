"""The real `fxlab` console script on the render-graph commands: check, graph, render --pass, bench.

Run as subprocesses, as a user would: exit codes, one readable report, never a traceback.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fxlab import imageio
from fxlab.scene.camera import cube_texel_directions

pytestmark = pytest.mark.gl

DATA = Path(__file__).parent / "data"
REPO = Path(__file__).resolve().parents[2]
FXLAB = str(Path(sys.executable).parent / "fxlab")


def fxlab(*args: str, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    out = subprocess.run([FXLAB, *args], capture_output=True, text=True, timeout=timeout, cwd=REPO)
    assert "Traceback" not in out.stdout + out.stderr, out.stdout + out.stderr
    return out


def test_check_reports_a_cycle_as_its_path_with_lines() -> None:
    out = fxlab("check", str(DATA / "bad_cycle"))
    assert out.returncode == 1
    text = out.stdout
    assert text.count("bad_cycle: 1 problem(s)") == 1
    path = DATA / "bad_cycle" / "effect.yaml"
    assert f"{path}:8: error: cycle: glow_pass -> halo_pass -> glow_pass" in text
    assert "'halo_pass' (line 12) reads 'glow' written by 'glow_pass' (line 8)" in text
    assert "'glow_pass' (line 8) reads 'halo' written by 'halo_pass' (line 12)" in text


def test_check_reports_every_bad_reference_at_its_line() -> None:
    out = fxlab("check", str(DATA / "bad_ref"), str(DATA / "thickness_blur"))
    assert out.returncode == 1
    path = DATA / "bad_ref" / "effect.yaml"
    lines = out.stdout.splitlines()
    assert sum("bad_ref: 3 problem(s)" in line for line in lines) == 1
    assert f"  {path}:9: error: pass 'blur': 'u_src' reads unknown resource 'sharp'" in lines
    assert f"  {path}:10: error: pass 'blur': writes unknown resource 'blured' (did you mean 'blurred'?)" in lines
    assert any(line.startswith(f"  {path}:13: error: pass 'show': reads 'blurred', which no pass writes")
               for line in lines)  # fmt: skip
    assert f"{DATA / 'thickness_blur'}: ok" in lines  # a good effect beside it still checks clean


def test_graph_prints_the_plan_and_writes_graphviz(tmp_path: Path) -> None:
    out = fxlab("graph", str(DATA / "thickness_blur"), "--size", "256x128")
    assert out.returncode == 0, out.stderr
    text = out.stdout
    order = [text.index(f"{n}. {p} (line") for n, p in enumerate(("thickness", "blur_h", "blur_v", "composite"))]
    assert order == sorted(order)
    assert "reads   u_blur <- blur_y, u_thick <- thick" in text
    rows = {line.split()[0]: line.split() for line in text.splitlines() if line.startswith("  ") and
            len(line.split()) >= 7}  # fmt: skip
    assert rows["thick"][1:4] == ["2d", "r16f", "256x128"] and rows["thick"][4:6] == ["64.0", "KiB"]
    assert rows["thick"][6] == "0..3"  # written by pass 0, last read by pass 3
    assert rows["blur_x"][1:4] == ["2d", "r32f", "256x128"] and rows["blur_x"][6] == "1..2"
    dot = tmp_path / "g.dot"
    out = fxlab("graph", str(DATA / "thickness_blur"), "--dot", str(dot))
    assert out.returncode == 0, out.stderr
    graph = dot.read_text()
    assert graph.lstrip().startswith("digraph")
    for a, res, b in (("thickness", "thick", "blur_h"), ("blur_h", "blur_x", "blur_v"),
                      ("blur_v", "blur_y", "composite"), ("thickness", "thick", "composite")):  # fmt: skip
        assert f'"pass:{a}" -> "res:{res}"' in graph and f'"res:{res}" -> "pass:{b}"' in graph, (a, res, b)
    assert graph.count("{") == graph.count("}") and graph.rstrip().endswith("}")


def test_render_pass_dumps_cube_faces_in_gl_order(tmp_path: Path) -> None:
    raw, png = tmp_path / "c.npy", tmp_path / "c.png"
    out = fxlab("render", str(DATA / "cube_dirs"), "--pass", "box_faces", "--raw", str(raw), "--out", str(png),
                "--size", "64x64")  # fmt: skip
    assert out.returncode == 0, out.stderr
    faces = np.load(raw)
    assert faces.shape == (6, 96, 96, 4) and faces.dtype == np.float32  # +X, -X, +Y, -Y, +Z, -Z
    dirs = cube_texel_directions(96)
    cos = (faces[..., :3] * dirs).sum(-1) / np.linalg.norm(faces[..., :3], axis=-1)
    assert np.degrees(np.arccos(np.clip(cos, -1, 1))).max() < 0.05
    assert [int(faces[f, 0, 0, 3]) for f in range(6)] == [0, 1, 2, 3, 4, 5]
    picture = imageio.load_image(png)
    assert picture.shape == (96, 6 * 96, 4)  # the six faces side by side


def test_render_pass_dumps_2d_float_and_3d_slices_unquantised(tmp_path: Path) -> None:
    raw = tmp_path / "t.npy"
    out = fxlab("render", str(DATA / "thickness_blur"), "--pass", "thickness", "--raw", str(raw), "--size", "64x64")
    assert out.returncode == 0, out.stderr
    thick = np.load(raw)
    assert thick.shape == (64, 64, 1) and thick.max() > 1.5  # chords of up to 2: not clamped to 0..1
    raw, png = tmp_path / "v.npy", tmp_path / "v.png"
    out = fxlab("render", str(DATA / "volume"), "--pass", "slice3", "--raw", str(raw), "--out", str(png),
                "--size", "16x16")  # fmt: skip
    assert out.returncode == 0, out.stderr
    vol = np.load(raw)
    assert vol.shape == (4, 6, 8, 4)  # [d][h][w][c]
    z, y, x = np.meshgrid(np.arange(4), np.arange(6), np.arange(8), indexing="ij")
    np.testing.assert_array_equal(vol[..., :3], np.stack([x, y, z], -1))
    assert imageio.load_image(png).shape == (6, 4 * 8, 4)  # slices side by side
    out = fxlab("render", str(DATA / "cube_dirs"), "--pass", "probe:used", "--raw", str(raw), "--size", "64x64")
    assert out.returncode == 0, out.stderr
    used = np.load(raw)
    assert used.shape == (64, 64, 4) and np.allclose(np.linalg.norm(used[..., :3], axis=-1), 1, atol=1e-5)


def test_render_failures_are_one_message_not_a_traceback(tmp_path: Path) -> None:
    out = fxlab("render", str(DATA / "bad_layered"), "--size", "16x16", "--out", str(tmp_path / "x.png"))
    assert out.returncode == 2
    assert "pass 'faces'" in out.stderr and "effect.yaml:9" in out.stderr and "framebuffer incomplete" in out.stderr
    out = fxlab("render", str(DATA / "cube_dirs"), "--pass", "probe:nothing", "--size", "16x16")
    assert out.returncode == 2 and "pass 'probe' does not write 'nothing'" in out.stderr


def test_bench_prints_per_pass_figures_and_the_method() -> None:
    out = fxlab("bench", str(DATA / "thickness_blur"), "--size", "64x64", "--frames", "3", "--json")
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert [p["name"] for p in report["passes"]] == ["thickness", "blur_h", "blur_v", "composite"]
    assert report["method"] == "finish"  # llvmpipe: timer queries miss rasterisation (TECHNIQUES §0.1)
    for p in report["passes"]:
        assert p["gpu_ms"] > 0 and p["cpu_ms"] > 0 and p["method"] == "finish"
        assert p["gpu_ms"] >= p["cpu_ms"]  # finish-fenced: the pass's wall time contains its submission
        assert p["process_ms"] > 0  # and the process's CPU time between the fences (the rasterizer's threads)
    assert report["fps"] == pytest.approx(1000.0 / report["frame_ms"])
    out = fxlab("bench", str(DATA / "thickness_blur"), "--size", "32x32", "--frames", "2")
    assert out.returncode == 0, out.stderr
    assert "per-pass method: finish" in out.stdout and "fps" in out.stdout
    assert all(name in out.stdout for name in ("thickness", "blur_h", "blur_v", "composite"))
    out = fxlab("bench", str(DATA / "thickness_blur"), "--frames", "0")
    assert out.returncode == 2 and "--frames must be at least 1" in out.stderr


def test_overhead_tool_runs_both_paths_and_prints_the_ratio() -> None:
    command = [sys.executable, str(REPO / "tools" / "bench_overhead.py"), "--size", "64x64", "--frames", "3", "--json"]
    out = subprocess.run(command, capture_output=True, text=True, timeout=120, cwd=REPO)
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert report["image_max_difference"] == 0  # the same passes, the same pixels
    assert report["ratio_of_medians"] == pytest.approx(report["fxlab_ms"] / report["hand_ms"])
    assert report["overhead_percent"] == pytest.approx((report["ratio"] - 1) * 100)
    assert report["fxlab_ms"] > 0 and report["hand_ms"] > 0


def test_overhead_tool_counts_calls_and_steady_frames_replay() -> None:
    """Deterministic counts: a replayed frame makes a few calls per pass, not the executor's ~70 of a derived one."""
    command = [sys.executable, str(REPO / "tools" / "bench_overhead.py"), "--calls", "--json"]
    out = subprocess.run(command, capture_output=True, text=True, timeout=120, cwd=REPO)
    assert out.returncode == 0, out.stderr
    counts = json.loads(out.stdout)
    assert 0 < counts["hand"] < counts["fxlab"] < 3 * counts["hand"]  # derived every frame: 286 against 38
