"""The application layer: what every front end (CLI, workbench, exporters, pytest plugin) shares.

`open_effect` resolves an effect and a preset in a project and loads both once; `session`
is one open effect in the workbench (renderer, presets, watcher, reload); `params_model`
holds the values a user edits (undo, A/B); `usage` has the command-line helpers (sizes,
user-facing errors) that commands import instead of the entry point.
"""
