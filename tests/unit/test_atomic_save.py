"""A save interrupted at any point leaves the previous preset file intact, and no litter."""

from __future__ import annotations

import errno
import os
import signal
import stat
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from fxlab.atomic import atomic_write_text
from fxlab.params.spec import ParamSpec, Widget
from fxlab.presets.model import Preset, load_preset
from fxlab.presets.store import list_presets, save_preset

OLD = "effect: suit\nversion: 1\nvalues:\n  wrap: 0.25\n"
PARAMS = [ParamSpec("wrap", "float", 0.2, Widget.SLIDER, minimum=0.0, maximum=1.0)]


def listing(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


@pytest.fixture
def target(tmp_path: Path) -> Path:
    path = tmp_path / "chrome.yaml"
    path.write_text(OLD, encoding="utf-8")
    return path


def test_writes_and_replaces(target: Path) -> None:
    atomic_write_text(target, "new ✓\n")
    assert target.read_text(encoding="utf-8") == "new ✓\n"
    fresh = target.with_name("fresh.yaml")
    atomic_write_text(fresh, "x")
    assert fresh.read_text() == "x"
    assert listing(target.parent) == ["chrome.yaml", "fresh.yaml"]


def test_newlines_written_verbatim(target: Path) -> None:
    atomic_write_text(target, "a\nb\r\n")
    assert target.read_bytes() == b"a\nb\r\n"


def _boom(*_: object, **__: object) -> None:
    raise OSError(errno.ENOSPC, "No space left on device")


@pytest.mark.parametrize("where", ["replace", "fsync", "write", "chmod"])
def test_failure_keeps_previous_file(target: Path, monkeypatch: pytest.MonkeyPatch, where: str) -> None:
    if where == "write":
        # Fail half-way through writing the temp file: some bytes are already on disk.
        real_fdopen = os.fdopen

        def fdopen(fd: int, *args: object, **kw: object) -> object:
            f = real_fdopen(fd, *args, **kw)  # type: ignore[call-overload]

            class Half:
                def __enter__(self) -> Half:
                    return self

                def __exit__(self, *exc: object) -> None:
                    f.close()

                def write(self, data: bytes) -> int:
                    f.write(data[: len(data) // 2])
                    f.flush()
                    raise OSError(errno.ENOSPC, "No space left on device")

            return Half()

        monkeypatch.setattr(os, "fdopen", fdopen)
    else:
        monkeypatch.setattr(os, where, _boom)
    with pytest.raises(OSError, match="No space"):
        atomic_write_text(target, "effect: suit\n" + "# new\n" * 10_000)
    assert target.read_text() == OLD
    assert listing(target.parent) == ["chrome.yaml"]


def test_interrupt_keeps_previous_file(target: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def interrupt(*_: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", interrupt)
    with pytest.raises(KeyboardInterrupt):
        save_preset(Preset("suit", "chrome", {"wrap": 0.75}), PARAMS, target)
    assert target.read_text() == OLD
    assert listing(target.parent) == ["chrome.yaml"]


def test_keeps_mode_of_existing_file(target: Path) -> None:
    os.chmod(target, 0o640)
    atomic_write_text(target, "x")
    assert stat.S_IMODE(target.stat().st_mode) == 0o640


@pytest.mark.skipif(os.name != "posix", reason="umask is POSIX")
def test_new_file_follows_umask(tmp_path: Path) -> None:
    old = os.umask(0o027)
    try:
        atomic_write_text(tmp_path / "n.yaml", "x")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "n.yaml").stat().st_mode) == 0o640


@pytest.mark.skipif(os.name != "posix", reason="symlinks")
def test_symlink_is_kept(target: Path) -> None:
    link = target.with_name("link.yaml")
    link.symlink_to(target.name)
    atomic_write_text(link, "via link")
    assert link.is_symlink()
    assert target.read_text() == "via link"


def test_save_preset_round_trip(target: Path) -> None:
    save_preset(Preset("suit", "chrome", {"wrap": 0.75}, description="two"), PARAMS, target)
    back, issues = load_preset(target, PARAMS, "suit")
    assert issues == []
    assert back.values == {"wrap": 0.75}
    assert listing(target.parent) == ["chrome.yaml"]


CHILD = textwrap.dedent(
    """
    import os, sys, time
    from pathlib import Path
    from fxlab import atomic

    marker = Path(sys.argv[2])
    def stall(fd):
        # The temp file is fully written but not yet renamed: the worst moment to die.
        marker.write_text("writing")
        time.sleep(60)
    atomic.os.fsync = stall
    atomic.atomic_write_text(Path(sys.argv[1]), "effect: suit\\n" + "# padding\\n" * 500_000)
    """
)


@pytest.mark.skipif(os.name != "posix", reason="SIGKILL")
def test_killed_mid_save_keeps_previous_file(target: Path, tmp_path: Path) -> None:
    marker = tmp_path / "marker"
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[2]))
    proc = subprocess.Popen([sys.executable, "-c", CHILD, str(target), str(marker)], env=env)
    try:
        deadline = time.monotonic() + 30
        while not marker.exists():
            assert proc.poll() is None, "child exited before reaching the save"
            assert time.monotonic() < deadline, "child never reached the save"
            time.sleep(0.01)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert target.read_text() == OLD
    temps = [n for n in listing(tmp_path) if n.endswith(".tmp")]
    assert len(temps) == 1 and temps[0].startswith(".fx-")  # a kill cannot clean up...
    assert (tmp_path / temps[0]).stat().st_size > 1_000_000
    found = list_presets(tmp_path.name, tmp_path / "effect", tmp_path.parent)  # ...lookups ignore it
    assert found == {"chrome": target}
