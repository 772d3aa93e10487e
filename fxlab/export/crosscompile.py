"""GLSL to SPIR-V to HLSL and GLSL with the Khronos tools, for the engine exports (docs/export.md).

fxlab does not translate shaders by hand: glslang (`glslangValidator`, Debian `glslang-tools`)
compiles a pass's expanded GLSL to OpenGL SPIR-V, which keeps loose uniforms and their names,
and SPIRV-Cross (`spirv-cross`, Debian `spirv-cross`) writes that SPIR-V as HLSL (for Unity) or
as GLSL (for Godot, and for the round trip that checks the HLSL). A missing tool is an
ExportError that names the package to install; a compile error is one that names the pass.

Results are cached per source text in this process: the code does not depend on the values.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from fxlab.export.common import ExportError

GLSLANG = "glslangValidator"
SPIRV_CROSS = "spirv-cross"
PACKAGES = {GLSLANG: "glslang-tools", SPIRV_CROSS: "spirv-cross"}
STAGES = {"vertex": "vert", "fragment": "frag", "geometry": "geom"}
TIMEOUT_S = 60.0
_SAMPLER = re.compile(r"\b_(\w+)_sampler\b")
_REGISTER = re.compile(r"\s*:\s*register\(\w+\)")
_COMBINED_UNITY = re.compile(r"\bSPIRV_Cross_Combined(\w+?)sampler_\1\b")
_COMBINED = re.compile(r"\bSPIRV_Cross_Combined(\w+?)_\1_sampler\b")
_DECL = re.compile(r"^uniform\s+(\w+)\s+(\w+)\s*;", re.M)
_COMBINED_FETCH = re.compile(r"\bSPIRV_Cross_Combined(\w+?)SPIRV_Cross_DummySampler\b")  # texelFetch


def tool(name: str) -> str:
    """Path of a Khronos tool; ExportError saying which Debian package provides it when missing."""
    found = shutil.which(name)
    if found is None:
        raise ExportError([
            f"{name} not found on PATH: the Unity and Godot exports cross-compile shaders with it; "
            f"install the Debian package '{PACKAGES[name]}' (tools/setup.sh does so when run as root: "
            "apt-get install glslang-tools spirv-cross)"
        ])  # fmt: skip
    return found


def missing_tools() -> list[str]:
    """Names of the Khronos tools not on PATH (empty when cross-compiling can run)."""
    return [name for name in PACKAGES if shutil.which(name) is None]


def require_tools() -> None:
    """ExportError naming every missing tool and its Debian package, before anything is written."""
    missing = missing_tools()
    if missing:
        raise ExportError([
            f"{name} not found on PATH (Debian package '{PACKAGES[name]}')" for name in missing
        ] + ["the Unity and Godot exports cross-compile shaders with the Khronos tools: "
             "apt-get install glslang-tools spirv-cross (tools/setup.sh does so when run as root)"])  # fmt: skip


def _run(args: list[str], where: str) -> str:
    try:
        done = subprocess.run(args, capture_output=True, text=True, timeout=TIMEOUT_S, check=False)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise ExportError([f"{where}: {Path(args[0]).name} failed to run ({exc})"]) from None
    if done.returncode != 0:
        log = (done.stdout + done.stderr).strip().splitlines()
        lines = [ln for ln in log if ln.strip() and not ln.endswith((".frag", ".vert", ".geom", ".hlsl"))]
        raise ExportError([f"{where}: {Path(args[0]).name} refused the shader:", *lines[:20]])
    return done.stdout


@lru_cache(maxsize=256)
def _spirv(text: str, stage: str, hlsl: bool, where: str, entry: str = "main") -> bytes:
    with tempfile.TemporaryDirectory(prefix="fxlab-xc-") as tmp:
        src = Path(tmp) / f"shader.{'hlsl' if hlsl else STAGES[stage]}"
        out = Path(tmp) / "shader.spv"
        src.write_text(text, encoding="utf-8")
        args = [tool(GLSLANG), "--aml", "-S", STAGES[stage], "-o", str(out), str(src)]
        if hlsl:  # glslang's HLSL front end; Vulkan SPIR-V (bindings assigned), as HLSL has no GL semantics
            args[1:1] = ["-D", "-V", "--amb", "-e", entry]
        else:  # OpenGL SPIR-V: loose uniforms (with their names and initialisers) are kept
            args[1:1] = ["-G"]
        _run(args, where)
        return out.read_bytes()


def _cross(spirv: bytes, options: tuple[str, ...], where: str) -> str:
    with tempfile.TemporaryDirectory(prefix="fxlab-xc-") as tmp:
        src = Path(tmp) / "shader.spv"
        src.write_bytes(spirv)
        return _run([tool(SPIRV_CROSS), str(src), *options], where)


def glsl_to_spirv(text: str, stage: str, where: str = "shader") -> bytes:
    """OpenGL SPIR-V of one GLSL stage (the expanded source of a pass)."""
    return _spirv(text, stage, False, where)


def hlsl_to_spirv(text: str, stage: str, where: str = "shader", entry: str = "main") -> bytes:
    """SPIR-V of an HLSL stage (entry point `entry`), by glslang's HLSL front end."""
    return _spirv(text, stage, True, where, entry)


