"""Opening an effect with a preset: the one sequence every command, the workbench and the plugin use.

`open_effect(ref, preset, project)` resolves the effect in the project (or the shipped
library), loads effect.yaml and its shaders once, resolves and validates the preset against
the effect's parameters and returns all of it with the resolved values. Nothing here
touches GL: what is compiled, and when, is the caller's (one Renderer per open).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from fxlab.app.env_override import EnvOverride, EnvOverrideError, parse_override, with_environments
from fxlab.app.mesh_override import MeshOverrideError, with_meshes
from fxlab.effects import Effect, load_effect
from fxlab.params.spec import ParamSpec, Value
from fxlab.presets.model import Preset, PresetError, PresetIssue, load_preset
from fxlab.presets.store import list_presets, resolve_preset
from fxlab.project import Project, current_project
from fxlab.scene.camera import OrbitCamera


@dataclass
class OpenedEffect:
    """An effect, the preset it was opened with (if any) and the values that preset sets."""

    effect: Effect
    project: Project
    preset: Preset | None = None
    preset_path: Path | None = None
    values: dict[str, Value] = field(default_factory=dict)
    issues: list[PresetIssue] = field(default_factory=list)  # what of the preset did not fit (lenient opens)

    @property
    def preset_warnings(self) -> list[str]:
        return [str(i) for i in self.issues]

    @property
    def warnings(self) -> list[str]:
        """The effect's warnings, then the preset's."""
        return [*self.effect.warnings, *self.preset_warnings]


def open_effect(ref: str | Path, preset: str | Path | None = None, project: Project | None = None, *,
                strict: bool = False) -> OpenedEffect:
    """Resolve, load and validate an effect and a preset once.

    `ref` is an effect name of the project (or the library) or a path to an effect folder;
    `preset` a preset name of that effect or a path to a preset file. `strict` refuses a
    preset with any value that does not fit (PresetError, by key); lenient opens load what
    fits and list the rest in `issues`. Raises EffectError or PresetError.
    """
    project = project or current_project()
    effect = load_effect(ref, project)
    opened = OpenedEffect(effect, project)
    if preset is not None and str(preset):
        opened.preset, opened.preset_path, opened.issues = read_preset(effect, preset, strict=strict)
        opened.values = dict(opened.preset.values)
        opened.effect = preset_environments(preset_meshes(effect, opened.preset), opened.preset)
    return opened


def preset_meshes(effect: Effect, preset: Preset | None) -> Effect:
    """The effect with the preset's own mesh files in their slots (`meshes:`); PresetError names a bad one."""
    if preset is None or not preset.meshes:
        return effect
    try:
        return with_meshes(effect, preset.meshes)
    except MeshOverrideError as exc:
        raise PresetError([PresetIssue(str(preset.path or preset.name), None, "meshes", str(exc))]) from None


def preset_env_overrides(preset: Preset) -> dict[str, EnvOverride]:
    """The preset's `environments:` as overrides; PresetError names a bad entry."""
    try:
        return {name: parse_override(f"environments.{name}", raw) for name, raw in preset.environments.items()}
    except EnvOverrideError as exc:
        raise PresetError([PresetIssue(str(preset.path or preset.name), None, "environments", str(exc))]) from None


def preset_environments(effect: Effect, preset: Preset | None) -> Effect:
    """The effect with the preset's HDRIs in its environment cubes (`environments:`); PresetError names a bad one."""
    if preset is None or not preset.environments:
        return effect
    overrides = preset_env_overrides(preset)
    try:
        return with_environments(effect, overrides)
    except EnvOverrideError as exc:
        raise PresetError([PresetIssue(str(preset.path or preset.name), None, "environments", str(exc))]) from None


def find_preset(effect: Effect, ref: str | Path) -> Path:
    """The file of a preset name of the effect, or the path given; PresetError lists what exists."""
    return resolve_preset(str(ref), effect.name, effect.root, effect.preset_roots)


def read_preset(effect: Effect, ref: str | Path, *, strict: bool = False,
                params: list[ParamSpec] | None = None) -> tuple[Preset, Path, list[PresetIssue]]:
    """Resolve and load one preset of an open effect, validated against `params` (default its own)."""
    path = find_preset(effect, ref)
    preset, issues = load_preset(path, params if params is not None else effect.params, effect.name, strict=strict)
    return preset, path, issues


def effect_presets(effect: Effect) -> dict[str, Path]:
    """Every preset of the effect by name, from its own folder and the project's preset folders."""
    return list_presets(effect.name, effect.root, effect.preset_roots)


def load_values(effect: Effect, preset_ref: str | Path | None, strict: bool = False
                ) -> tuple[dict[str, Value], list[str]]:
    """A preset's values for an already open effect (lenient by default: the rest become warnings)."""
    if not preset_ref:
        return {}, []
    preset, _, issues = read_preset(effect, preset_ref, strict=strict)
    return dict(preset.values), [str(i) for i in issues]


def preset_camera(effect: Effect, preset: Preset | None) -> OrbitCamera | None:
    """The camera a preset was saved with (the effect's, with the preset's view on top), or None."""
    if preset is None or not preset.camera:
        return None
    return OrbitCamera.from_spec(effect.spec.camera).with_view(preset.camera)
