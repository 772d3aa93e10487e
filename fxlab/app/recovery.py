"""Unsaved values that survive a workbench that ends badly, and the offer to get them back.

The workbench catches every error of a reload, a save or a screenshot and keeps going; what
is left is an error nobody foresaw in the frame loop itself, or the process being told to
stop (SIGTERM, SIGHUP at logout). Then, as a last resort, the current values are written to
a recovery preset in fxlab's state folder ($XDG_STATE_HOME/fxlab/recovery, one file per
effect folder), and the next `fxlab open` of that effect says so; `fxlab open --recover`
applies them as unsaved edits (one undo step) and removes the file.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import re
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from fxlab import yamlio
from fxlab.atomic import atomic_write_text
from fxlab.params.spec import ParamSpec, Value
from fxlab.presets.model import Preset, PresetError, dump_preset, parse_preset


def recovery_dir() -> Path:
    state = os.environ.get("XDG_STATE_HOME") or str(Path.home() / ".local" / "state")
    return Path(state) / "fxlab" / "recovery"


def recovery_path(effect_root: Path, effect_name: str) -> Path:
    """One file per effect folder: two checkouts of one effect never share it."""
    digest = hashlib.sha256(str(Path(effect_root).resolve()).encode("utf-8")).hexdigest()[:12]
    return recovery_dir() / f"{effect_name}-{digest}.yaml"


def write_recovery(effect_root: Path, effect_name: str, params: list[ParamSpec], values: Mapping[str, Value],
                   preset_name: str | None) -> Path | None:  # fmt: skip
    """Write the values; returns the file, or None when even that failed (nothing more to do then)."""
    what = f"preset {preset_name}" if preset_name else "the defaults"
    stamp = time.strftime("%Y-%m-%d %H:%M:%S")
    preset = Preset(effect_name, preset_name or "recovered", dict(values),
                    description=f"unsaved edits of {what}, kept when the workbench stopped at {stamp}")
    path = recovery_path(effect_root, effect_name)
    try:
        atomic_write_text(path, dump_preset(preset, params), make_parents=True)
    except Exception:  # noqa: BLE001 - the last resort must not raise over the error it handles
        return None
    return path


@dataclass(frozen=True)
class Recovered:
    path: Path
    preset: Preset  # the values, and a description saying when they were kept
    edits_of: str | None  # the preset they were unsaved edits of (None: the defaults)


_EDITS_OF = re.compile(r"^unsaved edits of preset (\S+), kept")


def read_recovery(effect_root: Path, effect_name: str, params: list[ParamSpec]) -> Recovered | None:
    """The recovered values of this effect folder, if some are waiting and still fit the effect."""
    path = recovery_path(effect_root, effect_name)
    if not path.is_file():
        return None
    try:
        preset = parse_preset(path.read_text(encoding="utf-8"), str(path), params, effect_name, strict=False)[0]
    except (OSError, UnicodeDecodeError, PresetError, yamlio.YamlError):
        return None
    match = _EDITS_OF.match(preset.description)
    return Recovered(path, preset, match.group(1) if match else None)


def discard(path: Path) -> None:
    with contextlib.suppress(OSError):
        path.unlink()
