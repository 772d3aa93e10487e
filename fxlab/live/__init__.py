"""Live reload without GL or widgets: file watching, debouncing, editor save patterns, the
include dependency graph, the reload policy, and the parameter model (values, undo, presets, A/B).

Everything here is pure Python (plus watchdog) and unit-tested on real files; the workbench
(fxlab.ui) drives it from its frame loop.
"""
