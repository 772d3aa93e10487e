"""`fxlab info`, `fxlab new` and `fxlab init`: which project is in use, and starting effects and projects."""

from __future__ import annotations

import argparse
import json
import re
from pathlib import Path
from typing import Any

from fxlab.app.usage import CliError

NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_-]{0,63}$")


def cmd_info(args: argparse.Namespace) -> int:
    from importlib.metadata import PackageNotFoundError, version

    from fxlab.effects import PACKAGE_DIR
    from fxlab.project import current_project

    project = current_project()
    own, library = project.own_effects(), project.library_effects()
    shipped = _names(project.library.effects) if project.library else set()
    shadowed = sorted(n for n, p in own.items() if n in shipped and not project.is_library_effect(p))
    try:
        fxlab_version = version("fxlab")
    except PackageNotFoundError:
        fxlab_version = "unknown"
    goldens = sorted(project.golden_dir.rglob("*.png")) if project.golden_dir.is_dir() else []
    info: dict[str, Any] = {
        "project": str(project.config) if project.config else None,
        "root": str(project.root),
        "effect_dirs": [str(d) for d in project.search_dirs()],
        "effects": {n: str(p) for n, p in own.items()},
        "preset_dirs": [str(d) for d in project.preset_dirs],
        "golden_dir": str(project.golden_dir),
        "goldens": len(goldens),
        "include_paths": [str(d) for d in project.include_paths],
        "library": str(project.library.effects) if project.library else None,
        "library_effects": {n: str(p) for n, p in library.items()},
        "shadowed": shadowed,
        "snapshot": {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(project.snapshot).items()},
        "export_dir": str(project.export_dir) if project.export_dir else None,
        "fxlab": {"version": fxlab_version, "package": str(PACKAGE_DIR)},
        "renderer": None if args.no_gl else _renderer(),
    }
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    rows = [
        ("project", project.describe()),
        ("effects", _dirs(project.search_dirs()) + f"  ({len(own)}: {', '.join(own) or 'none'})"),
        ("presets", _dirs(project.preset_dirs)),
        ("golden", f"{_dirs([project.golden_dir])} ({len(goldens)} images)"),
    ]
    if project.include_paths:
        rows.append(("include", _dirs(project.include_paths)))
    if project.library is None:
        rows.append(("library", "off (library = false)"))
    else:
        same = any(project.is_library_effect(d / "x") for d in project.effect_dirs)
        names = "the project's own effects folder" if same and not library else ", ".join(library) or "none"
        lib = f"{project.library.effects} ({len(library)}: {names})"
        rows.append(("library", lib + (f"; shadowed by the project: {', '.join(shadowed)}" if shadowed else "")))
    snap = project.snapshot
    if any(v is not None for v in vars(snap).values()):
        parts = [f"{k} {v if not isinstance(v, tuple) else 'x'.join(map(str, v))}"
                 for k, v in vars(snap).items() if v is not None]
        rows.append(("snapshot", ", ".join(parts)))
    if project.export_dir:
        rows.append(("export", str(project.export_dir)))
    rows.append(("fxlab", f"{fxlab_version} at {PACKAGE_DIR}"))
    if not args.no_gl:
        r = info["renderer"]
        rows.append(("renderer", r["error"] if "error" in r else f"{r['renderer']} (GL {r['version']}, {r['vendor']})"))
    width = max(len(k) for k, _ in rows)
    for key, value in rows:
        print(f"{key.ljust(width)}  {value}")
    return 0


def _names(folder: Path) -> set[str]:
    return {p.name for p in folder.iterdir() if (p / "effect.yaml").is_file()} if folder.is_dir() else set()


def _dirs(dirs: Any) -> str:
    return ", ".join(f"{d}{'' if Path(d).is_dir() else ' (missing)'}" for d in dirs) or "none"


def _renderer() -> dict[str, Any]:
    from fxlab.gl.context import GLUnavailable, renderer_info
    from fxlab.runtime.render import shared_context

    try:
        return dict(renderer_info(shared_context()).as_dict())
    except GLUnavailable as exc:
        return {"error": f"no GL context: {exc}"}


