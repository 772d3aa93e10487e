"""Judging one render against its golden, and blessing new goldens: shared by the CLI and the plugin.

Statuses: `passed` (exact, or within the gates), `failed` (outside the gates on the renderer
that blessed the golden, or the render itself failed), `new` (no golden yet: a failure that
writes the candidate), `advisory` (outside the gates on another renderer: reported, not
failed), `updated` (a failed, new or advisory golden rewritten by an update).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from fxlab import imageio
from fxlab.testing.compare import Comparison, Tolerance, compare_images
from fxlab.testing.manifest import Blessing, Manifest
from fxlab.testing.runner import Rendered

FAILING = ("failed", "new")
REPORTED = ("failed", "new", "advisory")


@dataclass
class Outcome:
    """The verdict on one case, with everything a report needs."""

    key: str
    status: str
    golden: Path
    tolerance: Tolerance
    rendered: Rendered
    comparison: Comparison | None = None
    expected: np.ndarray | None = None
    reasons: list[str] = field(default_factory=list)
    advisory: str = ""  # why the comparison could not fail the run
    binding: bool = True  # False: the comparison could not fail the run (whether it passed or not)
    notes: list[str] = field(default_factory=list)
    details: dict[str, Any] = field(default_factory=dict)  # effect, preset, time, frames for reports

    @property
    def failing(self) -> bool:
        return self.status in FAILING


def golden_path(folder: Path, key: str) -> Path:
    return Path(folder) / f"{key}.png"


def load_golden(path: Path) -> np.ndarray:
    """A golden PNG as RGBA uint8 in GL order."""
    data = imageio.load_image(path, 4)
    return np.clip(np.rint(data.astype(np.float64) * 255.0), 0, 255).astype(np.uint8)


def judge(key: str, rendered: Rendered, golden: Path, tol: Tolerance, manifest: Manifest,
          details: dict[str, Any] | None = None) -> Outcome:
    """Compare one render with its golden under the manifest's reference rules."""
    out = Outcome(key, "passed", golden, tol, rendered, details=dict(details or {}))
    if rendered.error is not None or rendered.image is None:
        out.status = "failed"
        out.reasons = [f"render failed: {rendered.error or 'no image'}"]
        return out
    if not golden.is_file():
        out.status = "new"
        out.reasons = [f"no golden image {golden}; the render is the candidate (bless it with an update)"]
        return out
    try:
        out.expected = load_golden(golden)
    except (OSError, ValueError) as exc:
        out.status = "failed"
        out.reasons = [f"cannot read golden {golden}: {exc}"]
        return out
    if manifest.changed_outside(key, golden):
        out.notes.append(f"{golden} differs from what the last update wrote (replaced by hand?)")
    current = Blessing.from_info(rendered.renderer)
    binding, why = manifest.binding(key, current)
    out.binding = binding
    if binding and why:
        out.notes.append(why)
    out.comparison = compare_images(rendered.image, out.expected, tol)
    if out.comparison.passed:
        return out
    out.reasons = list(out.comparison.reasons)
    if binding:
        out.status = "failed"
    else:
        out.status = "advisory"
        out.advisory = why
    return out


def bless(outcome: Outcome, manifest: Manifest, extra: dict[str, Any] | None = None) -> None:
    """Write the render as the golden and record it; the caller saves the manifest."""
    image = outcome.rendered.image
    if image is None:
        raise ValueError(f"{outcome.key}: nothing rendered to bless")
    imageio.save_png(outcome.golden, image)
    manifest.record(outcome.key, outcome.golden, Blessing.from_info(outcome.rendered.renderer), dict(extra or {}))
    outcome.status = "updated"