@lru_cache(maxsize=256)
def spirv_to_hlsl(spirv: bytes, where: str = "shader") -> str:
    """HLSL (shader model 5.0) as SPIRV-Cross writes it, registers left to the engine and each
    texture's sampler named `sampler_<texture>` (the name Unity pairs with a texture)."""
    text = _cross(spirv, ("--hlsl", "--shader-model", "50"), where)
    text = _REGISTER.sub("", text)
    return _SAMPLER.sub(lambda m: f"sampler_{m.group(1)}", text)


@lru_cache(maxsize=256)
def spirv_to_glsl(spirv: bytes, version: int = 330, where: str = "shader") -> str:
    """Desktop GLSL as SPIRV-Cross writes it; combined image-samplers keep the texture's name."""
    text = _cross(spirv, ("--version", str(version), "--no-es"), where)
    for pattern in (_COMBINED_UNITY, _COMBINED, _COMBINED_FETCH):
        text = _rename_combined(pattern, text)
    return text


def _rename_combined(pattern: re.Pattern[str], text: str) -> str:
    """Combined image-samplers named after their texture. A texture sampled with a sampler and also
    by texelFetch gives two such declarations, which become one; a shadow sampler's plain twin
    (textureSize on a shadow map) becomes the shadow sampler."""
    types = {name: kind for kind, name in _DECL.findall(text)}
    for old in sorted({m.group(0) for m in pattern.finditer(text)}):
        new = pattern.sub(lambda m: m.group(1), old)
        if new in types and types[new] != types.get(old):
            uses = len(re.findall(rf"\b{old}\b", text)) - 1
            if uses != len(re.findall(rf"textureSize\({old}\b", text)):
                continue  # a shadow sampler's plain twin read by texelFetch keeps SPIRV-Cross's name
            text = re.sub(rf"^uniform\s+\w+\s+{old}\s*;\n", "", text, flags=re.M)  # size only: any
            text = re.sub(rf"\b{old}\b", new, text)  # sampler type has it
            continue
        decl = f"uniform {types.get(old, '')} {new};"
        text = re.sub(rf"\b{old}\b", new, text)
        first = text.find(decl)
        if first >= 0:  # keep the first declaration only
            head, tail = text[: first + len(decl)], text[first + len(decl) :]
            text = head + tail.replace(decl + "\n", "")
        types[new] = types.get(old, "")
    return text


@dataclass(frozen=True)
class CrossCompiled:
    """One stage of a pass in both target languages."""

    stage: str
    hlsl: str
    glsl: str


def cross_compile(text: str, stage: str, where: str = "shader") -> CrossCompiled:
    """GLSL source -> SPIR-V -> HLSL and GLSL; ExportError naming `where` if a tool refuses it."""
    spirv = glsl_to_spirv(text, stage, where)
    return CrossCompiled(stage, spirv_to_hlsl(spirv, where), spirv_to_glsl(spirv, 330, where))


__all__ = [
    "CrossCompiled",
    "cross_compile",
    "glsl_to_spirv",
    "hlsl_to_spirv",
    "missing_tools",
    "require_tools",
    "spirv_to_glsl",
    "spirv_to_hlsl",
    "tool",
]
