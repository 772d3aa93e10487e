"""What a sweep varies: `--vary NAME=a..b:n` or `NAME=v1,v2,...` axes, combined as a grid or zipped.

An axis names a parameter of the effect, an orbit camera field (`camera.yaw`, `camera.pitch`,
`camera.distance`, `camera.fov`) or the clock (`time`). Values are checked against the
parameter's type here, so a typo fails before anything renders. Pure Python.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

from fxlab.params.spec import ParamSpec, Value
from fxlab.params.values import FLOAT32_MAX, ParamValueError, closest_name, coerce_value

CAMERA_FIELDS = ("yaw", "pitch", "distance", "fov")
MAX_STEPS = 1000  # per axis
MAX_CELLS = 10_000  # per sweep


class SweepError(Exception):
    """A `--vary`, `--camera` or `--turntable` the effect cannot take; the message names it."""


@dataclass(frozen=True)
class Axis:
    """One varied name and its values, in order."""

    name: str
    values: tuple[Value, ...]

    @property
    def kind(self) -> str:
        """`param`, `camera` (one field), `cameras` (named views from --camera) or `time`."""
        if self.name in ("time", "cameras"):
            return self.name
        return "camera" if self.name.startswith("camera.") else "param"


def _number(text: str, what: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise SweepError(f"{what}: '{text}' is not a number") from None
    if not math.isfinite(x):
        raise SweepError(f"{what}: '{text}' is not a finite number")
    if abs(x) > FLOAT32_MAX:  # the shader (and the camera's float32 matrices) would get inf
        raise SweepError(f"{what}: '{text}' is beyond the range of a 32-bit float")
    return x


def _raw_values(name: str, text: str) -> list[str | float]:
    """`a..b:n` -> n evenly spaced numbers from a to b inclusive; `v1,v2` -> the items as written."""
    what = f"--vary {name}={text}"
    if ".." in text:
        span, sep, count = text.partition(":")
        lo, _, hi = span.partition("..")
        if not sep:
            raise SweepError(f"{what}: a range needs a step count, e.g. {name}={span}:5")
        try:
            n = int(count)
        except ValueError:
            raise SweepError(f"{what}: the step count '{count}' is not a whole number") from None
        if not 1 <= n <= MAX_STEPS:
            raise SweepError(f"{what}: the step count must be 1..{MAX_STEPS}, got {n}")
        a, b = _number(lo, what), _number(hi, what)
        return [a] if n == 1 else [a + (b - a) * k / (n - 1) for k in range(n)]
    items = [t.strip() for t in text.split(",")]
    if not text.strip() or any(not t for t in items):
        raise SweepError(f"{what}: give a range a..b:n or a list of values v1,v2,...")
    if len(items) > MAX_STEPS:
        raise SweepError(f"{what}: at most {MAX_STEPS} values per axis")
    return list(items)


def _as_value(spec: ParamSpec, raw: str | float, what: str) -> Value:
    if isinstance(raw, str):
        low = raw.lower()
        if spec.type == "bool" and low in ("true", "false", "on", "off", "1", "0"):
            raw_value: object = low in ("true", "on", "1")
        elif spec.choices and raw in spec.choices:
            raw_value = spec.choices.index(raw)
        else:
            try:
                raw_value = int(raw) if spec.type == "int" else float(raw)
            except ValueError:
                raw_value = raw
    else:
        raw_value = round(raw) if spec.type == "int" and float(raw).is_integer() else raw
    try:
        return coerce_value(spec, raw_value)
    except ParamValueError as exc:
        raise SweepError(f"{what}: {exc.message}") from None


def parse_vary(text: str, params: Sequence[ParamSpec]) -> Axis:
    """One `NAME=a..b:n` or `NAME=v1,v2` against the effect's parameters."""
    name, eq, rest = text.partition("=")
    name = name.strip()
    if not eq or not name:
        raise SweepError(f"--vary {text}: write NAME=a..b:n (or NAME=v1,v2,...)")
    raws = _raw_values(name, rest.strip())
    what = f"--vary {text}"
    if name == "time":
        return Axis(name, tuple(_number(str(r), what) for r in raws))
    if name.startswith("camera."):
        field = name.removeprefix("camera.")
        if field not in CAMERA_FIELDS:
            raise SweepError(f"{what}: the camera fields a sweep can vary are " +
                             ", ".join(f"camera.{f}" for f in CAMERA_FIELDS))
        values = tuple(_number(str(r), what) for r in raws)
        if field in ("distance", "fov") and any(v <= 0 for v in values):
            raise SweepError(f"{what}: camera.{field} must be > 0")
        return Axis(name, values)
    by_name = {p.name: p for p in params}
    spec = by_name.get(name)
    if spec is None:
        near = closest_name(name, list(by_name) + ["time"] + [f"camera.{f}" for f in CAMERA_FIELDS])
        hint = f"; did you mean '{near}'?" if near else ""
        raise SweepError(f"{what}: the effect has no parameter '{name}'{hint}")
    if spec.texture is not None or spec.type.startswith("sampler"):
        raise SweepError(f"{what}: '{name}' is a texture; a sweep varies numbers, booleans and menus")
    if spec.array_size is not None or spec.glsl.components > 1:
        raise SweepError(f"{what}: '{name}' is a {spec.type}; a sweep varies one number per axis")
    return Axis(name, tuple(_as_value(spec, r, what) for r in raws))


