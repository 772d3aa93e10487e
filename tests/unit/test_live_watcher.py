"""The file watcher against real files and the real watchdog observer, one editor at a time.

Each save pattern below replays what the editor does on disk (TESTING.md, "Live reload under
real editors") and must produce exactly one change carrying the final content.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from fxlab.atomic import atomic_write_text
from fxlab.live.watcher import FileChange, FileWatcher, digest_bytes

QUIET = 0.06
SETTLE = 0.45  # nothing more may arrive in this long after the last change


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    (tmp_path / "main.frag").write_text("void main() {}\n")
    return tmp_path


@pytest.fixture
def watcher(folder: Path) -> Iterator[FileWatcher]:
    w = FileWatcher([folder], quiet=QUIET, settled=0.04, ceiling=0.5, missing_grace=0.3)
    w.track(folder.iterdir())
    w.start()
    time.sleep(0.05)  # let the observer's thread begin reading events
    yield w
    w.stop()


def collect(w: FileWatcher, first_timeout: float = 2.0) -> list[FileChange]:
    """Every change up to SETTLE seconds after the last one (or none within first_timeout)."""
    out: list[FileChange] = []
    first = w.get(timeout=first_timeout)
    if first is None:
        return out
    out.append(first)
    while (nxt := w.get(timeout=SETTLE)) is not None:
        out.append(nxt)
    return out


def only_change(w: FileWatcher, path: Path, content: bytes) -> None:
    changes = collect(w)
    assert [c.path for c in changes] == [path.resolve()], changes
    assert changes[0].digest == digest_bytes(content)
    assert path.read_bytes() == content


def test_vim_rename_and_backup(watcher: FileWatcher, folder: Path) -> None:
    target = folder / "main.frag"
    swap = folder / ".main.frag.swp"
    swap.write_bytes(b"swap")
    probe = folder / "4913"  # Vim's may-I-create-files check
    probe.write_bytes(b"")
    probe.unlink()
    backup = folder / "main.frag~"
    os.rename(target, backup)
    new = b"void main() { /* vim */ }\n"
    with open(target, "wb") as f:
        f.write(new[:10])
        f.flush()
        f.write(new[10:])
        os.fsync(f.fileno())
    swap.write_bytes(b"swap 2")
    backup.unlink()
    only_change(watcher, target, new)


def test_gedit_output_stream_move(watcher: FileWatcher, folder: Path) -> None:
    target = folder / "main.frag"
    tmp = folder / ".goutputstream-Q2X9ZA"
    new = b"void main() { /* gedit */ }\n"
    tmp.write_bytes(new)
    os.replace(tmp, target)
    only_change(watcher, target, new)


def test_jetbrains_safe_write(watcher: FileWatcher, folder: Path) -> None:
    target = folder / "main.frag"
    tmp = folder / "main.frag___jb_tmp___"
    old = folder / "main.frag___jb_old___"
    new = b"void main() { /* idea */ }\n"
    tmp.write_bytes(new)
    os.rename(target, old)
    os.rename(tmp, target)
    old.unlink()
    only_change(watcher, target, new)


def test_vscode_double_modify(watcher: FileWatcher, folder: Path) -> None:
    target = folder / "main.frag"
    new = b"void main() { /* code */ }\n"
    with open(target, "wb") as f:  # truncate: first modify
        f.flush()
        os.fsync(f.fileno())
        time.sleep(0.01)
        f.write(new)  # second modify
    target.write_bytes(new)  # and VS Code's second write of the same bytes
    only_change(watcher, target, new)


def test_two_quick_writes_give_the_final_content(watcher: FileWatcher, folder: Path) -> None:
    target = folder / "main.frag"
    target.write_bytes(b"void main() { first(); }\n")
    time.sleep(0.004)  # well inside even the short wait after a completed write
    final = b"void main() { second(); }\n"
    target.write_bytes(final)
    only_change(watcher, target, final)


def test_saving_unchanged_content_reports_nothing(watcher: FileWatcher, folder: Path) -> None:
    target = folder / "main.frag"
    target.write_bytes(target.read_bytes())
    os.utime(target)
    assert collect(watcher, first_timeout=0.5) == []


def test_scratch_files_alone_report_nothing(watcher: FileWatcher, folder: Path) -> None:
    for name in (".main.frag.swp", "main.frag~", "4913", "5036", ".#main.frag", ".main.frag.1a2b.tmp"):
        (folder / name).write_bytes(b"x")
    assert collect(watcher, first_timeout=0.5) == []


def test_own_atomic_write_is_ignored_but_a_later_edit_is_not(watcher: FileWatcher, folder: Path) -> None:
    preset = folder / "look.yaml"
    text = "effect: fx\nversion: 1\nvalues: {a: 1}\n"
    watcher.note_own_write(preset, text)
    atomic_write_text(preset, text)
    assert collect(watcher, first_timeout=0.5) == []
    edited = text.replace("1}", "2}").encode()
    preset.write_bytes(edited)
    only_change(watcher, preset, edited)


def test_a_new_file_is_reported_and_a_deletion_after_the_grace(watcher: FileWatcher, folder: Path) -> None:
    new = folder / "extra.glsl"
    new.write_bytes(b"float extra() { return 1.0; }\n")
    only_change(watcher, new, new.read_bytes())
    new.unlink()
    changes = collect(watcher)
    assert [(c.path, c.deleted) for c in changes] == [(new.resolve(), True)]


def test_a_file_written_without_pause_is_still_reported_by_the_ceiling(folder: Path) -> None:
    target = folder / "log.txt"
    with FileWatcher([folder], quiet=0.1, ceiling=0.15) as w:
        time.sleep(0.05)
        end = time.monotonic() + 0.6
        n = 0
        while time.monotonic() < end:
            target.write_text(f"line {n}\n")
            n += 1
            time.sleep(0.02)
        changes = collect(w)
    assert len(changes) >= 2, changes
    assert changes[-1].digest == digest_bytes(target.read_bytes())


def test_folders_added_while_running_are_watched(
    watcher: FileWatcher, tmp_path_factory: pytest.TempPathFactory
) -> None:
    other = tmp_path_factory.mktemp("includes")
    watcher.watch(other)
    time.sleep(0.05)
    inc = other / "noise.glsl"
    inc.write_bytes(b"float noise(vec2 p) { return 0.0; }\n")
    only_change(watcher, inc, inc.read_bytes())


_LIMITED = textwrap.dedent(
    """
    import sys, time
    from pathlib import Path
    limit, value, folder = sys.argv[1], sys.argv[2], Path(sys.argv[3])
    Path(f"/proc/sys/user/{limit}").write_text(value)  # this user namespace only
    from fxlab.live.watcher import FileWatcher
    w = FileWatcher([folder], quiet=0.05, poll_interval=0.1).start()
    time.sleep(0.3)
    (folder / "main.frag").write_text("void main() { polled(); }")
    change = w.get(timeout=3.0)
    w.stop()
    print(w.mode)
    print(w.notes[0] if w.notes else "-")
    print(change.path.name if change else "none")
    """
)


def _unshare() -> str | None:
    """A private user namespace lets a test lower the kernel's inotify limits for itself alone."""
    import shutil

    exe = shutil.which("unshare")
    if exe is None:
        return None
    probe = subprocess.run([exe, "-U", "-r", "sh", "-c", "echo 8 > /proc/sys/user/max_inotify_watches"],
                           capture_output=True, timeout=10)
    return exe if probe.returncode == 0 else None


@pytest.mark.parametrize(("limit", "code"), [("max_inotify_watches", "ENOSPC"),
                                              ("max_inotify_instances", "EMFILE")])
def test_inotify_limits_fall_back_to_polling(folder: Path, limit: str, code: str) -> None:
    exe = _unshare()
    if exe is None:
        pytest.skip("needs unshare with user namespaces to lower inotify limits for one process")
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[2]))
    out = subprocess.run([exe, "-U", "-r", sys.executable, "-c", _LIMITED, limit, "0", str(folder)],
                         capture_output=True, text=True, timeout=30, env=env)
    assert out.returncode == 0, out.stderr
    mode, note, changed = out.stdout.strip().splitlines()
    assert mode == "polling"
    assert "falling back to polling" in note and code in note
    assert changed == "main.frag"


def test_a_normal_watcher_uses_the_native_backend(watcher: FileWatcher) -> None:
    assert watcher.mode == "native" and watcher.notes == []
