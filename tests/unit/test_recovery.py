"""Recovery presets (#17.4): where they go, what they hold, and what is not offered."""

from __future__ import annotations

from pathlib import Path

import pytest

from fxlab.app import recovery
from fxlab.effects import load_effect

REPO_ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def state(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    return tmp_path / "state"


def test_round_trip_in_the_state_folder_never_in_the_effect(state: Path) -> None:
    effect = load_effect(REPO_ROOT / "effects" / "lookdev")
    values = {"keyIntensity": 2.5, "baseColor": (0.1, 0.2, 0.3)}
    path = recovery.write_recovery(effect.root, effect.name, effect.params, values, {"yaw": 12.5}, "warm")
    assert path.parent == state / "fxlab" / "recovery" and path.name.startswith("lookdev-")
    assert effect.root not in path.parents
    found = recovery.read_recovery(effect.root, effect.name, effect.params)
    assert found is not None and found.path == path and found.edits_of == "warm"
    assert found.values["keyIntensity"] == 2.5 and list(found.values["baseColor"]) == [0.1, 0.2, 0.3]
    assert found.camera == {"yaw": 12.5}
    assert recovery.discard_file(path) and not path.exists() and not recovery.discard_file(path)


def test_two_folders_of_one_name_do_not_share_and_odd_names_stay_one_file(state: Path, tmp_path: Path) -> None:
    a, b = recovery.recovery_path(tmp_path / "a" / "fx", "fx"), recovery.recovery_path(tmp_path / "b" / "fx", "fx")
    assert a != b and a.parent == b.parent
    odd = recovery.recovery_path(tmp_path, "../../etc/x\x00" + "é" * 300)
    assert odd.parent == state / "fxlab" / "recovery" and len(odd.name) < 100


def test_a_file_that_no_longer_fits_or_is_too_big_is_not_offered(state: Path) -> None:
    effect = load_effect(REPO_ROOT / "effects" / "lookdev")
    path = recovery.recovery_path(effect.root, effect.name)
    path.parent.mkdir(parents=True)
    path.write_text("effect: lookdev\nversion: 1\nvalues:\n  keyIntensity: [not, a, number]\n  wrap: 0.5\n")
    found = recovery.read_recovery(effect.root, effect.name, effect.params)
    assert found is not None and dict(found.values) == {"wrap": 0.5}  # what no longer fits is left out
    path.write_text("effect: lookdev\nversion: 1\nvalues: [\n")
    assert recovery.read_recovery(effect.root, effect.name, effect.params) is None
    path.write_text("effect: another\nversion: 1\nvalues: {}\n")
    assert recovery.read_recovery(effect.root, effect.name, effect.params) is None
    path.write_text("effect: lookdev\nversion: 1\n" + "#" * (recovery.MAX_RECOVERY_BYTES + 1))
    assert recovery.read_recovery(effect.root, effect.name, effect.params) is None
    assert path.exists()  # left for whoever wants to read it
