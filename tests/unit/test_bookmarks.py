"""Camera bookmarks on disk: round trip, replacement, and files fxlab refuses with a reason."""

from __future__ import annotations

from pathlib import Path

import pytest

from fxlab.app.bookmarks import MAX_VIEWS, BookmarkError, load_views, remove_view, store_view


def test_views_round_trip_and_replace_by_name(tmp_path: Path) -> None:
    path = tmp_path / "presets" / "views.json"
    assert load_views(path) == {}
    view = {"yaw": 30.0, "pitch": 10, "distance": 3.0, "target": [0, 0.5, 0], "fov": 45.0}
    views = store_view(path, {}, " front ", view)
    views = store_view(path, views, "side", {**view, "yaw": 90.0})
    views = store_view(path, views, "front", {**view, "yaw": -10.0})
    assert load_views(path) == views and list(views) == ["front", "side"] and views["front"]["yaw"] == -10.0
    assert load_views(path)["side"]["target"] == [0.0, 0.5, 0.0]
    assert list(remove_view(path, views, "front")) == ["side"] == list(load_views(path))


@pytest.mark.parametrize("text, message", [
    ("{not json", "cannot read it as JSON"),
    ('{"views": []}', 'expected {"views"'),
    ('{"views": {"a": {"yaw": "left"}}}', "yaw must be a number"),
    ('{"views": {"a": {"target": [1, 2]}}}', "target must be 3 numbers"),
    ('{"views": {"a": {"zoom": 2}}}', "unknown key 'zoom'"),
    ('{"views": {"a": {"distance": 0}}}', "distance must be > 0"),
])
def test_a_bad_views_file_is_refused_and_left_alone(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "views.json"
    path.write_text(text)
    with pytest.raises(BookmarkError, match=message):
        load_views(path)
    assert path.read_text() == text


def test_names_and_counts_are_limited(tmp_path: Path) -> None:
    path = tmp_path / "views.json"
    with pytest.raises(BookmarkError, match="needs a name"):
        store_view(path, {}, "  ", {"yaw": 1.0})
    full = {f"v{i}": {"yaw": float(i)} for i in range(MAX_VIEWS)}
    with pytest.raises(BookmarkError, match=f"at most {MAX_VIEWS}"):
        store_view(path, full, "one more", {"yaw": 1.0})
    assert not path.exists()
