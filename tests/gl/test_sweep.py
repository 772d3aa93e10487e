"""`fxlab sweep` on real renders: the grid, the contact sheet, the page, presets copied from it, --jobs, turntables."""

from __future__ import annotations

import json
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from fxlab import imageio
from fxlab.app.opening import open_effect
from fxlab.cli import main
from fxlab.presets.model import parse_preset
from fxlab.runtime.frame import FrameInputs
from fxlab.runtime.render import render_effect
from fxlab.sweep.axes import Axis, parse_vary, turntable_axis
from fxlab.sweep.run import SweepResult, local_engine, plan_sweep, run_sweep
from fxlab.sweep.sheet import BACKGROUND
from fxlab.testing.compare import as_rgba8

pytestmark = pytest.mark.gl

SIZE = (48, 40)


@pytest.fixture(scope="module")
def swept(tmp_path_factory: pytest.TempPathFactory) -> SweepResult:
    opened = open_effect("lookdev", "porcelain")
    axes = [parse_vary(v, opened.effect.params) for v in ("specExponent=4..256:3", "rimPower=1,8")]
    plan = plan_sweep(opened, axes, size=SIZE)
    return run_sweep(plan, tmp_path_factory.mktemp("sweep"), local_engine(1))


def _png(path: Path) -> np.ndarray:
    return as_rgba8(imageio.load_image(path, 4))


def test_every_cell_renders_its_values(swept: SweepResult) -> None:
    plan = swept.plan
    assert [c.values for c in plan.cases] == [
        (("specExponent", e), ("rimPower", p)) for e in (4.0, 130.0, 256.0) for p in (1.0, 8.0)]
    images = [r.image for r in swept.rendered]
    assert all(r.error is None for r in swept.rendered) and all(i is not None and i.shape == (40, 48, 4)
                                                               for i in images)
    # the varied values change the picture: no two cells alike
    flat = {i.tobytes() for i in images if i is not None}
    assert len(flat) == 6
    effect = plan.opened.effect
    for n, img in enumerate(images):
        assert img is not None and np.array_equal(_png(swept.folder / f"images/{n:04d}.png"), img)
        # bit for bit what a render of the preset with the cell's values on top gives
        alone = render_effect(effect, {**plan.opened.values, **plan.cells[n]}, SIZE, FrameInputs())
        assert np.array_equal(as_rgba8(alone.image), img), n


def test_the_contact_sheet_has_the_grid_and_a_label_under_every_image(swept: SweepResult) -> None:
    sheet = np.asarray(Image.open(swept.folder / "sheet.png").convert("RGB"))  # top-down
    manifest = json.loads((swept.folder / "sweep.json").read_text())
    assert (manifest["columns"], manifest["rows"]) == (2, 3)  # the last axis (rimPower) across
    cell_w, cell_h = sheet.shape[1] // 2, sheet.shape[0] // 3
    assert sheet.shape[1] == 2 * cell_w and sheet.shape[0] == 3 * cell_h
    labels = []
    for n, r in enumerate(swept.rendered):
        row, col = divmod(n, 2)
        x, y = col * cell_w + 6, row * cell_h + 6
        assert r.image is not None
        assert np.array_equal(sheet[y:y + SIZE[1], x:x + SIZE[0]], r.image[::-1, :, :3]), n
        strip = sheet[y + SIZE[1] + 1:(row + 1) * cell_h, col * cell_w:(col + 1) * cell_w]
        ink = np.any(strip != BACKGROUND, axis=2)
        assert ink.any(), f"cell {n} has no label"
        labels.append(ink)
    # labels differ where the values do: the specExponent line of cells 0 and 2, and the rimPower line of 0 and 1
    assert not np.array_equal(labels[0], labels[2]) and not np.array_equal(labels[0], labels[1])
    line = 13
    assert np.array_equal(labels[0][line:], labels[2][line:])  # same rimPower (second line)
    assert np.array_equal(labels[0][:line], labels[1][:line])  # same specExponent (first line)


