"""Running effects: the executor, its passes, resources and benchmarks.

This package file stays free of imports: `fxlab --help` reads TIMING_METHODS from here
without loading numpy, moderngl or the executor.
"""

TIMING_METHODS = ("finish", "timer-query")
"""Per-pass timing methods the executor knows (fxlab.gl.timing); `auto` picks one of them."""
