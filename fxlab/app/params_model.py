"""The parameter values of an open effect, apart from any widget: edits, undo, presets, A/B.

The workbench's widgets read and write this model; the renderer reads `values`. Keeping it
free of imgui and GL makes every rule testable on its own:

* one slider drag is one undo step: `set(..., gesture=True)` edits merge until `end_gesture()`;
* a preset load, a group reset or an A/B switch is one step too (`apply`);
* `dirty` compares against the values of the preset as last loaded or saved (the defaults
  when none is), so reverting by hand clears the marker;
* `adopt` takes a reloaded effect's parameter list: values survive by name, a new uniform
  starts at its default, a removed one is stashed and comes back if the uniform does.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from fxlab.params.spec import ParamSpec, Value
from fxlab.params.values import ParamValueError, coerce_value

SLOTS = ("A", "B")


@dataclass(frozen=True)
class Edit:
    """One undo step: (name, before, after) per parameter it touched."""

    label: str
    changes: tuple[tuple[str, Value, Value], ...]


class ParamModel:
    def __init__(
        self,
        params: Sequence[ParamSpec],
        values: Mapping[str, Value] | None = None,
        *,
        preset_name: str | None = None,
        preset_path: Path | None = None,
    ) -> None:
        self.params: list[ParamSpec] = list(params)
        self._by_name = {p.name: p for p in self.params}
        self.values: dict[str, Value] = {p.name: p.default for p in self.params}
        self.values.update({k: v for k, v in (values or {}).items() if k in self._by_name})
        self.preset_name = preset_name
        self.preset_path = preset_path
        self.preset_keys: frozenset[str] = frozenset(values or {}) if preset_name else frozenset()
        self.baseline: dict[str, Value] = dict(self.values)
        self.revision = 0  # bumped on every change: the renderer re-renders when it moves
        self.slots: dict[str, dict[str, Value] | None] = {s: None for s in SLOTS}
        self.slot_labels: dict[str, str] = {s: "" for s in SLOTS}
        self.active_slot = "A"
        self._undo: list[Edit] = []
        self._redo: list[Edit] = []
        self._gesture: str | None = None
        self._stash: dict[str, tuple[str, Value]] = {}  # removed params: name -> (type, value)

    # -- reading ----------------------------------------------------------------------------

    def spec(self, name: str) -> ParamSpec | None:
        return self._by_name.get(name)

    def get(self, name: str) -> Value:
        return self.values[name]

    def default(self, name: str) -> Value:
        return self._by_name[name].default

    def groups(self) -> dict[str, list[ParamSpec]]:
        """Visible parameters by @group, in declaration order."""
        out: dict[str, list[ParamSpec]] = {}
        for p in self.params:
            if not p.hidden:
                out.setdefault(p.group, []).append(p)
        return out

    @property
    def dirty(self) -> bool:
        return any(self.values[n] != self.baseline.get(n, self._by_name[n].default) for n in self.values)

    def diff_from_defaults(self) -> list[tuple[str, Value, Value]]:
        """(name, default, value) for every parameter not at its default."""
        return [(p.name, p.default, self.values[p.name]) for p in self.params if self.values[p.name] != p.default]

    def diff_from_baseline(self) -> list[tuple[str, Value, Value]]:
        return [
            (p.name, self.baseline.get(p.name, p.default), self.values[p.name])
            for p in self.params
            if self.values[p.name] != self.baseline.get(p.name, p.default)
        ]

    def values_to_save(self) -> dict[str, Value]:
        """What a preset file gets: values off their default, plus those the loaded preset pinned."""
        return {p.name: self.values[p.name] for p in self.params
                if self.values[p.name] != p.default or p.name in self.preset_keys}

    # -- editing ----------------------------------------------------------------------------

    def set(self, name: str, value: Value, *, gesture: bool = False) -> bool:
        """Change one value; with gesture=True, edits of the same parameter merge until end_gesture()."""
        if name not in self._by_name:
            raise KeyError(f"no parameter {name!r}")
        old = self.values[name]
        if value == old:
            return False
        top = self._undo[-1] if self._undo else None
        if gesture and self._gesture == name and top is not None and top.changes[0][0] == name:
            self._undo[-1] = Edit(top.label, ((name, top.changes[0][1], value),))
        else:
            self._undo.append(Edit(f"change {name}", ((name, old, value),)))
        self._gesture = name if gesture else None
        self._redo.clear()
        self.values[name] = value
        self.revision += 1
        return True

    def end_gesture(self) -> None:
        self._gesture = None

    def apply(self, changes: Mapping[str, Value], label: str) -> bool:
        """Set several values as one undo step; names that are not parameters are skipped."""
        diff = tuple((n, self.values[n], v) for n, v in changes.items() if n in self.values and self.values[n] != v)
        if not diff:
            return False
        self._gesture = None
        self._undo.append(Edit(label, diff))
        self._redo.clear()
        for n, _, v in diff:
            self.values[n] = v
        self.revision += 1
        return True

    def reset(self, name: str) -> bool:
        return self.apply({name: self._by_name[name].default}, f"reset {name}")

    def reset_group(self, group: str) -> bool:
        return self.apply({p.name: p.default for p in self.params if p.group == group}, f"reset group {group}")

    def reset_all(self) -> bool:
        return self.apply({p.name: p.default for p in self.params}, "reset all")

    def _step(self, src: list[Edit], dst: list[Edit], forward: bool) -> str | None:
        self._gesture = None
        if not src:
            return None
        edit = src.pop()
        dst.append(edit)
        for name, before, after in edit.changes:
            if name in self.values:  # a parameter removed by a reload since is skipped
                self.values[name] = after if forward else before
        self.revision += 1
        return edit.label

    def undo(self) -> str | None:
        """Undo the last step; returns its label (None when there is nothing to undo)."""
        return self._step(self._undo, self._redo, forward=False)

    def redo(self) -> str | None:
        return self._step(self._redo, self._undo, forward=True)

    @property
    def can_undo(self) -> bool:
        return bool(self._undo)

    @property
    def can_redo(self) -> bool:
        return bool(self._redo)

    # -- presets ----------------------------------------------------------------------------

    def apply_preset(self, name: str, path: Path | None, values: Mapping[str, Value]) -> None:
        """Apply a preset (unmentioned parameters go to their defaults) and make it the baseline."""
        full = {p.name: p.default for p in self.params}
        full.update({k: v for k, v in values.items() if k in full})
        self.apply(full, f"load preset {name}")
        self.preset_name, self.preset_path = name, path
        self.preset_keys = frozenset(k for k in values if k in full)
        self.baseline = dict(full)

    def mark_saved(self, name: str, path: Path) -> None:
        self.preset_name, self.preset_path = name, path
        self.preset_keys = frozenset(self.values_to_save())
        self.baseline = dict(self.values)

    def revert(self) -> bool:
        """Back to the preset as loaded or saved (one undo step)."""
        return self.apply({n: self.baseline.get(n, self._by_name[n].default) for n in self.values}, "revert")

    # -- A/B --------------------------------------------------------------------------------

    def store_slot(self, slot: str, values: Mapping[str, Value] | None = None, label: str = "") -> None:
        """Put a look into slot A or B: the current values, or given ones (a preset's)."""
        _check_slot(slot)
        snap = dict(self.values)
        if values is not None:
            snap = {p.name: p.default for p in self.params}
            snap.update({k: v for k, v in values.items() if k in snap})
        self.slots[slot] = snap
        self.slot_labels[slot] = label or "current values"
        if slot == self.active_slot and values is not None:
            # the active slot is what is on screen: a look put into it is applied (one undo
            # step), or the next switch would overwrite the slot with the current values
            self.apply(snap, f"put {label or 'values'} into slot {slot}")

    def switch_slot(self) -> str:
        """Compare A and B: the current values go into the active slot, the other slot's are applied."""
        other = "B" if self.active_slot == "A" else "A"
        self.slots[self.active_slot] = dict(self.values)
        if not self.slot_labels[self.active_slot]:
            self.slot_labels[self.active_slot] = "current values"
        target = self.slots[other]
        if target is None:  # first switch: B starts as a copy, ready to be changed
            self.slots[other] = dict(self.values)
            self.slot_labels[other] = f"copy of {self.active_slot}"
        else:
            self.apply(target, f"switch to {other}")
        self.active_slot = other
        return other

    # -- reloads ----------------------------------------------------------------------------

    def adopt(self, params: Sequence[ParamSpec]) -> tuple[list[str], list[str]]:
        """Take a reloaded parameter list; returns (added, removed) names.

        A value survives when it still fits the parameter's (possibly changed) type; otherwise
        the parameter starts from its new default.
        """
        old_specs = self._by_name
        new_values: dict[str, Value] = {}
        added: list[str] = []
        for p in params:
            if p.name in self.values:
                kept = _fit(p, self.values[p.name]) if old_specs[p.name].type == p.type else None
                new_values[p.name] = kept if kept is not None else p.default
            elif p.name in self._stash and self._stash[p.name][0] == p.type:
                new_values[p.name] = self._stash.pop(p.name)[1]
            else:
                new_values[p.name] = p.default
                added.append(p.name)
        removed = [n for n in self.values if n not in new_values]
        for n in removed:
            self._stash[n] = (old_specs[n].type, self.values[n])
        for p in params:  # a baseline that never mentioned a parameter holds its default
            if p.name not in self.baseline or p.name in added:
                self.baseline[p.name] = p.default
        self.params = list(params)
        self._by_name = {p.name: p for p in self.params}
        changed = new_values != self.values
        self.values = new_values
        if changed or added or removed:
            self.revision += 1
        return added, removed

    def names(self) -> Iterable[str]:
        return self._by_name.keys()


def _fit(spec: ParamSpec, value: Value) -> Value | None:
    try:
        return coerce_value(spec, value)
    except ParamValueError:
        return None


def _check_slot(slot: str) -> None:
    if slot not in SLOTS:
        raise ValueError(f"slot must be one of {SLOTS}, not {slot!r}")
