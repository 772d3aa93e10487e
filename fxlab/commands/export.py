"""`fxlab export` and `fxlab import`: presets to engines and back (docs/export.md).

Every user mistake ends in one clear message and exit code 2: an unknown effect or preset,
a preset value out of range or of the wrong type (named with its key and line), a file the
importer cannot read. What a format cannot hold is listed by name as a warning (exit 1
with --strict), never dropped silently.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from fxlab.atomic import is_stream
from fxlab.export import FORMATS

if TYPE_CHECKING:  # the exporters load numpy: imported where a command runs, not by `fxlab --help`
    from fxlab.export.common import ExportJob, ExportResult, ImportResult

SUFFIX = {"json": ".json", "header": ".h", "glsl": "", "unity": "", "godot": "", "gltf": "", "isf": ".fs"}
IMPORTERS = {".json": "json", ".mat": "unity", ".tres": "godot", ".gltf": "gltf"}


def _writer(fmt: str) -> Callable[[ExportJob, Path], ExportResult]:
    if fmt == "json":
        from fxlab.export.json_format import export_json

        return export_json
    if fmt == "glsl":
        from fxlab.export.glsl_bake import export_glsl

        return export_glsl
    if fmt == "unity":
        from fxlab.export.unity import export_unity

        return export_unity
    if fmt == "godot":
        from fxlab.export.godot import export_godot

        return export_godot
    if fmt == "gltf":
        from fxlab.export.gltf import export_gltf

        return export_gltf
    if fmt == "isf":
        from fxlab.export.isf_format import export_isf

        return export_isf
    from fxlab.export.header import export_header

    return export_header


def export_effect(
    effect_ref: str, preset_ref: str | None, fmt: str, out: Path | None, force: bool = False
) -> ExportResult:
    """Load, validate (strictly: a bad preset value is refused by key) and write one export.

    An explicit `out` file that exists is replaced only with `force`; the effect's own files
    (effect.yaml, shaders, includes) are never written, with or without it.
    """
    from fxlab.app.opening import open_effect
    from fxlab.export.common import prepare

    opened = open_effect(effect_ref, preset_ref, strict=True)
    for w in opened.preset_warnings:
        print(f"warning: {w}", file=sys.stderr)
    values: dict[str, object] = dict(opened.values)
    name, description = "defaults", ""
    if opened.preset is not None:
        name, description = opened.preset.name, opened.preset.description
    job = prepare(opened.effect, values, name, description)
    base = opened.project.export_dir or Path("exports")
    target = out or base / fmt / f"{job.stem}{SUFFIX[fmt]}"
    _refuse_overwrite(opened.effect.dependencies(), target, folder=not SUFFIX[fmt], explicit=out is not None,
                      force=force)  # fmt: skip
    return _writer(fmt)(job, target)


def _refuse_overwrite(sources: frozenset[Path], target: Path, folder: bool, explicit: bool, force: bool) -> None:
    """No export lands on the effect's own files; an existing file needs --force."""
    from fxlab.export.common import ExportError

    resolved = target.resolve()
    if folder:
        inside = sorted(str(p) for p in sources if p.is_relative_to(resolved))
        if inside:
            raise ExportError([f"{target}: the folder holds the effect's own files ({inside[0]}); "
                               "choose another --out"])  # fmt: skip
        return
    if resolved in sources:
        raise ExportError([f"{target}: is one of the effect's own source files; choose another --out"])
    if explicit and target.exists() and not force and not is_stream(target):
        raise ExportError([f"{target}: exists; pass --force to replace it"])


def cmd_export(args: argparse.Namespace) -> int:
    from fxlab.export.common import ExportError

    if args.out == "-" and args.to in ("json", "header"):
        return _to_stdout(args)
    try:
        out = Path(args.out) if args.out else None
        result = export_effect(args.effect, args.preset, args.to, out, force=args.force)
    except ExportError as exc:
        for m in exc.messages:
            print(f"fxlab export: {m}", file=sys.stderr)
        return 2
    for f in result.files:
        print(f"wrote {f}")
    for item in result.unsupported:
        print(f"warning: not expressible in {args.to}, not exported: {item}", file=sys.stderr)
    for note in result.notes:
        print(f"note: {note}", file=sys.stderr)
    return 1 if args.strict and result.unsupported else 0


