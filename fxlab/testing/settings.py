"""What to render for each effect: one case per preset (and per time or frame count it declares).

Settings come from two YAML places, the preset's winning over the effect's:

    # effect.yaml                      # presets/<effect>/<name>.yaml
    snapshot:                          snapshot:
      size: [192, 192]                   tolerance: {channel: 3}
      tolerance: {rms: 1.5}              times: [0.0, 2.5]      # one golden per time
                                         frames: 8              # frames run before the capture

A case's golden is `<effect>/<preset>.png`; when a preset lists several times or frame counts,
each gets a suffix: `<preset>@t2.5.png`, `<preset>@f8.png`, `<preset>@t2.5-f8.png`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TypeVar

from fxlab import yamlio
from fxlab.effects import Effect
from fxlab.params.spec import Value
from fxlab.params.values import closest_name
from fxlab.presets.store import list_presets
from fxlab.testing.compare import SnapshotSettingsError, Tolerance, real_number

_T = TypeVar("_T")

DEFAULT_SIZE = (128, 128)
DEFAULTS_CASE = "defaults"  # the case name of an effect without presets (its parameter defaults)
EFFECT_KEYS = ("size", "tolerance")
PRESET_KEYS = ("size", "tolerance", "times", "frames")
MAX_SIZE = 4096
MAX_FRAMES = 10_000


@dataclass(frozen=True)
class Case:
    """One golden image: an effect, a preset, a size, a time and a frame count."""

    effect: str
    effect_root: Path
    preset: str | None  # None: the effect's parameter defaults
    preset_path: Path | None
    name: str  # golden file stem
    size: tuple[int, int] = DEFAULT_SIZE
    time: float = 0.0
    frames: int = 1
    tolerance: Tolerance = field(default_factory=Tolerance)
    problem: str | None = None  # a settings error: the case fails without rendering
    # Set on top of the preset (a sweep's varied values): parameter name -> value, and orbit
    # camera fields (yaw, pitch, distance, fov) -> value on top of the effect's camera.
    values: tuple[tuple[str, Value], ...] = ()
    camera: tuple[tuple[str, float], ...] = ()
    ss: int = 1  # supersampling (render at ss times the size, average blocks): recorded per golden

    @property
    def key(self) -> str:
        return f"{self.effect}/{self.name}"

    def describe(self) -> str:
        extra = [] if self.time == 0.0 else [f"t={self.time:g}"]
        extra += [] if self.frames == 1 else [f"{self.frames} frames"]
        extra += [] if self.ss == 1 else [f"ss {self.ss}"]
        return self.key + (f" ({', '.join(extra)})" if extra else "")


Where = Callable[[str | None], str]


def _where(path: Path, block: object, fallback: int = 0) -> Where:
    """Names `path:line` of a key of a YAML mapping (the mapping's own line for None)."""

    def where(key: str | None) -> str:
        line = fallback
        if isinstance(block, yamlio.LinedDict):
            line = block.line_of(key) if key is not None else (block.line or fallback)
        return f"{path}:{line}" if line else str(path)

    return where


def _tolerance_where(path: Path, block: object, where: Where) -> Where:
    inner = block.get("tolerance") if isinstance(block, yamlio.LinedDict) else None
    fallback = block.line_of("tolerance") if isinstance(block, yamlio.LinedDict) else 0
    return _where(path, inner, fallback) if isinstance(inner, yamlio.LinedDict) else where


def _check_keys(block: Mapping[str, object], allowed: tuple[str, ...], where: Where, place: str) -> None:
    problems = []
    for key in block:
        if key not in allowed:
            near = closest_name(str(key), allowed)
            hint = f"did you mean '{near}'?" if near else "valid keys: " + ", ".join(allowed)
            problems.append(f"{where(str(key))}: unknown {place} snapshot key '{key}'; {hint}")
    if problems:
        raise SnapshotSettingsError("\n".join(problems))


class _Problems:
    """Runs each check of a `snapshot:` block and keeps going, so one run reports every problem."""

    def __init__(self) -> None:
        self.found: list[str] = []

    def attempt(self, check: Callable[[], _T], fallback: _T) -> _T:
        try:
            return check()
        except SnapshotSettingsError as exc:
            self.found.append(str(exc))
            return fallback

    def raise_if_any(self) -> None:
        if self.found:
            raise SnapshotSettingsError("\n".join(self.found))


def parse_size(raw: object, where: Where) -> tuple[int, int]:
    """`128` (square) or `[w, h]`, each 1..4096."""
    items = [raw, raw] if isinstance(raw, int) and not isinstance(raw, bool) else raw
    if (not isinstance(items, list | tuple) or len(items) != 2
            or not all(isinstance(v, int) and not isinstance(v, bool) and 1 <= v <= MAX_SIZE for v in items)):
        raise SnapshotSettingsError(f"{where('size')}: snapshot 'size' must be a whole number or [width, height], "
                                    f"each 1..{MAX_SIZE}, not {raw!r}")
    return int(items[0]), int(items[1])


def _numbers(raw: object, key: str, where: Where, whole: bool) -> list[float]:
    items = list(raw) if isinstance(raw, list | tuple) else [raw]
    found = [real_number(v) for v in items]
    numbers = [x for x in found if x is not None]
    ok = bool(items) and len(numbers) == len(items)
    if ok and whole:
        ok = all(x == int(x) and 1 <= x <= MAX_FRAMES for x in numbers)
    if not ok:
        what = f"whole numbers 1..{MAX_FRAMES}" if whole else "numbers (seconds)"
        raise SnapshotSettingsError(f"{where(key)}: snapshot '{key}' must be one or a list of {what}, not {raw!r}")
    if len(set(numbers)) != len(numbers):
        raise SnapshotSettingsError(f"{where(key)}: snapshot '{key}' lists a value twice: {raw!r}")
    return numbers


def effect_settings(effect: Effect, default_size: tuple[int, int]) -> tuple[tuple[int, int], Tolerance]:
    """Size and tolerance from effect.yaml's `snapshot:` (its lines kept by the effect's spec, for messages)."""
    block = effect.spec.snapshot
    if not block:
        return default_size, Tolerance()
    lined = effect.spec.snapshot_source
    where = _where(effect.spec.path, lined, effect.spec.snapshot_line)
    problems = _Problems()
    problems.attempt(lambda: _check_keys(block, EFFECT_KEYS, where, "effect.yaml"), None)
    size = problems.attempt(lambda: parse_size(block["size"], where), default_size) if "size" in block else default_size
    tol_where = _tolerance_where(effect.spec.path, lined, where)
    tol = Tolerance()
    if "tolerance" in block:
        tol = problems.attempt(lambda: Tolerance().updated(block["tolerance"], tol_where), tol)
    problems.raise_if_any()
    return size, tol


def _fmt(x: float) -> str:
    return f"{x:g}"


def preset_cases(effect: Effect, preset: str, path: Path, size: tuple[int, int], tol: Tolerance) -> list[Case]:
    """The cases one preset file declares (a single one unless it lists times or frames)."""
    base = Case(effect.name, effect.ref, preset, path, preset, size, tolerance=tol)
    try:
        doc = yamlio.load(path)
    except (yamlio.YamlError, OSError) as exc:
        return [_failed(base, str(exc))]
    block = doc.get("snapshot") if isinstance(doc, yamlio.LinedDict) else None
    if block is None:
        return [base]
    where = _where(path, block, doc.line_of("snapshot") if isinstance(doc, yamlio.LinedDict) else 0)
    if not isinstance(block, Mapping):
        return [_failed(base, f"{where(None)}: 'snapshot' must be a mapping with keys " + ", ".join(PRESET_KEYS))]
    problems = _Problems()
    problems.attempt(lambda: _check_keys(block, PRESET_KEYS, where, "preset"), None)
    if "size" in block:
        size = problems.attempt(lambda: parse_size(block["size"], where), size)
    if "tolerance" in block:
        tol = problems.attempt(lambda: tol.updated(block["tolerance"], _tolerance_where(path, block, where)), tol)
    times = [0.0]
    if "times" in block:
        times = problems.attempt(lambda: _numbers(block["times"], "times", where, whole=False), times)
    frames = [1.0]
    if "frames" in block:
        frames = problems.attempt(lambda: _numbers(block["frames"], "frames", where, whole=True), frames)
    if problems.found:
        return [_failed(base, "\n".join(problems.found))]
    cases = []
    for t in times:
        for f in frames:
            parts = ([f"t{_fmt(t)}"] if len(times) > 1 else []) + ([f"f{int(f)}"] if len(frames) > 1 else [])
            name = preset + ("@" + "-".join(parts) if parts else "")
            cases.append(Case(effect.name, effect.ref, preset, path, name, size, t, int(f), tol))
    return cases


def _failed(base: Case, problem: str) -> Case:
    return Case(base.effect, base.effect_root, base.preset, base.preset_path, base.name, base.size,
                tolerance=base.tolerance, problem=problem)


def effect_presets(effect: Effect) -> dict[str, Path]:
    return list_presets(effect.name, effect.root, effect.preset_roots)


def effect_cases(effect: Effect, default_size: tuple[int, int] = DEFAULT_SIZE) -> list[Case]:
    """Every case of one effect, in preset name order."""
    try:
        size, tol = effect_settings(effect, default_size)
    except SnapshotSettingsError as exc:
        return [Case(effect.name, effect.ref, None, None, DEFAULTS_CASE, default_size, problem=str(exc))]
    presets = effect_presets(effect)
    if not presets:
        return [Case(effect.name, effect.ref, None, None, DEFAULTS_CASE, size, tolerance=tol)]
    cases: list[Case] = []
    for name in sorted(presets):
        cases += preset_cases(effect, name, presets[name], size, tol)
    return cases


def snapshot_problems(effect: Effect) -> list[str]:
    """Every error in the `snapshot:` blocks of an effect and its presets, each naming file:line.

    For `fxlab check`: the same messages `fxlab snapshot` fails the cases with. A preset whose
    YAML does not load at all is left to the preset validation.
    """
    problems: list[str] = []
    try:
        size, tol = effect_settings(effect, DEFAULT_SIZE)
    except SnapshotSettingsError as exc:  # reported, and the presets are still checked
        problems.append(str(exc))
        size, tol = DEFAULT_SIZE, Tolerance()
    for name, path in sorted(effect_presets(effect).items()):
        try:
            yamlio.load(path)
        except (yamlio.YamlError, OSError):
            continue
        problems += [c.problem for c in preset_cases(effect, name, path, size, tol) if c.problem]
    return list(dict.fromkeys(problems))
