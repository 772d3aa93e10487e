"""Shadertoy: a file with `mainImage`, or a folder of tabs (Common, Buffer A-D, Image) as files.

The uniforms Shadertoy feeds (iTime, iResolution as a vec3, iMouse, iFrame, iDate, iChannel0-3
and iChannelResolution) are macros over fxlab's built-ins; `main` calls `mainImage`. In a folder,
iChannelN of every tab is Buffer N (A = 0 .. D = 3) where that tab exists: a buffer reading
itself or a later buffer sees the previous frame, as on Shadertoy. Other channels are texture
slots (a placeholder until an image is bound from the workbench or a preset).
"""

from __future__ import annotations

import json
import re
from collections.abc import Collection
from pathlib import Path
from types import MappingProxyType

from fxlab.graph import spec as s
from fxlab.peer.common import (
    FRAG_OUTPUT,
    LEGACY_SHIMS,
    GeneratedPass,
    PeerEffect,
    PeerFormatError,
    Stage,
    named_include_folders,
    wire,
)
from fxlab.peer.detect import tab_files
from fxlab.shaders.glsl_scan import blank_comments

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


def _root(tab: Path, common: Path | None, channels: dict[int, str], image: bool,
          kinds: dict[int, str] | None = None, files: dict[int, str] | None = None,
          tab_name: str = "image") -> str:  # fmt: skip
    """The root shader of one tab: its iChannelN samplers (2D or cube), the tab's text, main()."""
    kinds, files = kinds or {}, files or {}
    decls = ""
    for i in range(4):
        sampler = "samplerCube" if kinds.get(i) == "cube" else "sampler2D"
        if i in files:  # a declared file is this tab's own slot, so tabs may bind channel i differently
            own = f"{tab_name}_iChannel{i}"
            decls += f"uniform {sampler} {own};  // @texture({json.dumps(files[i])})\n#define iChannel{i} {own}\n"
            continue
        slot = "" if i in channels else '  // @texture("")'
        decls += f"uniform {sampler} iChannel{i};{slot}\n"
    include_common = f'#include "{common.name}"\n' if common is not None else ""
    return (f"#version 330 core\n{LEGACY_SHIMS}{FRAG_OUTPUT}{UNIFORMS}{decls}{CHANNEL_RESOLUTION}"
            f'{include_common}#include "{tab.name}"\n{_epilogue(image)}')  # fmt: skip


_SECTION = re.compile(r"^//\s*=+\s*(image|buffer [a-d]|common)\b[^\n]*?=+\s*$", re.I | re.M)
"""`// ==== Buffer A (buffer) ====`: several tabs exported into one file, each after its marker."""
_OWN_MAIN = re.compile(r"(?:\bout\s+vec4\s+\w+\s*;\s*)?"
                       r"\bvoid\s+main\s*\(\s*(?:void)?\s*\)\s*\{[^{}]*\bmainImage\b[^{}]*\}")
"""A tool's own binding (`out vec4 fragColor; void main() { mainImage(fragColor, gl_FragCoord.xy); }`)."""
BLANK_KEYBOARD = "keyboard"  # the resource a keyboard channel reads: 256x3, nothing pressed


def sections(path: Path, text: str) -> dict[str, tuple[Path, str]] | None:
    """A sectioned file's tabs: tab -> (virtual file, the file's text with other tabs' lines blanked)."""
    marks = list(_SECTION.finditer(text))
    if not marks or not any(m.group(1).lower() == "image" for m in marks):
        return None
    lines = text.split("\n")
    starts = [text[: m.start()].count("\n") for m in marks]
    out: dict[str, tuple[Path, str]] = {}
    for n, m in enumerate(marks):
        tab = m.group(1).lower()
        lo, hi = starts[n], starts[n + 1] if n + 1 < len(marks) else len(lines)
        body = ["" if not lo <= i < hi else ln for i, ln in enumerate(lines)]
        out.setdefault(tab, (path.with_name(f"{path.stem}.{tab.replace(' ', '_')}{path.suffix}"), "\n".join(body)))
    return out


def without_own_main(text: str) -> str | None:
    """The text with a tool's own main() around mainImage blanked (lines kept), or None if it has none."""
    code = blank_comments(text)
    spans = [m.span() for m in _OWN_MAIN.finditer(code)]
    if not spans:
        return None
    out = list(text)
    for a, b in spans:
        out[a:b] = [c if c == "\n" else " " for c in text[a:b]]
    return "".join(out)


def channel_file(path: Path) -> Path:
    """Where a shader's channel bindings live: X.channels.json beside a file, channels.json in a folder."""
    return path / "channels.json" if path.is_dir() else path.with_name(f"{path.stem}.channels.json")


