"""C/C++ header export: it compiles warning-free as C99 and C++17, and a program built against it
prints back exactly the preset's values (floats at 32-bit precision)."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from fxlab.export.common import ExportJob, flat, prepare
from fxlab.export.header import export_header, macro_name
from tests.unit.test_export_common import every_kind_effect, shipped_job, shipped_presets

DECL = re.compile(r"^static const (float|int|unsigned int|char) (\w+)((?:\[\d*\])*) = ", re.MULTILINE)
COMPILERS = [("gcc", "c", "-std=c99"), ("g++", "c++", "-std=c++17")]


def _program(header: Path) -> tuple[str, list[str]]:
    """A main() printing every constant of the header, one number (or string) per line."""
    body: list[str] = []
    names: list[str] = []
    for ctype, name, dims in DECL.findall(header.read_text()):
        names.append(name)
        if ctype == "char":
            body.append(f'    printf("%s\\n", {name});')
            continue
        sizes = [int(d) for d in re.findall(r"\[(\d+)\]", dims)]
        fmt = {"float": "%.9g", "int": "%d", "unsigned int": "%u"}[ctype]
        index = "".join(f"[i{k}]" for k in range(len(sizes)))
        loops = "".join(f"for (int i{k} = 0; i{k} < {n}; ++i{k}) " for k, n in enumerate(sizes))
        cast = "(double)" if ctype == "float" else ""
        body.append(f'    {loops}printf("{fmt}\\n", {cast}{name}{index});')
    head = f'#include <stdio.h>\n#include "{header.name}"\nint main(void) {{\n'
    text = head + "\n".join(body) + "\n    return 0;\n}\n"
    return text, names


def _expected(job: ExportJob) -> list[str]:
    out: list[str] = []
    for p in job.params():
        value = job.values[p.name]
        if p.glsl.is_sampler:
            out.append(value if isinstance(value, str) else "")
            continue
        for c in flat(value):
            if p.glsl.base == "float":
                out.append(f"{float(np.float32(c)):.9g}")
            else:
                out.append(str(int(c)))
    return out


def _build_and_run(job: ExportJob, tmp: Path) -> None:
    header = tmp / f"{job.stem}.h"
    export_header(job, header)
    source, names = _program(header)
    assert len(names) == len(job.params()), "one constant per parameter"
    assert len(set(names)) == len(names)
    for compiler, lang, std in COMPILERS:
        if shutil.which(compiler) is None:
            pytest.skip(f"{compiler} is not installed")
        exe = tmp / f"print_{lang.replace('+', 'p')}"
        src = tmp / f"main.{'c' if lang == 'c' else 'cpp'}"
        src.write_text(source)
        build = subprocess.run([compiler, std, "-Wall", "-Wextra", "-Werror",
                                "-I", str(tmp), str(src), "-o", str(exe)],
                               capture_output=True, text=True, timeout=60)  # fmt: skip
        assert build.returncode == 0, build.stderr
        run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=30)
        assert run.stdout.splitlines() == _expected(job), compiler


@pytest.mark.parametrize(("effect", "preset"), [s for s in shipped_presets() if s[1] is not None])
def test_shipped_headers_compile_and_hold_the_preset(tmp_path: Path, effect: str, preset: str) -> None:
    _build_and_run(shipped_job(effect, preset), tmp_path)


def test_every_kind_header_compiles_and_holds_every_value(tmp_path: Path) -> None:
    effect = every_kind_effect(tmp_path / "k")
    job = prepare(effect, {"seed": 2**32 - 1, "cells": [-(2**31), 2**31 - 1], "gain": 1e-7, "soft": 3e38}, "p")
    _build_and_run(job, tmp_path)
    text = (tmp_path / "k_p.h").read_text()
    assert "enum { K_MODE_OFF = 0, K_MODE_SOFT_LIGHT = 1, K_MODE_HARD = 2 };" in text
    assert "static const float K_SKEW[2][3] = {{1.0f, 0.5f, 0.25f}, {0.125f, 1.0f, 0.5f}};" in text
    assert "static const float K_POINTS[2][3] = " in text
    assert 'static const char K_RAMP[] = "textures/ramp.png";' in text


def test_macro_names() -> None:
    assert macro_name("specExponent") == "SPEC_EXPONENT"
    assert macro_name("HDRScale") == "HDR_SCALE"
    assert macro_name("light0Pos") == "LIGHT0_POS"
    assert macro_name("u_time") == "U_TIME"
