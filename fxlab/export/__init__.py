"""Presets to engines and back: JSON, baked GLSL, Unity, Godot and C/C++ headers (docs/export.md).

Entry points: `common.prepare(effect, values, preset)` validates values into an ExportJob;
`json_format.export_json`, `glsl_bake.export_glsl`, `unity.export_unity`, `godot.export_godot`,
`gltf.export_gltf` and `header.export_header` write one format each and return an ExportResult (files, what the
format could not hold, notes); `json_format.read_json`, `unity_import.read_mat` and
`godot_import.read_tres` read values back (ImportResult).
`fxlab export` and `fxlab import` live in fxlab.commands.export.
"""

FORMATS = ("json", "glsl", "unity", "godot", "gltf", "header", "isf")
"""The formats `fxlab export --to` writes; kept here, free of imports, so the CLI parser loads nothing heavy."""