class _Figures(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.figures: list[dict[str, object]] = []
        self._cell: str | None = None

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if tag == "figure":
            self.figures.append({"preset": a["data-preset"], "rows": [], "img": None})
        elif tag == "img" and self.figures:
            self.figures[-1]["img"] = a["src"]
        elif tag in ("th", "td"):
            self._cell = tag

    def handle_data(self, data: str) -> None:
        if self._cell and self.figures:
            rows = self.figures[-1]["rows"]
            assert isinstance(rows, list)
            rows.append(data)

    def handle_endtag(self, tag: str) -> None:
        if tag in ("th", "td"):
            self._cell = None


def test_the_page_lists_every_image_with_its_values_and_a_preset_that_renders_it(
        swept: SweepResult, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    page = _Figures()
    page.feed((swept.folder / "index.html").read_text())
    assert [f["img"] for f in page.figures] == [f"images/{n:04d}.png" for n in range(6)]
    expected_rows = [["specExponent", e, "rimPower", p] for e in ("4", "130", "256") for p in ("1", "8")]
    assert [f["rows"] for f in page.figures] == expected_rows
    effect = swept.plan.opened.effect
    for n, f in enumerate(page.figures):
        preset, issues = parse_preset(str(f["preset"]), f"sweep-{n}.yaml", effect.params, "lookdev")
        assert issues == []
        assert preset.values["specExponent"] == swept.plan.cells[n]["specExponent"]
        assert preset.values["rimPower"] == swept.plan.cells[n]["rimPower"]
        # the default preset's other values ride along
        assert preset.values["specStrength"] == swept.plan.opened.values["specStrength"] == 1.4
    # the copied preset of cell 3 renders through `fxlab render` to the same bytes as the sweep's image
    (tmp_path / "cell.yaml").write_text(str(page.figures[3]["preset"]))
    monkeypatch.chdir(tmp_path)
    assert main(["render", "lookdev", "--preset", str(tmp_path / "cell.yaml"), "--size", "48x40",
                 "--out", str(tmp_path / "cell.png")]) == 0
    assert np.array_equal(_png(tmp_path / "cell.png"), _png(swept.folder / "images/0003.png"))


def test_jobs_render_the_same_bytes_as_this_process(swept: SweepResult, tmp_path: Path) -> None:
    cases = swept.plan.cases[:3]
    plan = swept.plan
    plan_part = type(plan)(plan.opened, plan.axes, plan.cells[:3], cases, plan.columns, plan.size)
    parallel = run_sweep(plan_part, tmp_path, local_engine(2))
    for a, b in zip(swept.rendered[:3], parallel.rendered, strict=True):
        assert a.image is not None and b.image is not None and np.array_equal(a.image, b.image)


def test_a_turntable_is_a_row_of_views_and_an_animated_png(tmp_path: Path) -> None:
    opened = open_effect("lookdev")
    turn = turntable_axis(4, 30.0)
    plan = plan_sweep(opened, [Axis("rimPower", (1.0, 8.0))], size=(32, 32), turntable=turn)
    result = run_sweep(plan, tmp_path, local_engine(1))
    assert plan.columns == 4 and len(plan.cases) == 8
    assert [dict(c.camera)["yaw"] for c in plan.cases[:4]] == [30.0, 120.0, 210.0, 300.0]
    assert result.rendered[0].image is not None and result.rendered[1].image is not None
    assert not np.array_equal(result.rendered[0].image, result.rendered[1].image)  # the view turned
    with Image.open(tmp_path / "turntables" / "001.png") as anim:
        assert anim.n_frames == 4
        for k in range(4):
            anim.seek(k)
            frame = np.asarray(anim.convert("RGBA"))[::-1]
            image = result.rendered[4 + k].image
            assert image is not None and np.array_equal(frame, image)


def test_the_command_writes_the_folder_and_refuses_to_overwrite(tmp_path: Path,
                                                                 capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    args = ["sweep", "lookdev", "--vary", "wrap=0,0.6", "--camera", "yaw=0", "--camera", "yaw=90,pitch=40",
            "--size", "32", "--out", str(out)]
    assert main(args) == 0
    manifest = json.loads((out / "sweep.json").read_text())
    assert [c["values"] for c in manifest["cells"]] == [
        {"wrap": w, "cameras": v} for w in (0.0, 0.6) for v in ("yaw=0", "yaw=90 pitch=40")]
    assert all(len(c["sha256"]) == 64 and c["time"] == 0.0 and c["frames"] == 1 for c in manifest["cells"])
    assert manifest["cells"][1]["camera"] == {"yaw": 90.0, "pitch": 40.0}
    assert manifest["renderer"]["renderer"]
    assert main(args) == 2
    assert "not empty" in capsys.readouterr().err
    assert main(["sweep", "lookdev", "--vary", "wrapp=0,1", "--out", str(tmp_path / "x")]) == 2
    assert "did you mean 'wrap'" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_cells_that_fail_to_render_are_marked_and_the_command_exits_1(tmp_path: Path,
                                                                       capsys: pytest.CaptureFixture[str]) -> None:
    from tests.helpers import write_effect

    broken = write_effect(tmp_path / "broken", {
        "effect.yaml": "description: does not compile\npasses:\n  - name: main\n    fragment: main.frag\n",
        "main.frag": """
            out vec4 fragColor;
            uniform float gain = 1.0;  // @range(0, 2)
            void main() { fragColor = vec4(gain) * no_such_thing; }
        """,
    })
    out = tmp_path / "out"
    assert main(["sweep", str(broken), "--vary", "gain=0,2", "--size", "16", "--out", str(out)]) == 1
    assert "FAILED 0000" in capsys.readouterr().err
    manifest = json.loads((out / "sweep.json").read_text())
    assert all("no_such_thing" in c["error"] for c in manifest["cells"])
    assert not (out / "images").exists()
    assert "no_such_thing" in (out / "index.html").read_text()
    sheet = np.asarray(Image.open(out / "sheet.png").convert("RGB"))
    assert (sheet[6:22, 6:22] == (160, 0, 0)).all()  # the error tile
