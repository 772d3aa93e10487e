"""Shadertoy: a file with `mainImage`, or a folder of tabs (Common, Buffer A-D, Image) as files.

The uniforms Shadertoy feeds (iTime, iResolution as a vec3, iMouse, iFrame, iDate, iChannel0-3
and iChannelResolution) are macros over fxlab's built-ins; `main` calls `mainImage`. In a folder,
iChannelN of every tab is Buffer N (A = 0 .. D = 3) where that tab exists: a buffer reading
itself or a later buffer sees the previous frame, as on Shadertoy. Other channels are texture
slots (a placeholder until an image is bound from the workbench or a preset).
"""

from __future__ import annotations

from pathlib import Path
from types import MappingProxyType

from fxlab.graph import spec as s
from fxlab.peer.common import FRAG_OUTPUT, LEGACY_SHIMS, GeneratedPass, PeerEffect, PeerFormatError, Stage, wire
from fxlab.peer.detect import tab_files

BUFFER_TABS = ("buffer a", "buffer b", "buffer c", "buffer d")

UNIFORMS = """uniform float u_time;
uniform float u_timeDelta;
uniform int u_frame;
uniform vec2 u_resolution;
uniform vec4 u_mouse;
uniform vec4 u_date;
#define iTime u_time
#define iGlobalTime u_time
#define iTimeDelta u_timeDelta
#define iFrame u_frame
#define iFrameRate (1.0 / max(u_timeDelta, 1e-6))
#define iResolution vec3(u_resolution, 1.0)
#define iMouse u_mouse
#define iDate u_date
#define iSampleRate 44100.0
#define iChannelTime float[4](u_time, u_time, u_time, u_time)
"""
CHANNEL_RESOLUTION = ("#define iChannelResolution vec3[4](" + ", ".join(
    f"vec3(vec2(textureSize(iChannel{i}, 0)), 1.0)" for i in range(4)) + ")\n")  # fmt: skip


def _epilogue(image: bool) -> str:
    out = "vec4(fxlab_c.rgb, 1.0)" if image else "fxlab_c"  # the Image tab's alpha is not shown on Shadertoy
    return ("void main() {\n    vec4 fxlab_c = vec4(0.0, 0.0, 0.0, 1.0);\n    mainImage(fxlab_c, gl_FragCoord.xy);\n"
            f"    fxlab_FragColor = {out};\n}}\n")  # fmt: skip


def _root(tab: Path, common: Path | None, channels: dict[int, str], image: bool) -> str:
    slot = '  // @texture("")'
    decls = "".join(f"uniform sampler2D iChannel{i};{'' if i in channels else slot}\n" for i in range(4))
    include_common = f'#include "{common.name}"\n' if common is not None else ""
    return (f"#version 330 core\n{LEGACY_SHIMS}{FRAG_OUTPUT}{UNIFORMS}{decls}{CHANNEL_RESOLUTION}"
            f'{include_common}#include "{tab.name}"\n{_epilogue(image)}')  # fmt: skip


def translate(path: Path) -> PeerEffect:
    """The shader (or tab folder) as an effect. Raises PeerFormatError."""
    tabs = tab_files(path) if path.is_dir() else {"image": path}
    if "image" not in tabs:
        raise PeerFormatError([f"{path}: error: a Shadertoy folder needs an Image tab (image.glsl)"])
    common = tabs.get("common")
    for tab, f in tabs.items():
        if tab != "common" and "mainImage" not in f.read_text(encoding="utf-8"):
            raise PeerFormatError([f"{f}:1: error: the {tab} tab has no mainImage(out vec4, in vec2)"])
    buffers = {f"buffer{t[-1].upper()}": i for i, t in enumerate(BUFFER_TABS) if t in tabs}
    channel_of = {i: name for name, i in buffers.items()}
    stages: list[Stage] = []
    resources: dict[str, s.ResourceSpec] = {}
    for t in (*BUFFER_TABS, "image"):
        if t not in tabs:
            continue
        image = t == "image"
        name = "image" if image else f"buffer{t[-1].upper()}"
        gen = GeneratedPass(_root(tabs[t], common, channel_of, image), f"{tabs[t].name}:{name}")
        reads = {f"iChannel{i}": b for i, b in channel_of.items()}
        stages.append(Stage(name, None if image else name, reads, gen, 1))
        if not image:
            resources[name] = s.ResourceSpec(name, format="rgba32f")
    passes, res, code = wire(stages, resources, {}, path)
    spec = s.EffectSpec(name=path.stem if path.is_file() else path.name, root=path.parent if path.is_file() else path,
                        path=tabs["image"], resources=MappingProxyType(res), passes=passes)  # fmt: skip
    return PeerEffect("shadertoy", spec, code, [])