def parse_camera(text: str) -> str:
    """`--camera yaw=30,pitch=15` normalised (`yaw=30 pitch=15`): one value of the `cameras` axis."""
    return " ".join(f"{k}={v:g}" for k, v in camera_fields(text).items())


def camera_fields(text: str) -> dict[str, float]:
    """`yaw=30,pitch=15` (or the normalised form) -> {"yaw": 30.0, "pitch": 15.0}."""
    found: dict[str, float] = {}
    for item in text.replace(",", " ").split():
        key, eq, raw = item.partition("=")
        if not eq or key not in CAMERA_FIELDS:
            raise SweepError(f"--camera {text}: write FIELD=NUMBER pairs, fields " + ", ".join(CAMERA_FIELDS))
        found[key] = _number(raw, f"--camera {text}")
        if key in ("distance", "fov") and found[key] <= 0:
            raise SweepError(f"--camera {text}: {key} must be > 0")
    if not found:
        raise SweepError("--camera needs at least one FIELD=NUMBER, e.g. --camera yaw=30,pitch=15")
    return found


def turntable_axis(steps: int, start_yaw: float) -> Axis:
    """`steps` yaws a full turn apart from `start_yaw` (the last frame stops short of the first)."""
    if not 2 <= steps <= MAX_STEPS:
        raise SweepError(f"--turntable takes 2..{MAX_STEPS} frames, got {steps}")
    return Axis("camera.yaw", tuple(start_yaw + 360.0 * k / steps for k in range(steps)))


def combine(axes: Sequence[Axis], zipped: bool = False) -> list[dict[str, Value]]:
    """Every cell of the sweep: the cartesian grid (last axis fastest) or the axes zipped."""
    names = [a.name for a in axes]
    if len(set(names)) != len(names):
        twice = next(n for n in names if names.count(n) > 1)
        raise SweepError(f"'{twice}' is varied twice")
    if not axes:
        return [{}]
    if zipped:
        lengths = {len(a.values) for a in axes}
        if len(lengths) > 1:
            raise SweepError("--zip needs axes of one length, got " +
                             ", ".join(f"{a.name}: {len(a.values)}" for a in axes))
        cells = [dict(zip(names, row, strict=True)) for row in zip(*(a.values for a in axes), strict=True)]
    else:
        total = math.prod(len(a.values) for a in axes)
        if total > MAX_CELLS:
            raise SweepError(f"the grid has {total} cells, over the limit of {MAX_CELLS}")
        cells = [dict(zip(names, row, strict=True)) for row in itertools.product(*(a.values for a in axes))]
    return cells


def format_value(value: Value) -> str:
    """Short, exact enough for a label: 3 significant decimals, booleans as on/off."""
    if isinstance(value, bool):
        return "on" if value else "off"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def label(cell: dict[str, Value]) -> str:
    return "  ".join(f"{k}={format_value(v)}" for k, v in cell.items())
