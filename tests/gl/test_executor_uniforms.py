"""The executor on headless llvmpipe: uniform types, arrays and column-major matrices.

Split from the executor suite by topic (helpers: executor_kit).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tests.gl.executor_kit import run, write_effect

pytestmark = pytest.mark.gl


# -- uniforms --------------------------------------------------------------------------------

UNIFORMS = """
out vec4 o0;
out vec4 o1;
out vec4 o2;
out vec4 o3;
out vec4 o4;
uniform float scalar = 1.5;
uniform int count = 3;
uniform uint big = 7u;
uniform bool flag = false;
uniform bvec2 flags = bvec2(false, true);
uniform ivec3 cells = ivec3(1, 2, 3);
uniform vec3 tint = vec3(0.1, 0.2, 0.3);  // @color
uniform mat3 basis = mat3(1.0);
uniform mat4 xform = mat4(1.0);
uniform vec3 points[3];
uniform float w[11];
void main() {
    o0 = vec4(scalar, float(count), float(big), flag ? 1.0 : 0.0);
    o1 = vec4(float(flags.x), float(flags.y), float(cells.y), float(cells.z));
    o2 = vec4(basis[0][1], basis[1][0], basis[2][1], xform[3][0]);  // m[column][row]
    o3 = vec4(points[0].x, points[1].y, points[2].z, tint.b);
    o4 = vec4(w[0], w[1], w[2], w[3]);  // the rest of w is unused: the active array is shorter
}
"""


def test_uniform_types_arrays_and_column_major_matrices(gl_ctx: Any, tmp_path: Path) -> None:
    yaml = ("resources:\n" + "".join(f"  r{i}: {{format: rgba32f, size: [2, 2]}}\n" for i in range(1, 5))
            + "passes:\n  - {name: u, fragment: u.frag, writes: [output, r1, r2, r3, r4]}\n"
            "  - {name: out, fragment: u.frag, writes: [output]}\n")  # fmt: skip
    yaml = yaml.replace("resources:\n", "resources:\n  output: {format: rgba32f, size: [2, 2]}\n")
    root = write_effect(tmp_path / "uniforms", yaml, {"u.frag": UNIFORMS})
    basis = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0)  # column-major: columns (1,2,3), (4,5,6), (7,8,9)
    xform = tuple(float(v) for v in range(16))  # column 3 = (12, 13, 14, 15)
    values = {"scalar": -2.25, "count": 42, "big": 4000000000, "flag": True, "flags": (True, False),
              "cells": (5, -6, 7), "tint": (0.5, 0.6, 0.7), "basis": basis, "xform": xform,
              "points": ((1.0, 2.0, 3.0), (4.0, 5.0, 6.0), (7.0, 8.0, 9.0)),
              "w": tuple(0.5 * k for k in range(11))}  # fmt: skip
    renderer, result = run(gl_ctx, root, (2, 2), values, keep=("u",))
    try:
        cap = result.captures
        np.testing.assert_array_equal(cap["u:output"][0, 0], [-2.25, 42.0, 4e9, 1.0])
        np.testing.assert_array_equal(cap["u:r1"][0, 0], [1.0, 0.0, -6.0, 7.0])
        np.testing.assert_array_equal(cap["u:r2"][0, 0], [2.0, 4.0, 8.0, 12.0])
        np.testing.assert_allclose(cap["u:r3"][0, 0], [1.0, 5.0, 9.0, 0.7], rtol=1e-7)
        np.testing.assert_array_equal(cap["u:r4"][0, 0], [0.0, 0.5, 1.0, 1.5])
        renderer.render()  # defaults from the GLSL initialisers
        np.testing.assert_array_equal(renderer.output_image()[0, 0], [1.5, 3.0, 7.0, 0.0])
    finally:
        renderer.release()