def read_channels(path: Path, tabs: Collection[str]) -> dict[str, dict[int, object]]:
    """The bindings declared for each tab: {"image": {"iChannel0": "buffer a", "iChannel1": "tex.png"}}."""
    f = channel_file(path)
    if not f.is_file():
        return {}
    try:
        data = json.loads(f.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise PeerFormatError([f"{f}:{getattr(exc, 'lineno', 1)}: error: cannot read channels: {exc}"]) from None
    if not isinstance(data, dict):
        raise PeerFormatError([f"{f}:1: error: channels must be an object of tabs"])
    out: dict[str, dict[int, object]] = {}
    for tab, chans in data.items():
        key = str(tab).lower().replace("_", " ")
        if key not in tabs or not isinstance(chans, dict):
            raise PeerFormatError([f"{f}:1: error: '{tab}' is not a tab of this shader ({', '.join(sorted(tabs))})"])
        for ch, v in chans.items():
            m = re.fullmatch(r"(?:iChannel)?([0-3])", str(ch))
            if m is None:
                raise PeerFormatError([f"{f}:1: error: {tab}: '{ch}' is not iChannel0..iChannel3"])
            out.setdefault(key, {})[int(m.group(1))] = v
    return out


def translate(path: Path) -> PeerEffect:
    """The shader (or tab folder) as an effect. Raises PeerFormatError."""
    virtual: dict[Path, str] = {}
    if path.is_dir():
        tabs = tab_files(path)
    else:
        text = path.read_text(encoding="utf-8")
        split = sections(path, text)
        tabs = {"image": path} if split is None else {t: v for t, (v, _) in split.items()}
        virtual = {} if split is None else {v.resolve(): body for v, body in split.values()}
    if "image" not in tabs:
        raise PeerFormatError([f"{path}: error: a Shadertoy folder needs an Image tab (image.glsl)"])
    for f in tabs.values():  # fxlab writes main(): a binding some tools keep in the file goes
        body = virtual.get(f.resolve())
        edited = without_own_main(body if body is not None else f.read_text(encoding="utf-8"))
        if edited is not None:
            virtual[f.resolve()] = edited
    common = tabs.get("common")
    for tab, f in tabs.items():
        body = virtual.get(f.resolve()) if virtual else None
        if tab != "common" and "mainImage" not in (body if body is not None else f.read_text(encoding="utf-8")):
            raise PeerFormatError([f"{f}:1: error: the {tab} tab has no mainImage(out vec4, in vec2)"])
    declared = read_channels(path, tabs)
    buffers = {f"buffer{t[-1].upper()}": i for i, t in enumerate(BUFFER_TABS) if t in tabs}
    channel_of = {i: name for name, i in buffers.items()}
    stages: list[Stage] = []
    resources: dict[str, s.ResourceSpec] = {}
    inputs: dict[str, s.ResourceSpec] = {}
    warnings: list[str] = []
    image_self = False
    for t in (*BUFFER_TABS, "image"):
        if t not in tabs:
            continue
        image = t == "image"
        name = "image" if image else f"buffer{t[-1].upper()}"
        reads = {f"iChannel{i}": b for i, b in channel_of.items()}
        kinds: dict[int, str] = {}
        files: dict[int, str] = {}
        where = f"{channel_file(path)}: {t}"
        for ch, v in declared.get(t, {}).items():
            reads.pop(f"iChannel{ch}", None)
            if isinstance(v, str) and v.lower().replace("_", " ") in BUFFER_TABS:
                b = f"buffer{v[-1].upper()}"
                if b not in resources and v.lower().replace("_", " ") not in tabs:
                    raise PeerFormatError([f"{where}: error: iChannel{ch} names {v}, which is no tab here"])
                reads[f"iChannel{ch}"] = b
            elif v == "self":
                reads[f"iChannel{ch}"] = name if not image else "imageBuffer"
                image_self = image_self or image
            elif v == "keyboard":
                inputs[BLANK_KEYBOARD] = s.ResourceSpec(BLANK_KEYBOARD, generator="constant",
                                                        args={"size": [256, 3], "color": [0.0, 0.0, 0.0, 0.0]})
                reads[f"iChannel{ch}"] = BLANK_KEYBOARD
                warnings.append(f"{where}: iChannel{ch} is the keyboard; fxlab feeds a blank texture (no key down)")
            elif isinstance(v, dict) and isinstance(v.get("cube"), str):
                kinds[ch], files[ch] = "cube", v["cube"]
            elif isinstance(v, str):
                files[ch] = v
            else:
                raise PeerFormatError([f"{where}: error: iChannel{ch}: {v!r} is not a buffer, self, keyboard, "
                                       'an image file or {"cube": file}'])  # fmt: skip
        bound = {int(k[-1]): b for k, b in reads.items()}
        gen = GeneratedPass(_root(tabs[t], common, bound, image, kinds, files, name), f"{tabs[t].name}:{name}",
                            virtual=MappingProxyType(virtual))  # fmt: skip
        target = ("imageBuffer" if image_self else None) if image else name
        stages.append(Stage(name, target, reads, gen, 1))
        if not image:
            resources[name] = s.ResourceSpec(name, format="rgba32f")
    if image_self:
        resources["imageBuffer"] = s.ResourceSpec("imageBuffer", format="rgba32f")
    passes, res, code = wire(stages, resources, inputs, path)
    sources = [f for f in tabs.values() if f.is_file()]
    folders = tuple(dict.fromkeys(d for f in sources for d in named_include_folders(f, f.read_text(encoding="utf-8"))))
    spec = s.EffectSpec(name=path.stem if path.is_file() else path.name, root=path.parent if path.is_file() else path,
                        path=tabs["image"] if tabs["image"].is_file() else path, resources=MappingProxyType(res),
                        passes=passes, include_paths=folders)  # fmt: skip
    return PeerEffect("shadertoy", spec, code, warnings)
