"""Failure artefacts and one HTML index: what a designer opens when a snapshot fails.

For every failed, new or advisory case the report folder gets `<effect>/<case>/` with
`actual.png`, `expected.png`, `diff.png` (the absolute difference, magnified so that typical
differences show bright), `heat.png` (per-pixel worst channel difference over a dimmed copy
of the golden: blue within the per-channel tolerance, yellow to red up to the cap, magenta
beyond it) and `metrics.json`. `index.html` is rebuilt from every `metrics.json` under the folder, so the
CLI and the pytest plugin (even across worker processes) write one report.
"""

from __future__ import annotations

import contextlib
import html
import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from fxlab import imageio
from fxlab.atomic import WriteError, atomic_write_text
from fxlab.testing.compare import difference
from fxlab.testing.golden import Outcome

GENERATOR = "fxlab snapshot report"
ARTEFACTS = ("actual.png", "expected.png", "diff.png", "heat.png", "metrics.json")
_ORDER = {"failed": 0, "new": 1, "advisory": 2, "updated": 3}


def magnified_diff(actual: np.ndarray, expected: np.ndarray) -> tuple[np.ndarray, int]:
    """|actual - expected| times a gain that takes the 95th percentile of the differences to white.

    A few outliers saturate instead of leaving every typical difference too dark to see; a
    one-level difference everywhere becomes white. Returns (RGBA image, gain).
    """
    d = difference(actual, expected).astype(np.int32)
    rgb = np.maximum(d[..., :3], d[..., 3:4])  # an alpha-only change still shows
    nonzero = rgb[rgb > 0]
    typical = int(np.ceil(np.percentile(nonzero, 95))) if nonzero.size else 0
    gain = max(1, 255 // typical) if typical else 1
    out = np.empty(actual.shape[:2] + (4,), dtype=np.uint8)
    out[..., :3] = np.clip(rgb * gain, 0, 255)
    out[..., 3] = 255
    return out, gain


def heat_map(actual: np.ndarray, expected: np.ndarray, channel: int, cap: int) -> np.ndarray:
    """Worst channel difference per pixel, coloured against the gates, over a dimmed golden."""
    d = difference(actual, expected).max(axis=2).astype(np.float64)
    luma = expected[..., :3].astype(np.float64) @ np.array([0.2126, 0.7152, 0.0722])
    base = np.repeat((luma * 0.3)[..., None], 3, axis=2)
    out = base.copy()
    small = (d > 0) & (d <= channel)
    out[small] = (40.0, 110.0, 255.0)
    mid = (d > channel) & (d <= cap)
    t = np.clip((d - channel) / max(cap - channel, 1), 0.0, 1.0)[..., None]
    ramp = (1.0 - t) * np.array([255.0, 230.0, 0.0]) + t * np.array([255.0, 40.0, 0.0])
    out[mid] = ramp[mid]
    out[d > cap] = (255.0, 0.0, 255.0)
    rgba = np.empty(d.shape + (4,), dtype=np.uint8)
    rgba[..., :3] = np.clip(np.rint(out), 0, 255).astype(np.uint8)
    rgba[..., 3] = 255
    return rgba


class Report:
    """One report folder; `add` writes a case's artefacts, `write_index` the HTML page."""

    def __init__(self, root: Path, title: str = "fxlab snapshot report") -> None:
        self.root = Path(root)
        self.title = title
        if self.root.exists() and not self.root.is_dir():
            raise WriteError(self.root, "the report goes into a folder, and this is not one")

    @property
    def index(self) -> Path:
        return self.root / "index.html"

    def reset(self) -> None:
        """Remove what an earlier report wrote here (only fxlab's own artefacts, never other files)."""
        for metrics in list(self.root.rglob("metrics.json")) if self.root.is_dir() else []:
            try:
                if json.loads(metrics.read_text(encoding="utf-8")).get("generator") != GENERATOR:
                    continue
            except (OSError, ValueError, AttributeError):
                continue
            for name in ARTEFACTS:
                (metrics.parent / name).unlink(missing_ok=True)
            folder = metrics.parent
            while folder != self.root and folder.is_relative_to(self.root):
                with contextlib.suppress(OSError):
                    folder.rmdir()  # only when empty
                folder = folder.parent
        self.index.unlink(missing_ok=True)

    def add(self, outcome: Outcome) -> Path:
        folder = self.root / outcome.key
        folder.mkdir(parents=True, exist_ok=True)
        for name in ARTEFACTS:
            (folder / name).unlink(missing_ok=True)
        files: dict[str, str] = {}
        actual, expected = outcome.rendered.image, outcome.expected
        gain = None
        if actual is not None:
            imageio.save_png(folder / "actual.png", actual)
            files["actual"] = "actual.png"
        if expected is not None:
            imageio.save_png(folder / "expected.png", expected)
            files["expected"] = "expected.png"
        if actual is not None and expected is not None and actual.shape == expected.shape:
            diff, gain = magnified_diff(actual, expected)
            imageio.save_png(folder / "diff.png", diff)
            imageio.save_png(folder / "heat.png", heat_map(actual, expected, outcome.tolerance.channel,
                                                           outcome.tolerance.max))
            files.update(diff="diff.png", heat="heat.png")
        data = {
            "generator": GENERATOR,
            "key": outcome.key,
            "status": outcome.status,
            "reasons": outcome.reasons,
            "advisory": outcome.advisory,
            "notes": outcome.notes,
            "warnings": outcome.rendered.warnings,
            "error": outcome.rendered.error,
            "metrics": outcome.comparison.metrics if outcome.comparison else {},
            "stage": outcome.comparison.stage if outcome.comparison else None,
            "tolerance": outcome.tolerance.as_dict(),
            "diff_gain": gain,
            "golden": str(outcome.golden),
            "renderer": outcome.rendered.renderer,
            "seconds": round(outcome.rendered.seconds, 4),
            "details": outcome.details,
            "files": files,
        }
        atomic_write_text(folder / "metrics.json", json.dumps(data, indent=2, default=str) + "\n")
        return folder

    def entries(self) -> list[dict[str, Any]]:
        found = []
        for metrics in sorted(self.root.rglob("metrics.json")) if self.root.is_dir() else []:
            try:
                data = json.loads(metrics.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                continue
            if isinstance(data, dict) and data.get("generator") == GENERATOR:
                data["_dir"] = metrics.parent.relative_to(self.root).as_posix()
                found.append(data)
        found.sort(key=lambda d: (_ORDER.get(str(d.get("status")), 9), str(d.get("key"))))
        return found

    def write_index(self) -> Path:
        entries = self.entries()
        counts: dict[str, int] = {}
        for e in entries:
            counts[str(e["status"])] = counts.get(str(e["status"]), 0) + 1
        summary = ", ".join(f"{n} {s}" for s, n in sorted(counts.items(), key=lambda kv: _ORDER.get(kv[0], 9)))
        rows = "\n".join(_entry_html(e) for e in entries) or "<p>Nothing to report: every snapshot passed.</p>"
        page = _PAGE.format(title=html.escape(self.title), summary=html.escape(summary or "no entries"),
                            rows=rows)
        self.root.mkdir(parents=True, exist_ok=True)
        atomic_write_text(self.index, page)
        return self.index


def _entry_html(e: dict[str, Any]) -> str:
    esc = html.escape
    folder = e["_dir"]
    m = e.get("metrics") or {}
    cells = []
    for label, key in (("expected", "expected"), ("actual", "actual"), ("diff (x{g})", "diff"), ("heat", "heat")):
        name = (e.get("files") or {}).get(key)
        if name:
            src = esc(f"{folder}/{name}")
            cap = label.format(g=e.get("diff_gain") or 1)
            cells.append(f'<figure><a href="{src}"><img src="{src}" alt="{cap}"></a><figcaption>{cap}'
                         "</figcaption></figure>")
    facts = []
    if m.get("max_diff") is not None:
        facts.append(f"max {m['max_diff']}, {100 * (1 - m['share_within']):.3f}% over {e['tolerance']['channel']}, "
                     f"RMS {m['rms']:.3f}, {m['differing_pixels']} pixels differ, box {m.get('bbox')}")
    lines = [esc(r) for r in e.get("reasons") or []]
    if e.get("advisory"):
        lines.append("advisory: " + esc(e["advisory"]))
    lines += ["note: " + esc(n) for n in e.get("notes") or []]
    renderer = (e.get("renderer") or {}).get("renderer") or ""
    return (f'<section class="{esc(str(e["status"]))}"><h2>{esc(str(e["key"]))} '
            f'<span class="status">{esc(str(e["status"]))}</span></h2>'
            f'<p>{"<br>".join(lines)}</p><p class="facts">{esc("; ".join(facts))} {esc(renderer)}</p>'
            f'<div class="images">{"".join(cells)}</div>'
            f'<p class="facts"><a href="{esc(folder)}/metrics.json">metrics.json</a> · golden '
            f'{esc(str(e.get("golden", "")))}</p></section>')


_PAGE = """<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>
body {{ font: 14px system-ui, sans-serif; margin: 2em; background: #1d1f21; color: #ddd; }}
a {{ color: #8cf; }} h2 {{ font-size: 16px; margin: 0 0 .4em; }}
section {{ border-left: 6px solid #888; padding: .6em 1em; margin: 1em 0; background: #26282b; }}
section.failed {{ border-color: #e04040; }} section.new {{ border-color: #e0a020; }}
section.advisory {{ border-color: #4090e0; }} section.updated {{ border-color: #40b060; }}
.status {{ font-weight: normal; color: #aaa; }} .facts {{ color: #999; font-size: 12px; }}
.images {{ display: flex; gap: 12px; flex-wrap: wrap; }} figure {{ margin: 0; }}
img {{ width: 256px; image-rendering: pixelated; background: #444; display: block; }}
figcaption {{ font-size: 12px; color: #aaa; text-align: center; }}
</style></head><body>
<h1>{title}</h1><p>{summary}</p>
{rows}
</body></html>
"""


def relative_link(path: Path) -> str:
    """A path to show users: relative to the working folder when it is below it, else absolute."""
    absolute = Path(path).resolve()
    here = Path.cwd().resolve()
    return os.path.relpath(absolute, here) if absolute.is_relative_to(here) else str(absolute)
