"""The numbers an effect's `readouts:` declare, evaluated on the frame just rendered.

The hair effect counts its strands this way (shown, computed, segments): the strands pass
writes one texel row per hair whose alpha says shown (1), hidden (0) or unused (-1), so the
counts are texels above a threshold, read back from the GPU after the frame.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from fxlab.graph.spec import EffectSpec, ReadoutSpec, condition_holds


@dataclass(frozen=True)
class Readout:
    label: str
    value: int | float | str | None  # None: not available (the resource could not be read)
    line: int = 0

    @property
    def text(self) -> str:
        return "-" if self.value is None else str(self.value)


def count_above(data: np.ndarray, ro: ReadoutSpec) -> int | None:
    """Texels of (H, W, C) `data` (one column, when the readout names it) whose channel is above the threshold."""
    if data.ndim != 3 or ro.channel >= data.shape[-1]:
        return None
    if ro.column is not None:
        if ro.column >= data.shape[1]:
            return None
        data = data[:, ro.column : ro.column + 1]
    values = data[..., ro.channel].astype(np.float64)
    if np.issubdtype(data.dtype, np.integer):
        values = values / 255.0
    return int((values > ro.above).sum())


def evaluate(spec: EffectSpec, values: Mapping[str, object],
             read: Callable[[str], np.ndarray | None]) -> list[Readout]:  # fmt: skip
    """Every readout whose `enabled_by` holds; `read(resource)` returns its texels, or None when it cannot.

    Each resource is read back once, however many readouts count in it (a read-back stalls the GPU).
    """
    out: list[Readout] = []
    texels: dict[str, np.ndarray | None] = {}
    for ro in spec.readouts:
        if not condition_holds(ro.enabled_by, values):
            continue
        value: int | float | str | None = None
        if ro.resource is not None:
            if ro.resource not in texels:
                texels[ro.resource] = read(ro.resource)
            data = texels[ro.resource]
            value = None if data is None else count_above(data, ro)
        elif ro.mesh is not None and ro.arg is not None:
            mesh = spec.meshes.get(ro.mesh)
            raw = mesh.args.get(ro.arg) if mesh is not None else None
            value = raw if isinstance(raw, int | float | str) else None if raw is None else str(raw)
        out.append(Readout(ro.label, value, ro.line))
    return out
