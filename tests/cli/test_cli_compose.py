"""`fxlab graph` and `fxlab check` on an effect that uses a chain, through the console script."""

from __future__ import annotations

import shutil
from pathlib import Path

from tests.helpers import REPO, run_fxlab


def _copy(tmp: Path) -> tuple[Path, Path]:
    chain = tmp / "chains" / "dof"
    shutil.copytree(REPO / "chains" / "dof", chain)
    shutil.copytree(REPO / "chains" / "tonemap", tmp / "chains" / "tonemap")
    host = tmp / "effects" / "focus"
    shutil.copytree(REPO / "effects" / "focus", host)
    return host, chain / "chain.yaml"


def test_graph_lists_the_sub_graphs_and_dot_draws_clusters(tmp_path: Path) -> None:
    host, chain = _copy(tmp_path)
    env = {"FXLAB_CHAINS_PATH": str(tmp_path / "chains")}
    res = run_fxlab("graph", str(host), env=env)
    assert res.returncode == 0, res.stderr
    assert f"sub-graph 'dof': dof from {chain} (used at {host / 'effect.yaml'}:" in res.stdout
    assert "  group   Depth of field" in res.stdout and "0. dof.far" in res.stdout
    dot = tmp_path / "g.dot"
    res = run_fxlab("graph", str(host), "--dot", str(dot), env=env)
    assert res.returncode == 0 and 'subgraph "cluster_0"' in dot.read_text()


def test_a_broken_chain_fails_with_its_own_file_and_line(tmp_path: Path) -> None:
    host, chain = _copy(tmp_path)
    good, bad = "    reads: {u_far: far, u_farDepth: farDepth}", "    reads: {u_far: farr, u_farDepth: farDepth}"
    chain.write_text(chain.read_text().replace(good, bad))
    line = 1 + chain.read_text().splitlines().index(bad)
    res = run_fxlab("check", str(host), "--no-gl", env={"FXLAB_CHAINS_PATH": str(tmp_path / "chains")})
    out = res.stdout + res.stderr
    assert res.returncode != 0 and "Traceback" not in out
    assert f"{chain}:{line}: error: pass 'dof.far_blur': 'u_far' reads unknown resource 'dof.farr'" in out
    assert f"used at {host / 'effect.yaml'}:" in out
