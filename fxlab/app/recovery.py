"""Unsaved values that outlive a workbench which ends badly, and the offer to get them back.

Errors of a reload, save or screenshot are log lines and the window stays. What is left is
an error nobody foresaw escaping the frame loop, or the process being told to stop (SIGTERM,
SIGHUP at logout, Ctrl+C). Then, as a last resort, the current values and the camera are
written to a recovery preset in fxlab's per-user state folder
($XDG_STATE_HOME/fxlab/recovery/<effect>-<hash of the effect folder>.yaml; never inside the
effect), and the next `fxlab open` of that effect says so. `fxlab open --recover` applies them
as one undoable step on top of the preset they were edits of; the file goes once that session
ends cleanly, or at once with `--discard-recovery`.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import re
import sys
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from fxlab import yamlio
from fxlab.atomic import atomic_write_text
from fxlab.params.spec import ParamSpec, Value
from fxlab.presets.model import Preset, PresetError, dump_preset, parse_preset

if TYPE_CHECKING:
    from fxlab.app.opening import OpenedEffect
    from fxlab.app.session import Session

MAX_RECOVERY_BYTES = 1 << 20  # a recovery file is a preset: the same 1 MB as any YAML input


def recovery_dir() -> Path:
    """fxlab's recovery folder under the XDG state home (~/.local/state when unset)."""
    state = os.environ.get("XDG_STATE_HOME") or str(Path.home() / ".local" / "state")
    return Path(state) / "fxlab" / "recovery"


def recovery_path(effect_root: Path, effect_name: str) -> Path:
    """One file per effect folder: two projects with an effect of the same name never share it."""
    digest = hashlib.sha256(str(Path(effect_root).resolve()).encode("utf-8", "surrogateescape")).hexdigest()[:12]
    safe = re.sub(r"[^A-Za-z0-9_.-]", "_", effect_name)[:64] or "effect"
    return recovery_dir() / f"{safe}-{digest}.yaml"


_EDITS_OF = re.compile(r"^unsaved edits of preset (\S+)")


@dataclass(frozen=True)
class Recovered:
    path: Path
    values: Mapping[str, Value]
    camera: Mapping[str, object] = field(default_factory=dict)
    edits_of: str | None = None  # the preset they were unsaved edits of (None: the defaults)
    description: str = ""


def write_recovery(effect_root: Path, effect_name: str, params: list[ParamSpec], values: Mapping[str, Value],
                   camera: Mapping[str, object], preset_name: str | None) -> Path:  # fmt: skip
    """Write the values and the view (atomically, so a second signal never leaves half a file)."""
    what = f"preset {preset_name}" if preset_name else "the defaults"
    stamp = time.strftime("%Y-%m-%d %H:%M:%S")
    preset = Preset(effect_name, preset_name or "recovered", dict(values), camera=dict(camera),
                    description=f"unsaved edits of {what}, kept when the workbench stopped at {stamp}")
    path = recovery_path(effect_root, effect_name)
    atomic_write_text(path, dump_preset(preset, params), make_parents=True, force=True)
    return path


def read_recovery(effect_root: Path, effect_name: str, params: list[ParamSpec]) -> Recovered | None:
    """The values waiting for this effect folder, if any and if they still fit the effect.

    A file that no longer parses (the effect changed a lot, or it was edited by hand) is not
    offered; it is left where it is for whoever wants to read it.
    """
    path = recovery_path(effect_root, effect_name)
    try:
        if not path.is_file() or path.stat().st_size > MAX_RECOVERY_BYTES:
            return None
        text = path.read_text(encoding="utf-8")
        preset = parse_preset(text, str(path), params, effect_name, strict=False)[0]
    except (OSError, UnicodeDecodeError, PresetError, yamlio.YamlError):
        return None
    match = _EDITS_OF.match(preset.description)
    edits_of = match.group(1).rstrip(",") if match else None
    return Recovered(path, dict(preset.values), dict(preset.camera), edits_of, preset.description)


def discard_file(path: Path) -> bool:
    """Remove a recovery file; True when one was there."""
    with contextlib.suppress(FileNotFoundError):
        path.unlink()
        return True
    return False


@dataclass
class Offer:
    """What `fxlab open` does with values waiting for the effect: offer them, or apply them (--recover)."""

    found: Recovered
    ref: str
    recover: bool

    def apply(self, session: Session) -> Path | None:
        """Log the offer, or apply the values and camera as one undo step; returns the file applied."""
        if not self.recover:
            session.log.add("warning", self.offer_text())
            return None
        session.model.apply(dict(self.found.values), "values recovered from the last session")
        if self.found.camera:
            session.camera = session.camera.with_view(self.found.camera)
        session.log.add("warning", f"recovered the unsaved values of the last session ({self.found.description}) "
                                   f"from {self.found.path}; save them, or undo to drop them")  # fmt: skip
        return self.found.path

    def offer_text(self) -> str:
        return (f"the last session ended with unsaved values, kept in {self.found.path}: "
                f"`fxlab open {self.ref} --recover` brings them back, --discard-recovery drops them")


def offer_recovery(ref: str, opened: OpenedEffect, *, recover: bool, discard: bool
                   ) -> tuple[Offer | None, OpenedEffect]:  # fmt: skip
    """Look for recovered values of the effect being opened; say so on stderr.

    With `recover` and no --preset, the effect is reopened on the preset the values were
    edits of (when it is still there), so a save goes where it would have gone.
    """
    effect = opened.effect
    path = recovery_path(effect.root, effect.name)
    if discard:
        gone = discard_file(path)
        print(f"fxlab open: {'removed the recovery file ' + str(path) if gone else 'no recovery file to remove'}",
              file=sys.stderr)
        return None, opened
    found = read_recovery(effect.root, effect.name, effect.params)
    if found is None:
        if recover:
            print(f"fxlab open: --recover: no unsaved values are waiting for {effect.name}", file=sys.stderr)
        return None, opened
    offer = Offer(found, ref, recover)
    if recover and opened.preset is None and found.edits_of is not None:
        from fxlab.app.opening import open_effect

        with contextlib.suppress(Exception):  # the preset they were edits of, when it still opens
            opened = open_effect(ref, found.edits_of)
    print(f"fxlab open: {'applying ' + str(found.path) if recover else offer.offer_text()}", file=sys.stderr)
    return offer, opened
