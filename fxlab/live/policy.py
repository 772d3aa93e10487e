"""Turning a batch of file changes into what to reload, and saying why.

The GL thread drains the watcher's queue once per frame and asks `plan_reload` what the
changes mean: rebuild the effect (a shader, an include or effect.yaml changed), reload a
preset, re-read textures or meshes. While the effect is broken (the last load failed, say
an `#include` named a file that does not exist yet), the dependency map may be missing the
file that fixes it, so any source-like file in the watched folders triggers a retry.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from fxlab.live.deps import SOURCE_SUFFIXES, DependencyMap, Role
from fxlab.live.watcher import FileChange


@dataclass
class ReloadPlan:
    effect: bool = False  # reload the effect (shaders, includes, effect.yaml)
    presets: list[Path] = field(default_factory=list)
    textures: list[Path] = field(default_factory=list)  # textures and meshes: re-read files
    reasons: list[str] = field(default_factory=list)  # one line per relevant change, for the log
    first_event: float | None = None  # earliest event behind this plan (time.monotonic)

    @property
    def empty(self) -> bool:
        return not (self.effect or self.presets or self.textures)


def plan_reload(changes: Sequence[FileChange], deps: DependencyMap, *, broken: bool = False) -> ReloadPlan:
    plan = ReloadPlan()
    for change in changes:
        roles = deps.roles_of(change.path)
        name = deps.display(change.path)
        what = "deleted" if change.deleted else "changed"
        relevant = True
        if Role.EFFECT in roles or Role.SHADER in roles:
            plan.effect = True
            users = sorted(deps.passes_of(change.path))
            suffix = f" (pass{'es' if len(users) > 1 else ''} {', '.join(users)})" if users else ""
            plan.reasons.append(f"{name} {what}{suffix}")
        elif broken and change.path.suffix in SOURCE_SUFFIXES and Role.PRESET not in roles:
            plan.effect = True
            plan.reasons.append(f"{name} {what} (retrying the broken effect)")
        else:
            relevant = False
        if Role.TEXTURE in roles or Role.MESH in roles:
            relevant = True
            if change.path not in plan.textures:
                plan.textures.append(change.path)
            plan.reasons.append(f"{name} {what} ({'texture' if Role.TEXTURE in roles else 'mesh'})")
        if Role.PRESET in roles:
            relevant = True
            if change.path not in plan.presets:
                plan.presets.append(change.path)
            plan.reasons.append(f"{name} {what} (preset)")
        if relevant and (plan.first_event is None or change.first_event < plan.first_event):
            plan.first_event = change.first_event
    return plan
