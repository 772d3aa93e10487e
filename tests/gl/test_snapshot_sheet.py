"""`fxlab snapshot --sheet`: golden, candidate and difference per case, on a copy of lookdev's goldens."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from fxlab import imageio
from fxlab.cli import main
from fxlab.testing.compare import as_rgba8
from fxlab.testing.sheet import DIFF_GAIN, snapshot_sheet
from fxlab.testing.suite import run_suite
from tests.helpers import REPO

pytestmark = pytest.mark.gl


def test_the_sheet_shows_golden_candidate_and_difference_per_case(tmp_path: Path) -> None:
    golden = tmp_path / "golden"
    shutil.copytree(REPO / "tests" / "golden" / "lookdev", golden / "lookdev")
    shutil.copy(REPO / "tests" / "golden" / "manifest.json", golden / "manifest.json")
    touched = golden / "lookdev" / "porcelain.png"
    changed = as_rgba8(imageio.load_image(touched, 4))
    changed[10:20, 10:30, 0] = 0  # a golden that no longer matches
    imageio.save_png(touched, changed)

    result = run_suite(["lookdev"], golden_dir=golden, report_dir=tmp_path / "report")
    assert [o.key for o in result.outcomes] == ["lookdev/default", "lookdev/porcelain"]
    sheet = snapshot_sheet(result.outcomes)
    assert (sheet.columns, sheet.rows, len(sheet.placed)) == (3, 2, 6)
    top_down = sheet.image[::-1]
    for row, o in enumerate(result.outcomes):
        g, c, d = sheet.placed[3 * row:3 * row + 3]
        assert (g.row, c.row, d.row) == (row, row, row) and (g.column, c.column, d.column) == (0, 1, 2)
        assert g.lines[0] == o.key and c.lines == ("candidate", o.status)
        expected = as_rgba8(imageio.load_image(golden / f"{o.key}.png", 4))
        candidate = o.rendered.image
        assert candidate is not None

        def at(p: object) -> np.ndarray:
            return top_down[p.y:p.y + p.height, p.x:p.x + p.width]  # type: ignore[attr-defined]

        assert np.array_equal(at(g), expected[::-1, :, :3])
        assert np.array_equal(at(c), candidate[::-1, :, :3])
        diff = np.clip(np.abs(candidate.astype(int) - expected.astype(int)) * DIFF_GAIN, 0, 255)
        assert np.array_equal(at(d), diff[::-1, :, :3].astype(np.uint8))
    default_diff, porcelain_diff = sheet.placed[2], sheet.placed[5]
    assert not at(default_diff).any()  # the untouched golden matches: black
    assert at(porcelain_diff).any() and porcelain_diff.lines[1] != "max 0"

    out = tmp_path / "sheet.png"
    assert main(["snapshot", "lookdev", "--golden-dir", str(golden), "--report", str(tmp_path / "r2"),
                 "--sheet", str(out)]) == 1  # the touched golden fails the run; the sheet is written anyway
    assert np.array_equal(np.asarray(Image.open(out).convert("RGB")), top_down)
