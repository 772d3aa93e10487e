"""Paths resolved once per load: kept inside the block, looked at again by the next one, so a
symlink pointed outside the effect between two loads is refused by the second."""

from __future__ import annotations

from pathlib import Path

from fxlab.sandbox import outside_message, paths_resolved_once, resolved


def _link(tmp_path: Path) -> tuple[Path, Path, Path]:
    effect, elsewhere = tmp_path / "effect", tmp_path / "elsewhere"
    effect.mkdir()
    elsewhere.mkdir()
    (effect / "a.png").write_bytes(b"x")
    (elsewhere / "a.png").write_bytes(b"x")
    link = effect / "tex.png"
    link.symlink_to(effect / "a.png")
    return effect, elsewhere, link


def test_a_block_resolves_each_path_once_and_the_next_block_looks_again(tmp_path: Path) -> None:
    effect, elsewhere, link = _link(tmp_path)
    folders = [effect.resolve()]
    with paths_resolved_once():
        assert outside_message(link, folders, "texture") is None
        link.unlink()
        link.symlink_to(elsewhere / "a.png")
        assert resolved(link) == (effect / "a.png").resolve()  # as at its first look in this block
    with paths_resolved_once():
        message = outside_message(link, folders, "texture")
    assert message is not None and str((elsewhere / "a.png").resolve()) in message


def test_outside_a_block_every_call_resolves_afresh(tmp_path: Path) -> None:
    effect, elsewhere, link = _link(tmp_path)
    assert resolved(link) == (effect / "a.png").resolve()
    link.unlink()
    link.symlink_to(elsewhere / "a.png")
    assert resolved(link) == (elsewhere / "a.png").resolve()
    assert outside_message(link, [effect.resolve()], "texture") is not None
