"""Write the shipped effects' Unity, Godot and glTF exports (default values) under docs/examples/.

They are committed for a person to open in the engines: `docs/examples/unity/EFFECT/` goes into a
Unity project's `Assets/`, `docs/examples/godot/EFFECT/` at `res://EFFECT/` of a Godot project,
`docs/examples/gltf/EFFECT/` into any glTF viewer (effects with a glTF table only).
Run again after changing an effect or the exporters:

    .venv/bin/python tools/make_export_examples.py
"""

from __future__ import annotations

import sys
from pathlib import Path

from fxlab.effects import list_effects, load_effect
from fxlab.export.common import ExportError, prepare
from fxlab.export.gltf import export_gltf
from fxlab.export.gltf_map import MAPPINGS
from fxlab.export.godot import export_godot
from fxlab.export.unity import export_unity

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "examples"


def main() -> int:
    for name in sorted(list_effects()):
        job = prepare(load_effect(name), {}, "defaults")
        for engine, export in (("unity", export_unity), ("godot", export_godot), ("gltf", export_gltf)):
            if engine == "gltf" and name not in MAPPINGS:
                continue
            try:
                result = export(job, OUT / engine / name)
            except ExportError as exc:
                print("\n".join(exc.messages), file=sys.stderr)
                return 2
            lost = len(result.unsupported)
            print(f"{engine}/{name}: {len(result.files)} files, {lost} things not expressible, "
                  f"{len(result.notes)} notes")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
