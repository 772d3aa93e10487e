"""Shared helpers of the executor test files (test_executor_*.py): write a small effect, render it, texel uvs.

The executor suite is split by topic into several files; these helpers are what they have in
common. Each test writes a real effect.yaml with GLSL files and checks float read-backs
against numpy.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from fxlab.effects import load_effect
from fxlab.runtime.executor import Renderer


def write_effect(root: Path, yaml: str, files: dict[str, str]) -> Path:
    root.mkdir(parents=True, exist_ok=True)
    (root / "effect.yaml").write_text(yaml)
    for name, text in files.items():
        (root / name).write_text(text)
    return root


def run(ctx: Any, root: Path, size: tuple[int, int], values: dict[str, Any] | None = None,
        keep: tuple[str, ...] = ()) -> tuple[Renderer, Any]:  # fmt: skip
    renderer = Renderer(ctx, load_effect(root), size, keep=keep)
    result = renderer.render(values, capture=[p.name for p in renderer.plan.passes])
    return renderer, result


def texel_uv(w: int, h: int) -> tuple[np.ndarray, np.ndarray]:
    """(fx, fy) at texel centres, [h][w], GL order."""
    fx, fy = np.meshgrid((np.arange(w) + 0.5) / w, (np.arange(h) + 0.5) / h)
    return fx, fy
