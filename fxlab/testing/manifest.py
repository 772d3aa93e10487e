"""Which rasterizer blessed the goldens: `manifest.json` next to them.

Goldens are blessed on the reference rasterizer, Mesa llvmpipe. The manifest records the
renderer string (it names the LLVM version and SIMD width) and the GL version string (it names
the Mesa version) for the set and for each golden. A comparison binds only on the renderer that
blessed the golden. On another rasterizer (a GPU) a comparison is advisory: renders still run,
so crashes still fail, but a difference is reported instead of failing. On the reference
rasterizer itself a golden blessed elsewhere still binds: a manifest naming some other
renderer must not turn every failure into an advisory, unless the run accepts that renderer
(`--accept-renderer`, or FXLAB_ACCEPT_RENDERER=1). `--update` refuses to bless on a renderer other
than the manifest's reference (or, for a new set, other than llvmpipe) unless forced.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

try:
    import fcntl
except ImportError:  # Windows: updates from parallel processes are not serialised there
    fcntl = None  # type: ignore[assignment]

from fxlab.atomic import atomic_write_text
from fxlab.testing.compare import SnapshotSettingsError

MANIFEST_NAME = "manifest.json"
FORMAT = 1
REFERENCE_RASTERIZER = "llvmpipe"


@dataclass(frozen=True)
class Blessing:
    """A renderer as far as goldens care: GL_RENDERER and GL_VERSION (with the Mesa version)."""

    renderer: str
    version: str
    mesa: str | None = None

    @classmethod
    def from_info(cls, info: dict[str, str | None]) -> Blessing:
        return cls(str(info.get("renderer") or ""), str(info.get("version") or ""), info.get("mesa"))

    @classmethod
    def from_json(cls, raw: Any) -> Blessing | None:
        if not isinstance(raw, dict) or not isinstance(raw.get("renderer"), str):
            return None
        return cls(raw["renderer"], str(raw.get("version", "")), raw.get("mesa"))

    def as_json(self) -> dict[str, str | None]:
        return {"renderer": self.renderer, "version": self.version, "mesa": self.mesa}

    @property
    def label(self) -> str:
        mesa = f", Mesa {self.mesa}" if self.mesa else (f", GL {self.version}" if self.version else "")
        return f"{self.renderer or 'an unknown renderer'}{mesa}"

    @property
    def is_reference_rasterizer(self) -> bool:
        return REFERENCE_RASTERIZER in self.renderer.lower()

    def same(self, other: Blessing) -> bool:
        return self.renderer == other.renderer and self.version == other.version


def file_sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


class Manifest:
    """The manifest of one golden folder (`<dir>/manifest.json`); a missing file is an empty one."""

    def __init__(self, folder: Path) -> None:
        self.folder = Path(folder)
        self.path = self.folder / MANIFEST_NAME
        self.reference: Blessing | None = None
        self.goldens: dict[str, dict[str, Any]] = {}
        self.accept_renderer = os.environ.get("FXLAB_ACCEPT_RENDERER", "") not in ("", "0")
        self._load()

    def _load(self) -> None:
        try:
            text = self.path.read_text(encoding="utf-8")
        except FileNotFoundError:
            return
        except OSError as exc:
            raise SnapshotSettingsError(f"{self.path}: cannot read: {exc.strerror or exc}") from None
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise SnapshotSettingsError(f"{self.path}:{exc.lineno}: not valid JSON: {exc.msg}") from None
        if not isinstance(data, dict) or not isinstance(data.get("goldens", {}), dict):
            raise SnapshotSettingsError(f"{self.path}: expected an object with 'reference' and 'goldens'")
        if int(data.get("format", FORMAT)) > FORMAT:
            raise SnapshotSettingsError(f"{self.path}: manifest format {data['format']} is newer than this "
                                        f"fxlab reads ({FORMAT}); update fxlab")
        self.reference = Blessing.from_json(data.get("reference"))
        self.goldens = {str(k): v for k, v in data.get("goldens", {}).items() if isinstance(v, dict)}

    @classmethod
    @contextlib.contextmanager
    def updating(cls, folder: Path) -> Iterator[Manifest]:
        """The manifest of `folder`, read afresh under an exclusive lock and saved when the block ends.

        Processes that bless into one folder at once (pytest-xdist workers) take turns, so none
        overwrites the records another has just saved. The lock is on the folder itself (flock),
        so no lock file is left beside the goldens.
        """
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        fd = os.open(folder, os.O_RDONLY)
        try:
            if fcntl is not None:
                fcntl.flock(fd, fcntl.LOCK_EX)
            manifest = cls(folder)
            yield manifest
            manifest.save()
        finally:
            os.close(fd)  # closing releases the lock

    def blessing_for(self, key: str) -> Blessing | None:
        """The renderer that blessed one golden (the set's reference for a golden with no record)."""
        rec = self.goldens.get(key)
        found = Blessing.from_json(rec) if rec else None
        return found or self.reference

    def binding(self, key: str, current: Blessing) -> tuple[bool, str]:
        """Whether a comparison of `key` on `current` may fail a run, and if not, why not."""
        blessed = self.blessing_for(key)
        if blessed is None:
            if current.is_reference_rasterizer:
                return True, ""
            return False, (f"no renderer is recorded for this golden and {current.label} is not the "
                           f"reference rasterizer ({REFERENCE_RASTERIZER})")
        if current.same(blessed):
            return True, ""
        why = f"golden blessed on {blessed.label}; this run is on {current.label}"
        if current.is_reference_rasterizer and not self.accept_renderer:
            return True, why + " (the reference rasterizer: compared strictly; --accept-renderer makes it advisory)"
        return False, why

    def may_bless(self, current: Blessing) -> tuple[bool, str]:
        """Whether `--update` may write goldens on `current` without `--force`."""
        if self.reference is None:
            if current.is_reference_rasterizer:
                return True, ""
            return False, (f"goldens are blessed only on the reference rasterizer ({REFERENCE_RASTERIZER}); "
                           f"this is {current.label}")
        if current.same(self.reference):
            return True, ""
        return False, f"these goldens were blessed on {self.reference.label}; this is {current.label}"

    def changed_outside(self, key: str, png: Path) -> bool:
        """True when a golden's bytes differ from what the last update wrote (replaced by hand)."""
        rec = self.goldens.get(key)
        if not rec or "sha256" not in rec or not png.is_file():
            return False
        return bool(rec["sha256"] != file_sha256(png))

    def ss_for(self, key: str) -> int:
        """The supersampling a golden was blessed with (`fxlab snapshot --update --ss N`); 1 when none is recorded."""
        raw = (self.goldens.get(key) or {}).get("ss", 1)
        return raw if isinstance(raw, int) and not isinstance(raw, bool) and raw in (1, 2, 4) else 1

    def record(self, key: str, png: Path, current: Blessing, extra: dict[str, Any]) -> None:
        self.reference = current
        self.goldens[key] = {
            "file": png.relative_to(self.folder).as_posix() if png.is_relative_to(self.folder) else str(png),
            "sha256": file_sha256(png),
            **current.as_json(),
            **extra,
        }

    def forget(self, key: str) -> None:
        self.goldens.pop(key, None)

    def save(self) -> None:
        # One line per golden, sorted, so that an update's diff shows exactly which goldens changed.
        head = {
            "format": FORMAT,
            "note": "written by fxlab snapshot --update: the renderer each golden was blessed on",
            "reference": self.reference.as_json() if self.reference else None,
        }
        lines = [f"  {json.dumps(k)}: {json.dumps(v)}," for k, v in head.items()]
        rows = [f"    {json.dumps(k)}: {json.dumps(self.goldens[k])}" for k in sorted(self.goldens)]
        body = "{\n" + "\n".join(lines) + '\n  "goldens": {' + ("\n" + ",\n".join(rows) + "\n  " if rows else "")
        self.folder.mkdir(parents=True, exist_ok=True)
        atomic_write_text(self.path, body + "}\n}\n")
