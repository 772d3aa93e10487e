"""Every script in tools/ still imports: a module moved or renamed in fxlab must not silently break
the benchmarks and generators that are run by hand (their figures go in docs/performance.md)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

TOOLS = sorted((Path(__file__).resolve().parents[2] / "tools").glob("*.py"))


@pytest.mark.parametrize("script", TOOLS, ids=[p.stem for p in TOOLS])
def test_tool_imports(script: Path) -> None:
    spec = importlib.util.spec_from_file_location(f"fxlab_tool_{script.stem}", script)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)  # runs the imports and definitions; main() only runs under __main__
