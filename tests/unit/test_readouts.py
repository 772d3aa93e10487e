"""`readouts:` in effect.yaml: loading, the compiler's checks, and the counts on known texels."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fxlab.app.readouts import count_above, evaluate
from fxlab.graph.compile import compile_plan
from fxlab.graph.errors import GraphError
from fxlab.graph.spec import ReadoutSpec, load_effect_spec
from tests.unit.test_graph_spec import load_errors, write_effect

EFFECT = """\
meshes:
  ribbons: {generator: hair_ribbons, strands: 64, segments: 12}
resources:
  points: {format: rgba32f, size: [13, 64]}
passes:
  - {name: strands, fragment: a.frag, writes: [points]}
  - {name: show, fragment: b.frag, reads: {u_points: points}}
readouts:
  shown:    {count: points, column: 0, channel: a, above: 0.5}
  computed: {count: points, column: 0, channel: a, above: -0.5, enabled_by: "!beard"}
  segments: {mesh: ribbons, arg: segments}
"""


def test_readouts_load_in_order_and_their_resource_is_kept(tmp_path: Path) -> None:
    spec = load_effect_spec(write_effect(tmp_path, EFFECT))
    assert [r.label for r in spec.readouts] == ["shown", "computed", "segments"]
    shown, computed, segments = spec.readouts
    assert (shown.resource, shown.column, shown.channel, shown.above, shown.line) == ("points", 0, 3, 0.5, 9)
    assert computed.enabled_by == "!beard" and segments.mesh == "ribbons" and segments.arg == "segments"
    plan = compile_plan(spec)
    assert "points" in plan.keep and "points" not in plan.pool_slots  # read after the frame: never pooled


def test_counts_and_mesh_arguments_on_known_texels(tmp_path: Path) -> None:
    spec = load_effect_spec(write_effect(tmp_path, EFFECT))
    data = np.zeros((64, 13, 4), np.float32)
    data[:, 0, 3] = -1.0  # unused rows
    data[:40, 0, 3] = 0.0  # hidden, computed
    data[:25, 0, 3] = 1.0  # shown
    data[:, 5, 3] = 1.0  # another column: not counted
    got = evaluate(spec, {"beard": False}, lambda name: data if name == "points" else None)
    assert [(r.label, r.value) for r in got] == [("shown", 25), ("computed", 40), ("segments", 12)]
    assert [r.label for r in evaluate(spec, {"beard": True}, lambda _n: data)] == ["shown", "segments"]
    unreadable = evaluate(spec, {}, lambda _n: None)
    assert unreadable[0].value is None and unreadable[0].text == "-"
    # whole texture, red channel, 8-bit data counted as 0..1
    rgba8 = np.zeros((2, 3, 4), np.uint8)
    rgba8[0, :, 0] = 200
    assert count_above(rgba8, ReadoutSpec("r", resource="x", channel=0, above=0.5)) == 3
    assert count_above(rgba8, ReadoutSpec("r", resource="x", column=7)) is None  # no such column


@pytest.mark.parametrize("entry, words", [
    ("bad: {count: nothing}", "counts unknown resource 'nothing'"),
    ("bad: {mesh: ribbon, arg: segments}", "unknown mesh 'ribbon' (did you mean 'ribbons'?)"),
    ("bad: {mesh: ribbons, arg: segment}", "has no generator argument 'segment'"),
])  # fmt: skip
def test_a_readout_naming_what_is_not_there_is_a_graph_error(tmp_path: Path, entry: str, words: str) -> None:
    spec = load_effect_spec(write_effect(tmp_path, EFFECT + f"  {entry}\n"))
    with pytest.raises(GraphError) as info:
        compile_plan(spec)
    (diag,) = info.value.diagnostics
    assert diag.line == 12 and words in diag.message, diag


@pytest.mark.parametrize("entry, words", [
    ("bad: {count: points, channel: w}", "'channel'"),
    ("bad: {value: 3}", "give 'count: RESOURCE'"),
    ("bad: {mesh: ribbons}", "'arg'"),
])  # fmt: skip
def test_a_malformed_readout_names_its_line(tmp_path: Path, entry: str, words: str) -> None:
    diags = load_errors(tmp_path, EFFECT + f"  {entry}\n")
    assert diags and diags[0].line == 12 and words in diags[0].message, diags


def test_a_resource_is_read_back_once_for_all_its_readouts(tmp_path: Path) -> None:
    spec = load_effect_spec(write_effect(tmp_path, EFFECT))
    reads: list[str] = []
    texels = np.zeros((64, 13, 4), np.float32)
    texels[:40, 0, 3] = 1.0  # 40 strands shown, 64 computed

    def read(name: str) -> np.ndarray:
        reads.append(name)
        return texels

    got = {r.label: r.value for r in evaluate(spec, {"beard": False}, read)}
    assert got["shown"] == 40 and got["computed"] == 64 and reads == ["points"]
