"""Unity `.meta` files: the GUID a material refers to, and for textures the importer settings.

A texture goes in as fxlab samples it: the stored values, no sRGB decode (`sRGBTexture: 0`), so
the cross-compiled code reads what fxlab's does. A normal map stays a Default texture on purpose:
Unity's NormalMap type re-encodes the channels (DXT5nm / BC5) for `UnpackNormal`, while fxlab's
code decodes `rgb * 2 - 1` itself; the note says so. A cube sampler's file is imported as a cube
(`textureShape: 2`, layout detected by Unity); wrap, filter and mipmaps come from the resource
the graph binds, else fxlab's defaults for texture files (repeat, trilinear, mipmaps).
"""

from __future__ import annotations

from fxlab.effects import Effect
from fxlab.params.spec import ParamSpec

TEXTURE_SHAPE = {"samplerCube": 2, "sampler2DArray": 4, "sampler3D": 8}  # TextureImporterShape
WRAP = {"repeat": 0, "clamp": 1, "mirror": 2}


def plain_meta(guid: str) -> str:
    return f"fileFormatVersion: 2\nguid: {guid}\n"


def is_normal_map(spec: ParamSpec) -> bool:
    return "normal" in spec.name.lower() and spec.glsl.name == "sampler2D"


def texture_meta(guid: str, effect: Effect, spec: ParamSpec) -> str:
    """A TextureImporter .meta (serializedVersion 12, Unity 2021.3+) for the file in `spec`'s slot."""
    wrap, filt, mips = "repeat", "linear", True
    for p in effect.spec.passes:
        for uniform, res in p.reads:
            r = effect.spec.resources.get(res)
            if uniform == spec.name and r is not None:
                wrap, filt, mips = r.wrap, r.filter, r.mipmaps
    shape = TEXTURE_SHAPE.get(spec.type, 1)
    wrap_mode = WRAP.get(wrap, 0)
    filter_mode = 0 if filt == "nearest" else (2 if mips else 1)
    return "\n".join([
        "fileFormatVersion: 2",
        f"guid: {guid}",
        "TextureImporter:",
        "  serializedVersion: 12",
        "  mipmaps:",
        f"    enableMipMap: {int(mips)}",
        "    sRGBTexture: 0",
        "  isReadable: 0",
        "  textureSettings:",
        "    serializedVersion: 2",
        f"    filterMode: {filter_mode}",
        "    aniso: 1",
        f"    wrapU: {wrap_mode}",
        f"    wrapV: {wrap_mode}",
        f"    wrapW: {wrap_mode}",
        "  nPOTScale: 0",
        "  textureType: 0",
        f"  textureShape: {shape}",
        f"  generateCubemap: {6 if shape == 2 else 0}",
        "  alphaUsage: 1",
        "  textureFormat: 1",
        "  maxTextureSize: 8192",
        "  textureCompression: 0",
        "",
    ])  # fmt: skip


__all__ = ["is_normal_map", "plain_meta", "texture_meta"]
