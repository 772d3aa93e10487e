"""What the three translators share: the translated effect, legacy-GLSL shims and the buffer graph.

Peer formats let a pass read its own target (or a later pass's) and see the previous frame.
fxlab's graph refuses a pass that reads what it writes without `repeat`, so such a target T
gets a persistent twin `T_prev` that a copy pass refreshes after T's writer: readers at or
before the writer read `T_prev` (the previous frame), later ones read T (this frame's).
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

from fxlab.graph import spec as s
from fxlab.shaders.glsl_scan import blank_comments

_INCLUDE = re.compile(r'^[ \t]*#[ \t]*include[ \t]+"([^"]+)"', re.M)


def named_include_folders(path: Path, text: str) -> tuple[Path, ...]:
    """Folders outside the shader's own that its (uncommented) `#include "../lib/x.glsl"` lines name.

    glslViewer and lygia examples include from a sibling folder; the file naming the folder is the
    permission (as `uses:` is for a chain), so those folders are readable and nothing else is.
    """
    here = path.parent.resolve()
    out: dict[Path, None] = {}
    for m in _INCLUDE.finditer(blank_comments(text)):
        folder = (path.parent / m.group(1)).resolve().parent
        if not folder.is_relative_to(here):
            out[folder] = None
    return tuple(out)


class PeerFormatError(Exception):
    """A peer-format file that cannot be translated; every message names file:line."""

    def __init__(self, messages: list[str]) -> None:
        self.messages = messages
        super().__init__("\n".join(messages))


@dataclass(frozen=True)
class GeneratedPass:
    """The generated root shader texts of one pass and the files they include from memory."""

    fragment: str
    fragment_name: str
    vertex: str | None = None  # None: fxlab's fullscreen triangle
    vertex_name: str = ""
    virtual: MappingProxyType[Path, str] = field(default_factory=lambda: MappingProxyType({}))


@dataclass
class PeerEffect:
    format: str  # 'isf', 'shadertoy', 'glslviewer'
    spec: s.EffectSpec
    passes: dict[str, GeneratedPass]
    warnings: list[str] = field(default_factory=list)
    categories: tuple[str, ...] = ()
    credit: str = ""
    # uniforms the translator declared for a line of the user's file (ISF INPUTS): name -> (file, line)
    locations: dict[str, tuple[Path, int]] = field(default_factory=dict)


# GLSL 1.x / ES names mapped onto #version 330 core, as macros so no line of the user's file moves.
LEGACY_SHIMS = """#define texture2D texture
#define texture2DLod textureLod
#define texture2DProj textureProj
#define textureCube texture
#define textureCubeLod textureLod
#define varying in
"""
FRAG_OUTPUT = "layout(location = 0) out vec4 fxlab_FragColor;\n"
_USES_GL_FRAGCOLOR = re.compile(r"\bgl_FragColor\b")


def fragcolor_shim(user_text: str) -> str:
    """An output for `gl_FragColor` when the file writes it (a file declaring its own `out` keeps that)."""
    if _USES_GL_FRAGCOLOR.search(user_text):
        return FRAG_OUTPUT + "#define gl_FragColor fxlab_FragColor\n"
    return ""


def glsl_string(text: str) -> str:
    """A string for an annotation argument: JSON quoting is a subset the annotation reader accepts."""
    return json.dumps(text.replace("\n", " "))


def glsl_float(x: float) -> str:
    r = repr(float(x))
    return r if ("." in r or "e" in r or "n" in r) else r + ".0"


def include_root(prelude: str, user: Path, epilogue: str) -> str:
    """A root shader: version, prelude, the user's file by #include (served from memory), epilogue."""
    return f'#version 330 core\n{prelude}#include "{user.name}"\n{epilogue}'


@dataclass
class Stage:
    """One pass before the buffer graph is wired: what it writes and which samplers read which targets."""

    name: str
    target: str | None  # a buffer name, None for the effect's output
    reads: dict[str, str]  # sampler uniform -> buffer name (or an input resource)
    code: GeneratedPass
    line: int = 0
    defines: tuple[tuple[str, str], ...] = ()


COPY_FRAGMENT = """#version 330 core
uniform sampler2D fxlab_src;
layout(location = 0) out vec4 fxlab_copy;
void main() { fxlab_copy = texelFetch(fxlab_src, ivec2(gl_FragCoord.xy), 0); }
"""


SHOW_FRAGMENT = """#version 330 core
uniform sampler2D fxlab_src;
uniform vec2 u_resolution;
layout(location = 0) out vec4 fxlab_show;
void main() { fxlab_show = texture(fxlab_src, gl_FragCoord.xy / u_resolution); }
"""
"""Draws a target into the output: ISF shows the last pass's TARGET when every pass has one."""


def wire(stages: list[Stage], buffers: dict[str, s.ResourceSpec], inputs: dict[str, s.ResourceSpec],
         origin: Path, output_format: str = "rgba8") -> tuple[tuple[s.PassSpec, ...], dict[str, s.ResourceSpec],
                                                              dict[str, GeneratedPass]]:  # fmt: skip
    """Passes and resources for the stages, in order; reads of a buffer not yet written this frame see
    the previous frame through a persistent twin and a copy pass after the buffer's writer."""
    writer = {st.target: i for i, st in enumerate(stages) if st.target is not None}
    early: set[str] = set()
    for i, st in enumerate(stages):
        for read in st.reads.values():
            if read in writer and writer[read] >= i:
                early.add(read)
    resources: dict[str, s.ResourceSpec] = dict(inputs)
    for name, res in buffers.items():
        resources[name] = res
        if name in early:
            resources[f"{name}_prev"] = s.ResourceSpec(f"{name}_prev", res.kind, res.format, res.size,
                                                       filter=res.filter, wrap=res.wrap, persistent=True)  # fmt: skip
    resources["output"] = s.ResourceSpec("output", format=output_format)
    passes: list[s.PassSpec] = []
    code: dict[str, GeneratedPass] = {}
    for i, st in enumerate(stages):
        reads = []
        for uniform, read in st.reads.items():
            prev = read in writer and writer[read] >= i
            reads.append((uniform, f"{read}_prev" if prev else read))
        target = st.target or "output"
        passes.append(s.PassSpec(name=st.name, fragment=st.code.fragment_name, defines=st.defines,
                                 reads=tuple(reads), color_writes=(target,), line=st.line))
        code[st.name] = st.code
        if st.target is not None and st.target in early:
            keep = f"{st.target}_keep"
            passes.append(s.PassSpec(name=keep, fragment=f"{keep}.frag", reads=(("fxlab_src", st.target),),
                                     color_writes=(f"{st.target}_prev",), line=st.line))  # fmt: skip
            code[keep] = GeneratedPass(COPY_FRAGMENT, f"{origin.name}:{keep}")
    last = stages[-1].target if stages else None
    if last is not None and all(st.target is not None for st in stages):
        passes.append(s.PassSpec(name="show", fragment="show.frag", reads=(("fxlab_src", last),),
                                 color_writes=("output",), line=stages[-1].line))  # fmt: skip
        code["show"] = GeneratedPass(SHOW_FRAGMENT, f"{origin.name}:show")
    return tuple(passes), resources, code
