"""The parameter values of an open effect, apart from any widget: edits, undo, presets, A/B.

The workbench's widgets read and write this model; the renderer reads `values`. Keeping it
free of imgui and GL makes every rule testable on its own:

* one slider drag is one undo step: `set(..., gesture=True)` edits merge until `end_gesture()`;
* a preset load, a group reset or an A/B switch is one step too (`apply`);
* `dirty` compares against the values of the preset as last loaded or saved (the defaults
  when none is), so reverting by hand clears the marker;
* `adopt` takes a reloaded effect's parameter list: values survive by name, a new uniform
  starts at its default, a removed one is stashed and comes back if the uniform does;
* a preset load over unsaved edits is undone as a whole: the values and which preset is
  loaded come back, so a save after the undo goes to the preset the edits were made on;
* an A/B slot holds a look and the preset it came from, so its label says what it holds.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from fxlab.params.spec import ParamSpec, Value, Widget
from fxlab.params.values import ParamValueError, coerce_value

SLOTS = ("A", "B")


@dataclass(frozen=True)
class PresetState:
    """Which preset the values belong to: its name and file, the keys it sets, its values."""

    name: str | None
    path: Path | None
    keys: frozenset[str]
    baseline: Mapping[str, Value]


@dataclass(frozen=True)
class Edit:
    """One undo step: (name, before, after) per parameter it touched, and the preset before and after."""

    label: str
    changes: tuple[tuple[str, Value, Value], ...]
    presets: tuple[PresetState, PresetState] | None = None
    views: tuple[Mapping[str, object], Mapping[str, object]] | None = None  # camera before/after (a preset's)


def group_order(params: Sequence[ParamSpec]) -> list[str]:
    """Groups in the order the panel shows them.

    A group with an @order (on any of its parameters; the lowest wins) comes first, by that
    number. The others follow in the order their first parameter of a single pass appears:
    a uniform that several passes share (a common include, declared by the first pass that
    happens to include it) does not decide where its group goes, so an effect whose first
    pass is a background does not open on the group of the include's environment map.
    Groups with shared parameters only come last, in declaration order.
    """
    explicit: dict[str, float] = {}
    own: dict[str, int] = {}
    shared: dict[str, int] = {}
    for i, p in enumerate(params):
        if p.order is not None:
            explicit[p.group] = min(explicit.get(p.group, p.order), p.order)
        (own if len(p.passes) <= 1 else shared).setdefault(p.group, i)
    natural = list(own) + [g for g in shared if g not in own]
    return sorted(natural, key=lambda g: (0, explicit[g], 0) if g in explicit else (1, 0.0, natural.index(g)))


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
        self._slot_presets: dict[str, PresetState | None] = {s: None for s in SLOTS}
        self.active_slot = "A"
        self._undo: list[Edit] = []
        self.on_view: Callable[[Mapping[str, object]], None] | None = None  # undo/redo of a step with a camera
        self._redo: list[Edit] = []
        self._gesture: str | None = None
        self._stash: dict[str, tuple[str, Value]] = {}  # removed params: name -> (type, value)
        self.pulses: set[str] = set()  # @button parameters clicked since the last rendered frame

    # -- reading ----------------------------------------------------------------------------

    def spec(self, name: str) -> ParamSpec | None:
        return self._by_name.get(name)

    def get(self, name: str) -> Value:
        return self.values[name]

    def default(self, name: str) -> Value:
        return self._by_name[name].default

    def groups(self, leave_out: Iterable[str] = ()) -> dict[str, list[ParamSpec]]:
        """Visible parameters by @group (see group_order), each group in declaration order.

        `leave_out` names parameters the panel does not show (samplers the render graph binds).
        """
        skip = frozenset(leave_out)
        shown = [p for p in self.params if not p.hidden and p.name not in skip]
        by_group: dict[str, list[ParamSpec]] = {}
        for p in shown:
            by_group.setdefault(p.group, []).append(p)
        return {g: by_group[g] for g in group_order(shown)}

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

    def trigger(self, name: str) -> bool:
        """Click a @button: it reads true for the next rendered frame only. Not an edit (no undo, not saved)."""
        spec = self._by_name.get(name)
        if spec is None or spec.widget != Widget.BUTTON:
            return False
        self.pulses.add(name)
        self.revision += 1
        return True

    def frame_values(self) -> dict[str, Value]:
        """The values one frame renders with: the clicked buttons true."""
        return {**self.values, **{n: True for n in self.pulses}} if self.pulses else self.values

    def frame_rendered(self) -> None:
        """A frame used the clicks: the buttons go back to false (and the next frame shows it)."""
        if self.pulses:
            self.pulses.clear()
            self.revision += 1

    def end_gesture(self) -> None:
        self._gesture = None

    def apply(self, changes: Mapping[str, Value], label: str, presets: tuple[PresetState, PresetState] | None = None,
              views: tuple[Mapping[str, object], Mapping[str, object]] | None = None) -> bool:
        """Set several values as one undo step; names that are not parameters are skipped.

        `presets` (before, after) makes the step also switch which preset is loaded; `views`
        (before, after) makes undo and redo also give the camera back (through `on_view`).
        """
        diff = tuple((n, self.values[n], v) for n, v in changes.items() if n in self.values and self.values[n] != v)
        if presets is not None:
            self._restore(presets[1])
        if views is not None and views[0] == views[1]:
            views = None
        if not diff and views is None:
            return False
        self._gesture = None
        self._undo.append(Edit(label, diff, presets, views))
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
        if edit.presets is not None:
            self._restore(edit.presets[1 if forward else 0])
        if edit.views is not None and self.on_view is not None:
            self.on_view(edit.views[1 if forward else 0])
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

    def preset_state(self) -> PresetState:
        return PresetState(self.preset_name, self.preset_path, self.preset_keys, dict(self.baseline))

    def _restore(self, state: PresetState) -> None:
        self.preset_name, self.preset_path, self.preset_keys = state.name, state.path, state.keys
        self.baseline = {p.name: state.baseline.get(p.name, p.default) for p in self.params}

    def _preset_target(self, name: str | None, path: Path | None, values: Mapping[str, Value]
                       ) -> tuple[dict[str, Value], PresetState]:
        full = {p.name: p.default for p in self.params}
        full.update({k: v for k, v in values.items() if k in full})
        return full, PresetState(name, path, frozenset(k for k in values if k in full), dict(full))

    def apply_preset(self, name: str, path: Path | None, values: Mapping[str, Value],
                     views: tuple[Mapping[str, object], Mapping[str, object]] | None = None
                     ) -> list[tuple[str, Value, Value]]:
        """Apply a preset (unmentioned parameters go to their defaults) and make it the baseline.

        Returns the unsaved edits it replaced, (name, baseline, edited value): one undo brings
        them back together with the preset they were made on.
        """
        dropped = self.diff_from_baseline()
        full, state = self._preset_target(name, path, values)
        self.apply(full, f"load preset {name}", (self.preset_state(), state), views)
        return dropped

    def look_label(self) -> str:
        """What is on screen, in words: the preset (or the defaults) and whether it was edited."""
        name = self.preset_name or "defaults"
        return f"{name} (edited)" if self.dirty else name

    def slot_label(self, slot: str) -> str:
        """What slot A or B holds: the live look for the active slot, the stored one for the other."""
        _check_slot(slot)
        if slot == self.active_slot:
            return self.look_label()
        return self.slot_labels[slot] or "empty"

    def mark_saved(self, name: str, path: Path) -> None:
        self.preset_name, self.preset_path = name, path
        self.preset_keys = frozenset(self.values_to_save())
        self.baseline = dict(self.values)

    def revert(self) -> bool:
        """Back to the preset as loaded or saved (one undo step)."""
        return self.apply({n: self.baseline.get(n, self._by_name[n].default) for n in self.values}, "revert")

    # -- A/B --------------------------------------------------------------------------------

    def store_slot(self, slot: str, values: Mapping[str, Value] | None = None, label: str = "",
                   path: Path | None = None) -> None:
        """Put a look into slot A or B: the current values, or given ones (a preset's)."""
        _check_slot(slot)
        if values is None:
            snap, state = dict(self.values), self.preset_state()
            text = self.look_label()
        else:  # a preset's values: the slot holds that preset, unedited
            snap, state = self._preset_target(label or None, path, values)
            text = label or "values"
        self.slots[slot] = snap
        self.slot_labels[slot] = text
        self._slot_presets[slot] = state
        if slot == self.active_slot and values is not None:
            # the active slot is what is on screen: a look put into it is applied (one undo
            # step), or the next switch would overwrite the slot with the current values
            self.apply(snap, f"put {text} into slot {slot}", (self.preset_state(), state))

    def switch_slot(self) -> str:
        """Compare A and B: the current values go into the active slot, the other slot's are applied."""
        other = "B" if self.active_slot == "A" else "A"
        here = self.preset_state()
        self.slots[self.active_slot] = dict(self.values)
        self.slot_labels[self.active_slot] = self.look_label()  # what it holds now, not when it was filled
        self._slot_presets[self.active_slot] = here
        target, state = self.slots[other], self._slot_presets[other]
        if target is None:  # first switch: the other slot starts as a copy, ready to be changed
            self.slots[other] = dict(self.values)
            self._slot_presets[other] = here
        else:
            self.apply(target, f"switch to {other}", (here, state) if state is not None else None)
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
