"""Sweep axes against real parameter specs: ranges, lists, types, camera fields, grids and zips."""

from __future__ import annotations

import pytest

from fxlab.effects import load_effect
from fxlab.params.spec import ParamSpec
from fxlab.sweep.axes import Axis, SweepError, camera_fields, combine, label, parse_camera, parse_vary, turntable_axis


@pytest.fixture(scope="module")
def params() -> list[ParamSpec]:
    return load_effect("lookdev").params


def test_a_range_is_n_evenly_spaced_values_ends_included(params: list[ParamSpec]) -> None:
    axis = parse_vary("specExponent=4..256:4", params)
    assert axis == Axis("specExponent", (4.0, 88.0, 172.0, 256.0))
    assert parse_vary("rimPower=2..2:1", params).values == (2.0,)


def test_lists_keep_their_order_and_take_the_parameters_type(params: list[ParamSpec]) -> None:
    assert parse_vary("viewMode=0,2,1", params).values == (0, 2, 1)
    assert parse_vary("spin=false,true", params).values == (False, True)
    assert parse_vary("time=0,1.5", params) == Axis("time", (0.0, 1.5))
    assert parse_vary("camera.yaw=0..90:3", params).values == (0.0, 45.0, 90.0)


@pytest.mark.parametrize(("text", "message"), [
    ("specExponnt=1..2:2", "did you mean 'specExponent'"),
    ("specExponent=1..2", "needs a step count"),
    ("specExponent=1..2:0", "step count must be"),
    ("specExponent=a..2:3", "'a' is not a number"),
    ("baseColor=0..1:2", "is a vec3"),
    ("albedoMap=a.png,b.png", "is a texture"),
    ("viewMode=0.5,1", "viewMode=0.5,1"),
    ("camera.roll=0..1:2", "camera fields a sweep can vary"),
    ("camera.distance=0,1", "must be > 0"),
    ("specExponent", "write NAME=a..b:n"),
    ("specExponent=1,,2", "give a range"),
])
def test_bad_axes_say_what_is_wrong(params: list[ParamSpec], text: str, message: str) -> None:
    with pytest.raises(SweepError, match=message.replace(".", r"\.").replace("(", r"\(")):
        parse_vary(text, params)


def test_the_grid_runs_the_last_axis_fastest_and_zip_pairs_in_order() -> None:
    a, b = Axis("a", (1.0, 2.0)), Axis("b", (10.0, 20.0, 30.0))
    grid = combine([a, b])
    assert len(grid) == 6 and grid[0] == {"a": 1.0, "b": 10.0} and grid[1] == {"a": 1.0, "b": 20.0}
    assert grid[3] == {"a": 2.0, "b": 10.0}
    c = Axis("c", (5.0, 6.0))
    assert combine([a, c], zipped=True) == [{"a": 1.0, "c": 5.0}, {"a": 2.0, "c": 6.0}]
    with pytest.raises(SweepError, match="one length"):
        combine([a, b], zipped=True)
    with pytest.raises(SweepError, match="varied twice"):
        combine([a, a])
    assert label(grid[0]) == "a=1  b=10"


def test_cameras_and_turntables() -> None:
    assert parse_camera("yaw=30,pitch=15") == "yaw=30 pitch=15"
    assert camera_fields("yaw=30 pitch=15") == {"yaw": 30.0, "pitch": 15.0}
    with pytest.raises(SweepError, match="FIELD=NUMBER"):
        parse_camera("roll=3")
    assert turntable_axis(4, 30.0).values == (30.0, 120.0, 210.0, 300.0)
    with pytest.raises(SweepError, match="2.."):
        turntable_axis(1, 0.0)
