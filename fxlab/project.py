"""Which project fxlab works in: its effect, preset and golden folders, found like pytest's rootdir.

From the working folder upward, the first `fxlab.toml`, or `pyproject.toml` with a
`[tool.fxlab]` table, is the project file; paths in it are relative to its folder. Without
one, the working folder is the project, with its `effects/`, `presets/` and `tests/golden/`.
fxlab's shipped effects and presets stay available under their names as a library, below the
project's own (a project effect of the same name wins), unless the project sets
`library = false`. `--project DIR` (or `use_project`) skips the search. Pure Python.

    # fxlab.toml                       # or the same keys under [tool.fxlab] in pyproject.toml
    effects = ["effects"]              # folders holding effect folders, first wins
    presets = ["presets"]              # folders holding <effect>/<name>.yaml
    golden = "tests/golden"            # golden images for `fxlab snapshot` and the pytest plugin
    include = ["shaders"]              # extra #include folders for every effect
    library = true                     # fxlab's shipped effects under their names
    editor = "code -g {file}:{line}"   # the workbench's "jump to editor" (default: $VISUAL / $EDITOR)
    [snapshot]
    size = [128, 128]                  # for effects and presets that set none
    jobs = 1
    timeout = 120                      # seconds per case
    report = "out/snapshot-report"
    [export]
    out = "exports"                    # default folder for `fxlab export`
"""

from __future__ import annotations

import os
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from fxlab.peer.detect import detect

PROJECT_FILE = "fxlab.toml"
PYPROJECT = "pyproject.toml"
MAX_PROJECT_BYTES = 256 * 1024  # a project file is a few lines; anything bigger is not one
PACKAGE_DIR = Path(__file__).resolve().parent
TOP_KEYS = ("effects", "presets", "golden", "include", "library", "snapshot", "export", "editor")
SNAPSHOT_KEYS = ("size", "jobs", "timeout", "report")
EXPORT_KEYS = ("out",)


class ProjectError(Exception):
    """A project file that cannot be used; the message names the file and the key."""


@dataclass(frozen=True)
class Library:
    """fxlab's shipped effects and presets: package data when installed, the checkout's folders otherwise."""

    effects: Path
    presets: Path
    chains: Path  # post chains (depth of field, tone map) that effects use as sub-graphs


def shipped_library() -> Library | None:
    """The shipped effects and presets: `fxlab/_shipped/` in a wheel, the checkout's `effects/` in a clone."""
    for base in (PACKAGE_DIR / "_shipped", PACKAGE_DIR.parent):
        if (base / "effects").is_dir():
            return Library(base / "effects", base / "presets", base / "chains")
    return None


@dataclass(frozen=True)
class SnapshotDefaults:
    size: tuple[int, int] | None = None
    jobs: int | None = None
    timeout: float | None = None
    report: Path | None = None


@dataclass(frozen=True)
class Project:
    root: Path
    config: Path | None  # the project file, None when the folder's defaults are used
    effect_dirs: tuple[Path, ...]
    preset_dirs: tuple[Path, ...]
    golden_dir: Path
    include_paths: tuple[Path, ...] = ()
    snapshot: SnapshotDefaults = field(default_factory=SnapshotDefaults)
    export_dir: Path | None = None
    library: Library | None = None
    editor: str | None = None  # the workbench's "jump to editor" command, with {file} and {line}

    def search_dirs(self) -> list[Path]:
        """Folders holding the project's own effect folders: $FXLAB_EFFECTS_PATH entries, then the project's."""
        extra = [Path(p) for p in os.environ.get("FXLAB_EFFECTS_PATH", "").split(os.pathsep) if p]
        return [*extra, *self.effect_dirs]

    def own_effects(self) -> dict[str, Path]:
        """The project's effects, name -> folder; the first folder that has a name wins."""
        return _effects_in(self.search_dirs())

    def library_effects(self) -> dict[str, Path]:
        """Shipped effects the project does not shadow (none when the project is fxlab's own checkout)."""
        if self.library is None:
            return {}
        own = self.own_effects()
        mine = {_resolved(p) for p in own.values()}
        shipped = _effects_in([self.library.effects])
        return {n: p for n, p in shipped.items() if n not in own and _resolved(p) not in mine}

    def effects(self) -> dict[str, Path]:
        """Every effect by name: the project's, then the library's."""
        return {**self.library_effects(), **self.own_effects()}

    def is_library_effect(self, folder: Path) -> bool:
        return self.library is not None and _inside(folder, self.library.effects)

    def preset_roots(self, effect_folder: Path) -> list[Path]:
        """Folders holding `<effect>/<name>.yaml` for this effect: the project's, then the library's for its own."""
        roots = list(self.preset_dirs)
        if self.library is not None and self.is_library_effect(effect_folder):
            roots.append(self.library.presets)
        return roots

    def save_dir(self, effect_folder: Path, effect_name: str) -> Path:
        """Where a new preset of this effect goes: the project's first preset folder, or beside the effect."""
        inside_project = any(_inside(effect_folder, d) for d in self.effect_dirs)
        if self.preset_dirs and (inside_project or self.is_library_effect(effect_folder)):
            return self.preset_dirs[0] / effect_name
        return effect_folder / "presets"

    def describe(self) -> str:
        return str(self.config) if self.config else f"{self.root} (no project file: folder defaults)"


