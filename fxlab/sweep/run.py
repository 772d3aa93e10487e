"""A sweep from axes to files: one snapshot case per cell, rendered here, in processes or on Dask.

Every cell is a `fxlab.testing.settings.Case` (effect folder, preset file, the varied values,
camera fields, size, time, frames), so a cell renders through `render_case` exactly as
`fxlab render` and the snapshot suite do, wherever it runs: its image depends only on those
inputs and the renderer, which `sweep.json` records next to every image's SHA-256.

Output folder: `images/NNNN.png`, `sheet.png` (the contact sheet), `index.html`, `sweep.json`
and, with a turntable, `turntables/NNN.png` (one animated PNG per row of the sheet) and/or
`turntables/NNN.webp` (the same frames as a lossless animated WebP).
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from fxlab import imageio
from fxlab.app.opening import OpenedEffect
from fxlab.atomic import atomic_write_text
from fxlab.params.spec import Value
from fxlab.presets.model import Preset, dump_preset
from fxlab.sweep.axes import Axis, camera_fields, combine, format_value
from fxlab.sweep.page import Entry, sweep_page
from fxlab.sweep.sheet import Tile, contact_sheet
from fxlab.testing.runner import Progress, Rendered, render_cases
from fxlab.testing.settings import Case

ZIP_COLUMNS = 8


@dataclass
class SweepPlan:
    opened: OpenedEffect
    axes: list[Axis]
    cells: list[dict[str, Value]]
    cases: list[Case]
    columns: int
    size: tuple[int, int]
    turntable: int = 0  # frames per turntable (the last axis), 0 for none

    def preset_text(self, n: int) -> str:
        """Cell n's parameter values on top of the sweep's preset, as a preset file of the effect."""
        effect = self.opened.effect
        values = {**self.opened.values, **dict(self.cases[n].values)}
        described = ", ".join(f"{k}={format_value(v)}" for k, v in self.cells[n].items())
        preset = Preset(effect.name, f"sweep-{n:04d}", values,
                        description=f"from a sweep of {effect.name}" + (f": {described}" if described else ""))
        return dump_preset(preset, effect.params)


def plan_sweep(opened: OpenedEffect, axes: Sequence[Axis], *, zipped: bool = False, size: tuple[int, int],
               time: float = 0.0, frames: int = 1, turntable: Axis | None = None,
               columns: int | None = None) -> SweepPlan:
    """The cells of the sweep as cases; a turntable is the last (fastest) axis and the sheet's columns."""
    all_axes = list(axes)
    cells = combine(all_axes, zipped)
    if turntable is not None:
        all_axes.append(turntable)
        cells = [{**c, turntable.name: yaw} for c in cells for yaw in turntable.values]
    effect = opened.effect
    cases = []
    for n, cell in enumerate(cells):
        values = tuple((k, v) for k, v in cell.items() if "." not in k and k not in ("time", "cameras"))
        camera: dict[str, float] = {}
        if "cameras" in cell:
            camera.update(camera_fields(str(cell["cameras"])))
        camera.update({k.removeprefix("camera."): float(v) for k, v in cell.items()  # type: ignore[arg-type]
                       if k.startswith("camera.")})
        t = float(cell["time"]) if "time" in cell else time  # type: ignore[arg-type]
        cases.append(Case(effect.name, effect.root, opened.preset.name if opened.preset else None,
                          opened.preset_path, f"{n:04d}", size, t, frames, values=values,
                          camera=tuple(camera.items())))
    if columns is None:
        if turntable is not None:
            columns = len(turntable.values)
        elif zipped or len(all_axes) < 2:
            columns = min(len(cells), ZIP_COLUMNS) if len(all_axes) else 1
        else:
            columns = len(all_axes[-1].values)
    return SweepPlan(opened, all_axes, cells, cases, max(1, columns), size, len(turntable.values) if turntable else 0)


Engine = Callable[[Sequence[Case], Progress | None], list[Rendered]]


def local_engine(jobs: int, timeout: float | None = None) -> Engine:
    """This process (jobs 1, no timeout) or `jobs` spawned processes, each with its own EGL context."""
    def run(cases: Sequence[Case], on_done: Progress | None) -> list[Rendered]:
        return render_cases(cases, jobs, on_done, timeout=timeout)
    return run


def dask_engine(address: str | None, local_workers: int = 0) -> Engine:
    """The scheduler at `address`, or a LocalCluster of `local_workers` single-thread processes."""
    from fxlab.testing.cluster import dask_engine as engine

    return engine(address, local_workers)


