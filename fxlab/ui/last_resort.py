"""The workbench's last resort: when the frame loop ends badly, keep the unsaved edits.

`with LastResort(session) as guard:` around the frame loop turns SIGTERM and SIGHUP into an
exception that leaves the loop by the same road as a crash (so the window is closed properly),
and on a crash, one of those signals or Ctrl+C with unsaved edits writes the current values
and camera to a recovery preset (fxlab.app.recovery), says where on stderr and sets the exit
code. A clean exit removes a recovery file this session brought back, since its values are
now either saved or deliberately closed.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import traceback
from pathlib import Path
from types import FrameType, TracebackType
from typing import TYPE_CHECKING

from fxlab.app import recovery

if TYPE_CHECKING:
    from fxlab.app.session import Session


class Stopped(Exception):  # noqa: N818 - not an error: the process was told to stop
    """SIGTERM or SIGHUP, raised in the frame loop so it unwinds like a crash."""

    def __init__(self, number: int) -> None:
        super().__init__(signal.Signals(number).name)
        self.number = number


def _say(text: str) -> None:
    """To stderr, which after SIGHUP may be a terminal that is gone: then nothing is said."""
    with contextlib.suppress(OSError, ValueError):
        print(text, file=sys.stderr)


def _raise_stopped(number: int, _frame: FrameType | None) -> None:
    raise Stopped(number)


STOP_SIGNALS = tuple(getattr(signal, n) for n in ("SIGTERM", "SIGHUP") if hasattr(signal, n))


class LastResort:
    def __init__(self, session: Session, ref: str, recovered: Path | None = None) -> None:
        self.session = session
        self.ref = ref  # the effect as the user named it, for the hint
        self.recovered = recovered  # the recovery file this session applied (removed on a clean exit)
        self.code = 0
        self._previous: dict[int, object] = {}

    def __enter__(self) -> LastResort:
        for sig in STOP_SIGNALS:
            self._previous[sig] = signal.signal(sig, _raise_stopped)
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> bool:  # fmt: skip
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)  # type: ignore[arg-type]
        if exc is None:
            if self.recovered is not None and recovery.discard_file(self.recovered):
                _say(f"fxlab open: removed the recovery file {self.recovered} (its values were applied)")
            return False
        if isinstance(exc, KeyboardInterrupt):
            self.code = 130
            self.keep("interrupted")
        elif isinstance(exc, Stopped):
            self.code = 128 + exc.number
            self.keep(f"stopped by {exc}")
        elif isinstance(exc, Exception):
            self.code = 1
            _say("fxlab open: unexpected error in the workbench (please report it):\n"
                 + "".join(traceback.format_exception(exc)).rstrip())
            self.keep(f"the workbench stopped on an unexpected error ({type(exc).__name__}: {exc})")
        else:
            return False  # SystemExit and the like go on as they are
        return True

    def keep(self, why: str) -> Path | None:
        """Write the recovery preset when there is something unsaved; say what happened either way."""
        s = self.session
        if not s.model.dirty:
            _say(f"fxlab open: {why}; there were no unsaved values")
            return None
        try:
            path = recovery.write_recovery(s.effect.root, s.effect.name, s.model.params, dict(s.model.values),
                                           s.camera.view_state(), s.model.preset_name)  # fmt: skip
        except Exception as exc:  # noqa: BLE001 - the last resort must not raise over the error it handles
            _say(f"fxlab open: {why}; the unsaved values could not be kept: {exc}")
            return None
        _say(f"fxlab open: {why}; the unsaved values were kept in {path}; "
             f"`fxlab open {self.ref} --recover` brings them back")
        return path