def _resolved(p: Path) -> Path:
    try:
        return p.resolve()
    except OSError:
        return p


def _inside(path: Path, folder: Path) -> bool:
    return _resolved(path).is_relative_to(_resolved(folder))


def _effects_in(bases: Iterable[Path]) -> dict[str, Path]:
    found: dict[str, Path] = {}
    for base in bases:
        try:
            children = sorted(base.iterdir())
        except OSError:  # a folder that is missing or unreadable holds no effects
            continue
        for child in children:
            if (child / "effect.yaml").is_file() and child.name not in found:
                found[child.name] = child
        for child in children:  # ISF, Shadertoy and glslViewer shaders beside them (docs/peer-formats.md)
            if child.stem not in found and detect(child) is not None:
                found[child.stem] = child
    return found


# -- reading a project file -------------------------------------------------------------------


_TABLES: dict[tuple[Path, int, int], Mapping[str, object] | None] = {}  # (file, mtime, size) -> settings


def _table(path: Path) -> Mapping[str, object] | None:
    """The fxlab settings in a project file (None for a pyproject.toml without [tool.fxlab]).

    Every effect lookup asks for the current project, so a file is parsed again only when its
    modification time or size changed.
    """
    try:
        st = path.stat()
    except OSError as exc:
        raise ProjectError(f"{path}: cannot read ({exc})") from None
    key = (path, st.st_mtime_ns, st.st_size)
    if key not in _TABLES:
        if len(_TABLES) > 64:
            _TABLES.clear()
        _TABLES[key] = _parse_table(path)
    return _TABLES[key]