def _write_new(files: dict[Path, str], force: bool) -> None:
    from fxlab.atomic import atomic_write_text

    existing = [p for p in files if p.exists()]
    if existing and not force:
        raise CliError(f"{existing[0]} exists; pass --force to overwrite "
                       f"({len(existing)} file(s) would be replaced)")
    for path, text in files.items():
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_text(path, text)
        print(f"wrote {path}")


def cmd_new(args: argparse.Namespace) -> int:
    from fxlab.app.templates import effect_files, preset_text
    from fxlab.project import current_project

    name = args.name
    if not NAME.match(name):
        raise CliError(f"'{name}' is not an effect name: start with a letter; letters, digits, - and _ (at most 64)")
    project = current_project()
    base = Path(args.dir) if args.dir else (project.effect_dirs[0] if project.effect_dirs else project.root / "effects")
    folder = base / name
    presets = (project.preset_dirs[0] / name) if project.preset_dirs and not args.dir else folder / "presets"
    files = {folder / rel: text for rel, text in effect_files(name, args.template).items()}
    files[presets / "default.yaml"] = preset_text(name, args.template)
    _write_new(files, args.force)
    print(f"next: fxlab check {name} && fxlab render {name} --preset default && fxlab open {name}")
    return 0


def cmd_init(args: argparse.Namespace) -> int:
    from fxlab.app.templates import PROJECT_TOML, PYTEST_TEST
    from fxlab.project import PROJECT_FILE, PYPROJECT, read_project

    root = Path(args.dir)
    if not root.is_dir():
        raise CliError(f"{root}: no such folder")
    pyproject = root / PYPROJECT
    if pyproject.is_file() and read_project(pyproject) is not None and not args.force:
        raise CliError(f"{pyproject} already has a [tool.fxlab] table; pass --force to add {PROJECT_FILE} anyway")
    _write_new({root / PROJECT_FILE: PROJECT_TOML, root / "tests" / "test_fxlab_goldens.py": PYTEST_TEST}, args.force)
    for sub in ("effects", "presets", "tests/golden"):
        (root / sub).mkdir(parents=True, exist_ok=True)
    print(f"made {root / 'effects'}, {root / 'presets'} and {root / 'tests' / 'golden'}")
    print("next: fxlab new my_effect && fxlab snapshot --update && pytest")
    return 0


def register(sub: Any) -> None:
    """Add `fxlab info`, `fxlab new` and `fxlab init`."""
    from fxlab.app.templates import TEMPLATES

    text = "show the project in use: its file, effect, preset and golden folders, the library and the renderer"
    p = sub.add_parser("info", help=text, description=text)
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.add_argument("--no-gl", action="store_true", help="do not open a GL context to name the renderer")
    p.set_defaults(func=cmd_info)

    text = "write a new working effect (annotated shaders, effect.yaml) and a default preset into the project"
    p = sub.add_parser("new", help=text, description=text)
    p.add_argument("name", metavar="EFFECT")
    p.add_argument("--template", choices=TEMPLATES, default="single",
                   help="single: one fullscreen pass; mesh: a lit sphere; post: a scene and a post pass; "
                        "multipass: mesh, separable blur and glow composite (default single)")
    p.add_argument("--dir", help="folder to create the effect in (default: the project's first effects folder); "
                                 "its preset then goes in the effect's own presets/")
    p.add_argument("--force", action="store_true", help="overwrite files that exist")
    p.set_defaults(func=cmd_new)

    text = "make a folder an fxlab project: fxlab.toml, effects/, presets/, tests/golden/ and a pytest file"
    p = sub.add_parser("init", help=text, description=text)
    p.add_argument("dir", nargs="?", default=".", help="the project folder (default: the working folder)")
    p.add_argument("--force", action="store_true", help="overwrite files that exist")
    p.set_defaults(func=cmd_init)