@dataclass
class SweepResult:
    plan: SweepPlan
    rendered: list[Rendered]
    folder: Path
    files: dict[str, Path] = field(default_factory=dict)

    @property
    def failed(self) -> list[Rendered]:
        return [r for r in self.rendered if r.error or r.image is None]


def _error_tile(size: tuple[int, int]) -> np.ndarray:
    tile = np.zeros((size[1], size[0], 4), dtype=np.uint8)
    tile[..., 0], tile[..., 3] = 160, 255
    return tile


def run_sweep(plan: SweepPlan, folder: Path, engine: Engine, on_done: Progress | None = None,
              turntable_formats: Sequence[str] = ("png",)) -> SweepResult:  # fmt: skip
    """Render every cell and write the images, contact sheet, page and manifest into `folder`."""
    rendered = engine(plan.cases, on_done)
    folder = Path(folder)
    result = SweepResult(plan, rendered, folder)
    entries, tiles, cells_json = [], [], []
    renderer: dict[str, Any] = {}
    for n, (cell, r) in enumerate(zip(plan.cells, rendered, strict=True)):
        name = f"images/{n:04d}.png"
        lines = tuple(f"{k}={format_value(v)}" for k, v in cell.items())
        case = plan.cases[n]
        record: dict[str, Any] = {"image": name, "values": {k: _plain(v) for k, v in cell.items()},
                                  "time": case.time, "frames": case.frames, "camera": dict(case.camera)}
        if r.image is not None and not r.error:
            imageio.save_png(folder / name, r.image)
            record["sha256"] = hashlib.sha256(np.ascontiguousarray(r.image).tobytes()).hexdigest()
            tiles.append(Tile(r.image, lines))
            renderer = renderer or r.renderer
        else:
            record["error"] = r.error or "no image"
            tiles.append(Tile(_error_tile(plan.size), (*lines, "error")))
        if r.warnings:
            record["warnings"] = r.warnings
        cells_json.append(record)
        entries.append(Entry(name, {k: format_value(v) for k, v in cell.items()}, plan.preset_text(n),
                             record.get("error", "")))
    sheet = contact_sheet(tiles, plan.columns)
    result.files["sheet"] = imageio.save_png(folder / "sheet.png", sheet.image)
    effect = plan.opened.effect
    preset = plan.opened.preset.name if plan.opened.preset else None
    title = f"{effect.name} sweep" + (f" on {preset}" if preset else "")
    summary = (" x ".join(f"{a.name} ({len(a.values)})" for a in plan.axes) or "one cell") + \
        f", {len(plan.cells)} images at {plan.size[0]}x{plan.size[1]}"
    page = sweep_page(title, entries, plan.columns, summary)
    result.files["page"] = folder / "index.html"
    atomic_write_text(result.files["page"], page)
    if plan.turntable:
        result.files.update(_turntables(plan, rendered, folder, turntable_formats))
    manifest = {
        "effect": effect.name, "effect_root": str(effect.root), "preset": preset,
        "preset_path": str(plan.opened.preset_path) if plan.opened.preset_path else None,
        "size": list(plan.size), "axes": [{"name": a.name, "values": [_plain(v) for v in a.values]} for a in plan.axes],
        "columns": plan.columns, "rows": sheet.rows, "renderer": renderer, "cells": cells_json,
    }
    result.files["manifest"] = folder / "sweep.json"
    atomic_write_text(result.files["manifest"], json.dumps(manifest, indent=2) + "\n")
    return result


def _turntables(plan: SweepPlan, rendered: Sequence[Rendered], folder: Path,
                formats: Sequence[str]) -> dict[str, Path]:  # fmt: skip
    out = {}
    steps = plan.turntable
    for row in range(math.ceil(len(rendered) / steps)):
        frames = [r.image if r.image is not None else _error_tile(plan.size)
                  for r in rendered[row * steps:(row + 1) * steps]]
        if "png" in formats:
            out[f"turntable-{row}"] = imageio.save_animated_png(folder / "turntables" / f"{row:03d}.png", frames)
        if "webp" in formats:
            out[f"turntable-{row}-webp"] = imageio.save_animated_webp(folder / "turntables" / f"{row:03d}.webp",
                                                                      frames)  # fmt: skip
    return out


def _plain(v: Value) -> Any:
    return list(v) if isinstance(v, tuple) else v