def _parse_table(path: Path) -> Mapping[str, object] | None:
    try:
        size = path.stat().st_size
        if size > MAX_PROJECT_BYTES:
            raise ProjectError(f"{path}: {size} bytes, over the {MAX_PROJECT_BYTES} byte limit for a project file")
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ProjectError(f"{path}: not valid TOML: {exc}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ProjectError(f"{path}: cannot read ({exc})") from None
    if path.name == PYPROJECT:
        tool = data.get("tool")
        table = tool.get("fxlab") if isinstance(tool, dict) else None
        if table is None:
            return None
        if not isinstance(table, dict):
            raise ProjectError(f"{path}: [tool.fxlab] must be a table")
        return table
    return data


def _where(path: Path, key: str) -> str:
    return f"{path}: {'[tool.fxlab] ' if path.name == PYPROJECT else ''}'{key}'"


def _check_keys(table: Mapping[str, object], allowed: tuple[str, ...], path: Path, prefix: str = "") -> None:
    import difflib

    for key in table:
        if key not in allowed:
            close = difflib.get_close_matches(key, allowed, n=1)
            hint = f"; did you mean '{prefix}{close[0]}'?" if close else ""
            raise ProjectError(f"{_where(path, prefix + key)} is not a setting{hint} (known: {', '.join(allowed)})")


def _paths(raw: object, key: str, path: Path) -> tuple[Path, ...]:
    items = [raw] if isinstance(raw, str) else raw
    if not isinstance(items, list) or not all(isinstance(x, str) and x for x in items):
        raise ProjectError(f"{_where(path, key)} must be a folder or a list of folders (strings)")
    return tuple((path.parent / str(x)).resolve() for x in items)


def _one_path(raw: object, key: str, path: Path) -> Path:
    if not isinstance(raw, str) or not raw:
        raise ProjectError(f"{_where(path, key)} must be a folder (a string)")
    return (path.parent / raw).resolve()


def _whole(raw: object, key: str, path: Path, low: int, high: int) -> int:
    if isinstance(raw, bool) or not isinstance(raw, int) or not low <= raw <= high:
        raise ProjectError(f"{_where(path, key)} must be a whole number in {low}..{high}, got {raw!r}")
    return raw


def _snapshot(raw: object, path: Path) -> SnapshotDefaults:
    if not isinstance(raw, dict):
        raise ProjectError(f"{_where(path, 'snapshot')} must be a table")
    _check_keys(raw, SNAPSHOT_KEYS, path, "snapshot.")
    size = None
    if "size" in raw:
        s = raw["size"]
        if not (isinstance(s, list) and len(s) == 2):
            raise ProjectError(f"{_where(path, 'snapshot.size')} must be [width, height], got {s!r}")
        size = (_whole(s[0], "snapshot.size", path, 1, 4096), _whole(s[1], "snapshot.size", path, 1, 4096))
    jobs = _whole(raw["jobs"], "snapshot.jobs", path, 0, 1024) if "jobs" in raw else None
    timeout = None
    if "timeout" in raw:
        t = raw["timeout"]
        if isinstance(t, bool) or not isinstance(t, int | float) or not 0 <= t < float("inf"):
            raise ProjectError(f"{_where(path, 'snapshot.timeout')} must be seconds >= 0, got {t!r}")
        timeout = float(t)
    report = _one_path(raw["report"], "snapshot.report", path) if "report" in raw else None
    return SnapshotDefaults(size, jobs, timeout, report)


def read_project(path: Path) -> Project | None:
    """The project a file describes (None for a pyproject.toml without [tool.fxlab]); ProjectError if unusable."""
    path = path.resolve()
    table = _table(path)
    if table is None:
        return None
    _check_keys(table, TOP_KEYS, path)
    root = path.parent
    library = table.get("library", True)
    if not isinstance(library, bool):
        raise ProjectError(f"{_where(path, 'library')} must be true or false, got {library!r}")
    export = table.get("export", {})
    if not isinstance(export, dict):
        raise ProjectError(f"{_where(path, 'export')} must be a table")
    _check_keys(export, EXPORT_KEYS, path, "export.")
    return Project(
        root=root,
        config=path,
        effect_dirs=_paths(table.get("effects", ["effects"]), "effects", path),
        preset_dirs=_paths(table.get("presets", ["presets"]), "presets", path),
        golden_dir=_one_path(table.get("golden", "tests/golden"), "golden", path),
        include_paths=_paths(table.get("include", []), "include", path),
        snapshot=_snapshot(table.get("snapshot", {}), path),
        export_dir=_one_path(export["out"], "export.out", path) if "out" in export else None,
        library=shipped_library() if library else None,
        editor=_editor(table.get("editor"), path),
    )


def _editor(raw: object, path: Path) -> str | None:
    if raw is None:
        return None
    if not isinstance(raw, str) or not raw.strip():
        raise ProjectError(f"{_where(path, 'editor')} must be a command (a string), e.g. \"code -g {{file}}:{{line}}\"")
    return raw


def folder_defaults(folder: Path) -> Project:
    """A folder without a project file: its effects/, presets/ and tests/golden/, plus the library."""
    root = folder.resolve()
    return Project(root, None, (root / "effects",), (root / "presets",), root / "tests" / "golden",
                   library=shipped_library())


def find_project_file(start: Path) -> Path | None:
    """The nearest fxlab.toml, or pyproject.toml with [tool.fxlab], from `start` upward."""
    here = start.resolve()
    for folder in (here, *here.parents):
        candidate = folder / PROJECT_FILE
        if candidate.is_file():
            return candidate
        pyproject = folder / PYPROJECT
        if pyproject.is_file() and _table(pyproject) is not None:
            return pyproject
    return None


def discover(start: Path | None = None) -> Project:
    """The project for a folder (default: the working folder), searching upward for a project file."""
    folder = Path.cwd() if start is None else start
    found = find_project_file(folder)
    project = read_project(found) if found is not None else None
    return project or folder_defaults(folder)


def open_project(folder: Path) -> Project:
    """`--project DIR`: that folder's project file, or its defaults; no upward search."""
    folder = Path(folder)
    if folder.is_file():
        project = read_project(folder)
        if project is None:
            raise ProjectError(f"{folder}: has no [tool.fxlab] table")
        return project
    if not folder.is_dir():
        raise ProjectError(f"{folder}: no such project folder")
    for name in (PROJECT_FILE, PYPROJECT):
        candidate = folder / name
        if candidate.is_file():
            project = read_project(candidate)
            if project is not None:
                return project
    return folder_defaults(folder)


PROJECT_ENV = "FXLAB_PROJECT"  # set by `--project`, so worker processes open the same project
_CURRENT: Project | None = None


def use_project(project: Project | None) -> None:
    """Make `project` the one `current_project()` returns, here and in child processes (None: discover again)."""
    global _CURRENT
    _CURRENT = project
    if project is None:
        os.environ.pop(PROJECT_ENV, None)
    else:
        os.environ[PROJECT_ENV] = str(project.config or project.root)


def current_project() -> Project:
    """The project chosen with `use_project` or $FXLAB_PROJECT, else the one found from the working folder."""
    if _CURRENT is not None:
        return _CURRENT
    chosen = os.environ.get(PROJECT_ENV)
    return open_project(Path(chosen)) if chosen else discover()
