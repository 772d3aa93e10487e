"""Imports only run down the layers of docs/architecture.md, and nothing but the entry point imports fxlab.cli.

Every `import` and `from ... import` in the package is read with `ast` (including those inside
functions, which is where fxlab keeps its lazy imports), as are `importlib.import_module` and
`__import__` calls with a literal name.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
PACKAGE = REPO / "fxlab"
ARCHITECTURE = REPO / "docs" / "architecture.md"
LAYER_LINE = re.compile(r"^- L(\d+) [^:]+: (.+)$")


def read_layers(text: str) -> dict[str, int]:
    """`- L3 GL: fxlab.gl, fxlab.x` lines -> {"fxlab.gl": 3, "fxlab.x": 3}."""
    layers: dict[str, int] = {}
    for line in text.splitlines():
        m = LAYER_LINE.match(line.strip())
        if m:
            for name in m.group(2).split(","):
                layers[name.strip()] = int(m.group(1))
    return layers


def layer_of(module: str, layers: dict[str, int]) -> int | None:
    parts = module.split(".")
    for n in range(len(parts), 0, -1):
        hit = layers.get(".".join(parts[:n]))
        if hit is not None:
            return hit
    return None


def module_name(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports_of(path: Path, root: Path) -> list[tuple[int, str]]:
    """(line, module) for every fxlab module a file imports."""
    module = module_name(path, root)
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found: list[tuple[int, str]] = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            # `from fxlab import imageio` imports fxlab.imageio; `from fxlab.x import name` imports fxlab.x
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                is_module = (root.parent / Path(*sub.split("."))).with_suffix(".py").is_file() or (
                    root.parent / Path(*sub.split(".")) / "__init__.py").is_file()
                found.append((node.lineno, sub if is_module else target))
        elif isinstance(node, ast.Call):
            f = node.func
            name = f.attr if isinstance(f, ast.Attribute) else f.id if isinstance(f, ast.Name) else ""
            if name in ("import_module", "__import__") and node.args and isinstance(node.args[0], ast.Constant):
                found.append((node.lineno, str(node.args[0].value)))
    return list(dict.fromkeys((line, m) for line, m in found if m == "fxlab" or m.startswith("fxlab.")))


def violations(root: Path, layers: dict[str, int]) -> list[str]:
    problems = []
    for path in sorted(root.rglob("*.py")):
        module = module_name(path, root)
        own = layer_of(module, layers)
        if own is None:
            if module != "fxlab":
                problems.append(f"{module} is in no layer of docs/architecture.md")
            continue
        where = path.relative_to(root.parent)
        for line, target in imports_of(path, root):
            theirs = layer_of(target, layers)
            if target == "fxlab.cli" and module != "fxlab.cli":
                problems.append(f"{where}:{line}: {module} imports the entry point fxlab.cli")
            elif theirs is not None and theirs > own:
                problems.append(f"{where}:{line}: {module} (L{own}) imports {target} (L{theirs})")
    return problems


def test_the_architecture_document_lists_the_layers() -> None:
    layers = read_layers(ARCHITECTURE.read_text(encoding="utf-8"))
    assert layers["fxlab.cli"] == max(layers.values())
    assert layers["fxlab.gl"] < layers["fxlab.app"] < layers["fxlab.ui"]


def test_no_import_runs_back_up_the_layers() -> None:
    assert violations(PACKAGE, read_layers(ARCHITECTURE.read_text(encoding="utf-8"))) == []


@pytest.mark.parametrize(
    ("module", "source", "expected"),
    [
        ("fxlab/low/a.py", "def f():\n    from fxlab.high import b\n", "fxlab.low.a (L0) imports fxlab.high"),
        ("fxlab/low/a.py", "from ..high import b\n", "fxlab.low.a (L0) imports fxlab.high.b (L1)"),
        ("fxlab/low/a.py", "import importlib\nimportlib.import_module('fxlab.high')\n", "imports fxlab.high (L1)"),
        ("fxlab/high/b.py", "from fxlab.cli import main\n", "imports the entry point fxlab.cli"),
        ("fxlab/other/c.py", "x = 1\n", "fxlab.other.c is in no layer"),
    ],
)
def test_the_checker_catches_an_arrow_back_up(tmp_path: Path, module: str, source: str, expected: str) -> None:
    root = tmp_path / "fxlab"
    for rel, text in {"__init__.py": "", "low/__init__.py": "", "high/__init__.py": "", "high/b.py": "",
                      "cli.py": "", module.removeprefix("fxlab/"): source}.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text(text)
    layers = {"fxlab.low": 0, "fxlab.high": 1, "fxlab.cli": 2}
    found = violations(root, layers)
    assert any(expected in p for p in found), found
    # and the same tree without the offending line is clean
    (root / module.removeprefix("fxlab/")).write_text("")
    assert [p for p in violations(root, layers) if "in no layer" not in p] == []
