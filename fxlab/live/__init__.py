"""Live reload without GL or widgets: file watching, debouncing, editor save patterns, the
include dependency graph and the reload policy.

Everything here is pure Python (plus watchdog) and unit-tested on real files; the workbench
session (fxlab.app.session) drives it from its frame loop.
"""
