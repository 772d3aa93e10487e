"""Where an effect's presets live, and saving them without ever losing the previous file.

Presets are searched in the effect's own `presets/` folder first, then in `<root>/<effect>/`
for each preset root the project names (docs/effect-format.md). Saves go through `atomic_write_text`: a crash,
a full disk or a kill at any moment leaves either the old file or the new one, never a
truncated mix.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

from .. import yamlio
from ..atomic import atomic_write_text
from ..params.spec import ParamSpec
from ..params.values import closest_name
from .model import Preset, PresetError, PresetIssue, dump_preset, parse_preset

PRESET_SUFFIXES = (".yaml", ".yml")


PresetRoots = Path | Sequence[Path] | None  # folders holding <effect>/<name>.yaml


def _roots(preset_roots: PresetRoots) -> list[Path]:
    if preset_roots is None:
        return []
    return [preset_roots] if isinstance(preset_roots, Path) else list(preset_roots)


def preset_dirs(effect_dir: Path, preset_roots: PresetRoots, effect_name: str | None = None) -> list[Path]:
    """Folders searched for an effect's presets, in priority order (they need not exist).

    `effect_name` defaults to the effect folder's name.
    """
    dirs = [effect_dir / "presets"]
    dirs += [root / (effect_name or effect_dir.name) for root in _roots(preset_roots)]
    unique: list[Path] = []
    for d in dirs:
        if not any(_same(d, u) for u in unique):
            unique.append(d)
    return unique


def _same(a: Path, b: Path) -> bool:
    try:
        return a.resolve() == b.resolve()
    except OSError:
        return a == b


def _is_preset_file(p: Path) -> bool:
    # Dot-files are skipped: that is where an interrupted save's temp file would be.
    return p.suffix in PRESET_SUFFIXES and not p.name.startswith(".") and p.is_file()


def list_presets(effect_name: str, effect_dir: Path, preset_roots: PresetRoots) -> dict[str, Path]:
    """Preset name -> file; the effect's own folder wins over the preset roots, earlier roots over later."""
    found: dict[str, Path] = {}
    for d in preset_dirs(effect_dir, preset_roots, effect_name):
        try:
            entries = sorted(d.iterdir())
        except OSError:  # missing or unreadable folder: nothing to list there
            continue
        for p in entries:
            if _is_preset_file(p):
                found.setdefault(p.stem, p)
    return found


def shadowed_presets(effect_name: str, effect_dir: Path, preset_roots: PresetRoots) -> list[str]:
    """One message per preset name that two files of one folder claim (`x.yaml` beside `x.yml`).

    Only the first in name order is ever used, so the other is edited in vain; `fxlab check`
    reports each such pair.
    """
    messages: list[str] = []
    for d in preset_dirs(effect_dir, preset_roots, effect_name):
        try:
            entries = sorted(p for p in d.iterdir() if _is_preset_file(p))
        except OSError:
            continue
        by_stem: dict[str, list[Path]] = {}
        for p in entries:
            by_stem.setdefault(p.stem, []).append(p)
        for stem, files in by_stem.items():
            if len(files) > 1:
                others = ", ".join(f.name for f in files[1:])
                messages.append(f"{files[0]}: preset '{stem}' is also defined by {others} in the same folder, "
                                f"which is ignored; remove or rename one")  # fmt: skip
    return messages


def _looks_like_path(ref: str) -> bool:
    seps = [os.sep] + ([os.altsep] if os.altsep else [])
    return any(s in ref for s in seps) or ref.endswith(PRESET_SUFFIXES)


def resolve_preset(ref: str, effect_name: str, effect_dir: Path, preset_roots: PresetRoots) -> Path:
    """A preset name of the effect, or a path to a preset file -> the file to load."""
    if _looks_like_path(ref):
        candidate = Path(ref)
        if candidate.is_file():
            return candidate
        if os.sep in ref or (os.altsep and os.altsep in ref):
            raise PresetError([PresetIssue(ref, None, None, "no such preset file")])
        ref = candidate.stem  # "sunset.yaml" with no such file here: try it as a name
    available = list_presets(effect_name, effect_dir, preset_roots)
    if ref in available:
        return available[ref]
    if available:
        near = closest_name(ref, available)
        hint = f"did you mean {near!r}? " if near else ""
        listing = f"{hint}available: {', '.join(sorted(available))}"
    else:
        where = " or ".join(str(d) for d in preset_dirs(effect_dir, preset_roots, effect_name))
        listing = f"the effect has no presets (looked in {where})"
    message = f"no preset {ref!r} for effect {effect_name!r}; {listing}"
    raise PresetError([PresetIssue(ref, None, None, message)])


def save_preset(preset: Preset, params: Sequence[ParamSpec], path: Path, force: bool = False) -> None:
    """Write the preset atomically, refusing to write a file that `fxlab check` would reject.

    Raises PresetError (nothing written) for values that do not fit `params`, and
    fxlab.atomic.WriteError for a read-only file (replaced only with `force`).
    """
    text = dump_preset(preset, params)
    size = len(text.encode("utf-8"))
    if size > yamlio.MAX_YAML_BYTES:
        message = f"preset would be {size} bytes, over the {yamlio.MAX_YAML_BYTES} byte limit for YAML"
        raise PresetError([PresetIssue(str(path), None, None, message)])
    parse_preset(text, str(path), params, preset.effect, strict=True)
    atomic_write_text(path, text, make_parents=True, force=force)
