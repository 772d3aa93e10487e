"""Packaging hook: the shipped effects and presets travel in the wheel as fxlab/_shipped/.

They live at the top of the repository (effects/, presets/) so the checkout is itself an fxlab
project; a wheel copies them into the package, where fxlab.project.shipped_library finds them.
Editable installs skip the copy: there the checkout's own folders are the library.
Everything else about the package is in pyproject.toml.
"""

from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent
SHIPPED = ("effects", "presets")


class BuildPyWithShipped(build_py):
    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):
            return
        for folder in SHIPPED:
            for src in sorted((ROOT / folder).rglob("*")):
                rel = src.relative_to(ROOT)
                if not src.is_file() or any(p.startswith(".") or p == "__pycache__" for p in rel.parts):
                    continue
                dest = Path(self.build_lib) / "fxlab" / "_shipped" / rel
                self.mkpath(str(dest.parent))
                self.copy_file(str(src), str(dest))


setup(cmdclass={"build_py": BuildPyWithShipped})