def _to_stdout(args: argparse.Namespace) -> int:
    import tempfile

    from fxlab.export.common import ExportError

    with tempfile.TemporaryDirectory() as tmp:
        target = Path(tmp) / f"export{SUFFIX[args.to]}"
        try:
            export_effect(args.effect, args.preset, args.to, target)
        except ExportError as exc:
            for m in exc.messages:
                print(f"fxlab export: {m}", file=sys.stderr)
            return 2
        sys.stdout.write(target.read_text(encoding="utf-8"))
    return 0


def import_file(path: Path, effect_ref: str, fmt: str | None = None) -> tuple[object, ImportResult]:
    """Read an exported/engine file back into validated values for the effect."""
    from fxlab.app.opening import open_effect
    from fxlab.export.common import ExportError

    effect = open_effect(effect_ref).effect
    kind = fmt or IMPORTERS.get(path.suffix.lower())
    if kind is None:
        known = ", ".join(f"{s} ({k})" for s, k in IMPORTERS.items())
        raise ExportError([f"{path}: cannot tell the format from '{path.suffix}'; use one of {known} or --format"])
    if not path.is_file():
        raise ExportError([f"{path}: no such file"])
    if kind == "json":
        from fxlab.export.json_format import read_json

        return effect, read_json(path, effect)
    if kind == "unity":
        from fxlab.export.unity_import import read_mat

        return effect, read_mat(path, effect)
    if kind == "gltf":
        from fxlab.export.gltf_import import read_gltf

        return effect, read_gltf(path, effect)
    from fxlab.export.godot_import import read_tres

    return effect, read_tres(path, effect)


def cmd_import(args: argparse.Namespace) -> int:
    from fxlab.effects import Effect
    from fxlab.export.common import ExportError
    from fxlab.presets.model import Preset
    from fxlab.presets.store import save_preset

    path = Path(args.file)
    try:
        effect, result = import_file(path, args.effect, args.format)
    except ExportError as exc:
        for m in exc.messages:
            print(f"fxlab import: {m}", file=sys.stderr)
        return 2
    assert isinstance(effect, Effect)
    out = Path(args.out)
    if out.suffix not in (".yaml", ".yml"):
        print(f"fxlab import: --out must be a .yaml preset file, not '{out}'", file=sys.stderr)
        return 2
    if out.exists() and not args.force:
        print(f"fxlab import: {out} exists; pass --force to replace it", file=sys.stderr)
        return 2
    for w in result.warnings:
        print(f"warning: {w}", file=sys.stderr)
    preset = Preset(effect.name, out.stem, result.values, description=result.description)
    save_preset(preset, effect.params, out, force=args.force)
    print(f"wrote {out} ({len(result.values)} values)")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add `export` and `import` to the fxlab command line."""
    p = subparsers.add_parser("export", help="export a preset to JSON, baked GLSL, Unity, Godot, glTF or a C header",
                              description="Export an effect's preset for an engine (docs/export.md).")  # fmt: skip
    p.add_argument("effect", help="effect name or folder")
    p.add_argument("--preset", help="preset name or file (default: the effect's defaults)")
    p.add_argument("--to", required=True, choices=FORMATS, help="output format")
    p.add_argument("--out", help="file (json, header; '-' for stdout) or folder (glsl, unity, godot); "
                                 "default exports/FORMAT/EFFECT_PRESET[.json|.h]")  # fmt: skip
    p.add_argument("--strict", action="store_true", help="exit 1 if a value cannot be expressed in the format")
    p.add_argument("--force", action="store_true", help="replace an existing --out file (json, header)")
    p.set_defaults(func=cmd_export)

    q = subparsers.add_parser("import", help="read a JSON, Unity .mat or Godot .tres file back into a preset",
                              description="Import values from an exported or engine file into a preset.")  # fmt: skip
    q.add_argument("file", help="a .json, .mat or .tres file")
    q.add_argument("--effect", required=True, help="the effect the values are for")
    q.add_argument("--out", required=True, help="preset file to write, e.g. presets/EFFECT/NAME.yaml")
    q.add_argument("--format", choices=("json", "unity", "godot", "gltf"),
                   help="override the format the suffix implies")  # fmt: skip
    q.add_argument("--force", action="store_true", help="replace an existing preset file")
    q.set_defaults(func=cmd_import)
