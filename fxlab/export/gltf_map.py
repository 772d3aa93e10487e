"""Which glTF material values each shipped effect's parameters become: one explicit table per effect.

fxlab's effects are hand-written shading models (Blinn-Phong, Fresnel rims, layered metal,
thickness ramps), glTF's is one physically based model (metallic-roughness plus the
`KHR_materials_*` layers). Only some parameters have a counterpart, so every effect gets its own
table: each `Factor` names the glTF value, the parameters it comes from and the formula; each
`TextureSlot` names the sampler that feeds a glTF texture. Everything else is listed by name with
the reason it does not map, and the export writes that list into the file's extras and its notes.
An effect without a table (a post-process, a shadow technique) has no material to export.

Formulas used more than once:
- Blinn-Phong exponent n -> GGX roughness: alpha = sqrt(2 / (n + 2)) (the usual equivalence of
  the two lobes), roughness = sqrt(alpha) (glTF's alpha is roughness squared).
- Schlick F0 -> index of refraction: ior = (1 + sqrt(F0)) / (1 - sqrt(F0)); a Fresnel weight of
  bias + scale * (1 - N.V)^power is Schlick's when scale = 1 - bias and power = 5.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

from fxlab.params.spec import Value

Number = float | list[float]


@dataclass(frozen=True)
class Factor:
    """One glTF material value computed from parameters.

    `target` is `EXTENSION.field` or a core field (`pbrMetallicRoughness.baseColorFactor`,
    `emissiveFactor`); `low`/`high` are glTF's valid range, values outside it are clamped and noted.
    """

    target: str
    sources: tuple[str, ...]
    convert: Callable[..., Number]
    how: str
    low: float = 0.0
    high: float = math.inf


@dataclass(frozen=True)
class TextureSlot:
    """A sampler parameter feeding a glTF texture; `scale` names the parameter of its `scale`/`strength`,
    `tiling` the parameter that repeats the uv (written as KHR_texture_transform's scale)."""

    target: str
    sampler: str
    how: str
    scale: str | None = None
    tiling: str | None = None


@dataclass(frozen=True)
class EffectMapping:
    """The table of one effect: factors, textures, and why the named parameters do not map."""

    factors: tuple[Factor, ...]
    textures: tuple[TextureSlot, ...] = ()
    unmapped: Mapping[str, str] = field(default_factory=dict)
    default_reason: str = "no counterpart in glTF's material model"
    constants: Mapping[str, Number] = field(default_factory=dict)  # fixed glTF values the look needs

    def used(self) -> set[str]:
        names = {s for f in self.factors for s in f.sources}
        for t in self.textures:
            names.add(t.sampler)
            names.update(n for n in (t.scale, t.tiling) if n)
        return names


def _f(value: Value) -> float:
    assert isinstance(value, int | float)
    return float(value)


def _vec(value: Value) -> list[float]:
    assert isinstance(value, tuple)
    return [_f(c) for c in value]


def blinn_roughness(exponent: Value) -> float:
    """GGX roughness of a Blinn-Phong lobe with this exponent (see the module docstring)."""
    return math.sqrt(math.sqrt(2.0 / (_f(exponent) + 2.0)))


def schlick_ior(f0: Value) -> float:
    """The index of refraction whose normal-incidence reflectance is f0."""
    s = math.sqrt(min(max(_f(f0), 0.0), 0.99))
    return (1.0 + s) / (1.0 - s)


def rgba(colour: Value, scale: Value = 1.0) -> list[float]:
    return [c * _f(scale) for c in _vec(colour)[:3]] + [1.0]


def rgb(colour: Value, scale: Value = 1.0) -> list[float]:
    return [c * _f(scale) for c in _vec(colour)[:3]]


def grey(x: Value) -> list[float]:
    return [_f(x)] * 3


def same(x: Value) -> float:
    return _f(x)


BLINN = "roughness = sqrt(sqrt(2 / (n + 2))) of the Blinn-Phong exponent n"
LIGHT = "a light, not a property of the surface (glTF lights are KHR_lights_punctual, not exported)"
VIEW = "a debug view of the workbench"
BACKGROUND = "the background the effect draws behind the surface, not the surface"
BASE = "pbrMetallicRoughness."

LOOKDEV = EffectMapping(
    factors=(
        Factor(BASE + "baseColorFactor", ("baseColor",), rgba, "baseColor, alpha 1", high=1.0),
        Factor(BASE + "roughnessFactor", ("specExponent",), blinn_roughness, BLINN, high=1.0),
        Factor("KHR_materials_specular.specularColorFactor", ("specColor", "specStrength"), rgb,
               "specColor * specStrength (the highlight's colour and strength)"),
        Factor("KHR_materials_ior.ior", ("rimBias",), schlick_ior,
               "the rim's Fresnel bias is F0: ior = (1 + sqrt(F0)) / (1 - sqrt(F0))", low=1.0),
    ),
    textures=(
        TextureSlot(BASE + "baseColorTexture", "albedoMap", "albedo map times baseColor (fxlab blends it in by "
                    "mapAmount; glTF shows it fully)", tiling="mapScale"),
    ),
    constants={BASE + "metallicFactor": 0.0},
    unmapped={
        "mapAmount": "glTF multiplies the base colour texture in fully (mapAmount 1)",
        "rimScale": "glTF's Fresnel is Schlick's: scale 1 - F0, power 5",
        "rimPower": "glTF's Fresnel is Schlick's: scale 1 - F0, power 5",
        "rimColor": "glTF tints environment reflections with the specular colour",
        "keyDirection": LIGHT, "keyColor": LIGHT, "keyIntensity": LIGHT, "spin": LIGHT,
        "wrap": "wrap lighting is not physically based; glTF's diffuse is Lambert",
        "viewMode": VIEW, "backgroundTop": BACKGROUND, "backgroundBottom": BACKGROUND,
        "ballRadius": "the size of the traced ball: the exported mesh is a unit sphere",
    },
)  # fmt: skip

SUIT = EffectMapping(
    factors=(
        Factor(BASE + "baseColorFactor", ("baseColor", "diffuseAmount"), rgba, "baseColor * diffuseAmount, alpha 1",
               high=1.0),
        Factor(BASE + "roughnessFactor", ("reflectBlur",), lambda b: _f(b) / 7.0,
               "reflectBlur / 7 (the cube's mip level as a share of its 7 levels below the top)", high=1.0),
        Factor("KHR_materials_ior.ior", ("reflectBias",), schlick_ior,
               "layer 3's reflection bias is F0: ior = (1 + sqrt(F0)) / (1 - sqrt(F0))", low=1.0),
        Factor("KHR_materials_specular.specularColorFactor", ("reflectColor",), rgb,
               "layer 3's reflection colour"),
        Factor("KHR_materials_sheen.sheenColorFactor", ("spec1Strength",), grey,
               "layer 1's noisy sheen: spec1Strength (times the specular colour map)", high=1.0),
        Factor("KHR_materials_sheen.sheenRoughnessFactor", ("spec1Exponent",), blinn_roughness, BLINN, high=1.0),
        Factor("KHR_materials_clearcoat.clearcoatFactor", ("layerRatio",), same,
               "layer 2 (the sharp metal coat) over layer 1 by layerRatio (times the ratio mask)", high=1.0),
        Factor("KHR_materials_clearcoat.clearcoatRoughnessFactor", ("spec2Exponent",), blinn_roughness, BLINN,
               high=1.0),
    ),
    textures=(
        TextureSlot(BASE + "baseColorTexture", "colorMap", "layer 1's colour map", tiling="textureScale"),
        TextureSlot("normalTexture", "normalMap", "the normal map, scale bumpStrength", scale="bumpStrength",
                    tiling="textureScale"),
        TextureSlot("KHR_materials_sheen.sheenColorTexture", "specColorMap", "layer 1's specular colour map",
                    tiling="textureScale"),
        TextureSlot("KHR_materials_clearcoat.clearcoatTexture", "ratioMap",
                    "layer 2's ratio mask (red channel, as glTF reads it)", tiling="textureScale"),
        TextureSlot("KHR_materials_clearcoat.clearcoatNormalTexture", "normalMap",
                    "the normal map seen through the coat, scale layer2Bump", scale="layer2Bump",
                    tiling="textureScale"),
    ),
    constants={BASE + "metallicFactor": 0.0},
    unmapped={
        "specAmountMap": "glTF's sheen has one colour texture (the specular colour map is used)",
        "specNoiseMap": "the sheen's noise modulation has no glTF counterpart",
        "noiseAmount": "the sheen's noise modulation has no glTF counterpart",
        "noiseFrequency": "the sheen's noise modulation has no glTF counterpart",
        "metalColor": "glTF's clear coat is a colourless dielectric layer",
        "spec2Strength": "glTF's clear coat is a colourless dielectric layer",
        "reflectScale": "glTF's Fresnel is Schlick's: scale 1 - F0, power 5",
        "reflectPower": "glTF's Fresnel is Schlick's: scale 1 - F0, power 5",
        "falloffMode": "glTF's Fresnel is Schlick's",
        "reflectMaskMap": "KHR_materials_specular reads its weight from a texture's alpha; this mask is red only",
        "maskStrength": "KHR_materials_specular reads its weight from a texture's alpha; this mask is red only",
        "envMap": "glTF materials are lit by the viewer's environment, not their own",
        "ambientColor": "the viewer's environment lights the surface", "lightingAmount": LIGHT,
        "lightWrap": "wrap lighting is not physically based", "viewMode": VIEW,
        "backgroundLevel": BACKGROUND, "backgroundBlur": BACKGROUND,
        "exposure": "tone mapping belongs to the viewer (the camera), not the material",
        "toneOperator": "tone mapping belongs to the viewer (the camera), not the material",
        **{f"light{i}{k}": LIGHT for i in range(1, 7) for k in ("Dir", "Color", "Power")},
    },
    default_reason="part of the workbench's scene or tone map, not the material",
)  # fmt: skip

TRANSLUCENCY = EffectMapping(
    factors=(
        Factor(BASE + "baseColorFactor", ("surfaceColor",), rgba, "the surface colour Kd, alpha 1", high=1.0),
        Factor("KHR_materials_transmission.transmissionFactor", ("translucency",), same,
               "k_t, how much transmitted light replaces the surface colour", high=1.0),
        Factor("KHR_materials_volume.attenuationColor", ("veinColor",), rgb,
               "the colour light takes deep in the hand (the veins' colour)", high=1.0),
    ),
    constants={BASE + "metallicFactor": 0.0, BASE + "roughnessFactor": 1.0,
               "KHR_materials_volume.thicknessFactor": 0.05,  # a hand's few centimetres, in metres
               "KHR_materials_volume.attenuationDistance": 0.02},  # fmt: skip
    unmapped={
        "rampSet": "the thickness ramps are measured colour tables; glTF's volume attenuates exponentially",
        "influencePower": "the view-to-light glow lobe has no glTF counterpart",
        "wrapShiftAmount": "wrap lighting is not physically based",
        "boneStrength": "bones are other meshes inside the hand", "veinStrength": "veins are a texture effect",
        "veinTiling": "veins are a texture effect", "glowRadius": LIGHT, "glowStrength": LIGHT,
        "fillDirection": LIGHT, "fillColor": LIGHT, "ambientColor": "the viewer's environment lights the surface",
        "backgroundColor": BACKGROUND, "exposure": "tone mapping belongs to the viewer",
    },
    default_reason="part of the thickness measurement or the workbench's scene, not the material",
)  # fmt: skip

IRIS = EffectMapping(
    factors=(
        Factor(BASE + "baseColorFactor", ("irisColor",), rgba, "the iris colour under the cornea, alpha 1",
               high=1.0),
        Factor("KHR_materials_ior.ior", ("eta",), lambda e: 1.0 / _f(e), "ior = 1 / eta (the cornea's)", low=1.0),
        Factor("KHR_materials_clearcoat.clearcoatRoughnessFactor", ("specExponent",), blinn_roughness,
               "the wet cornea as a clear coat: " + BLINN, high=1.0),
    ),
    constants={BASE + "metallicFactor": 0.0, BASE + "roughnessFactor": 0.5,
               "KHR_materials_clearcoat.clearcoatFactor": 1.0},  # fmt: skip
    unmapped={
        "f0": "glTF derives F0 from the ior (1 / eta gives F0 = ((n - 1) / (n + 1))^2)",
        "irisDome": "the traced refraction through the cornea onto the iris has no glTF counterpart",
        "pupilRadius": "the iris pattern is procedural; no texture is baked",
    },
    default_reason="one glTF material is one surface: the procedural iris, sclera, lids and face are not baked",
)  # fmt: skip

HAIR = EffectMapping(
    factors=(Factor(BASE + "baseColorFactor", ("skinColor",), rgba, "the skin colour of the head, alpha 1",
                    high=1.0),),  # fmt: skip
    constants={BASE + "metallicFactor": 0.0, BASE + "roughnessFactor": 0.6},
    default_reason="strand shading (Kajiya-Kay, Marschner), blend shapes and bones have no glTF material form",
)

DISPLACEMENT = EffectMapping(
    factors=(
        Factor(BASE + "baseColorFactor", ("tint",), rgba, "the surface tint, alpha 1", high=1.0),
        Factor(BASE + "roughnessFactor", ("specExponent",), blinn_roughness, BLINN, high=1.0),
        Factor("KHR_materials_specular.specularColorFactor", ("specStrength",), grey, "specStrength"),
    ),
    constants={BASE + "metallicFactor": 0.0},
    unmapped={"lightDirection": LIGHT, "lightColor": LIGHT, "ambient": LIGHT},
    default_reason="glTF has no displacement: the traced distance maps, parallax and height fields do not map",
)

INDIRECT = EffectMapping(
    factors=(
        Factor(BASE + "baseColorFactor", ("diffuseColor",), rgba, "the character's diffuse colour, alpha 1",
               high=1.0),
        Factor(BASE + "roughnessFactor", ("specExponent",), blinn_roughness, BLINN, high=1.0),
        Factor("KHR_materials_specular.specularColorFactor", ("specColor",), rgb, "the character's specular colour"),
    ),
    constants={BASE + "metallicFactor": 0.0},
    default_reason="the radiance cube, its blur and the room are lighting, not the material",
)  # fmt: skip

MAPPINGS: dict[str, EffectMapping] = {
    "lookdev": LOOKDEV,
    "suit": SUIT,
    "translucency": TRANSLUCENCY,
    "iris": IRIS,
    "hair": HAIR,
    "displacement": DISPLACEMENT,
    "indirect": INDIRECT,
}
"""Effect name -> its glTF table. focus (depth of field) and omnishadow (shadow maps) draw no
material of their own and have none."""

NO_MAPPING = {
    "focus": "a depth-of-field post-process: it has no surface material",
    "omnishadow": "a shadow technique: its parameters are the lights' and the shadow maps', not a material's",
}


def evaluate(mapping: EffectMapping, values: Mapping[str, Value]) -> tuple[dict[str, Number], list[str]]:
    """Every glTF value of the table for these parameter values, and a note for each clamped one."""
    out: dict[str, Number] = dict(mapping.constants)
    notes: list[str] = []
    for f in mapping.factors:
        raw = f.convert(*(values[s] for s in f.sources))
        comps: Sequence[float] = raw if isinstance(raw, list) else [raw]
        clamped = [min(max(c, f.low), f.high) for c in comps]
        if clamped != list(comps):
            notes.append(f"{f.target}: {', '.join(f.sources)} give {comps}, outside glTF's range; clamped")
        out[f.target] = clamped if isinstance(raw, list) else clamped[0]
    return out, notes


__all__ = ["MAPPINGS", "NO_MAPPING", "EffectMapping", "Factor", "TextureSlot", "blinn_roughness", "evaluate",
           "schlick_ior"]  # fmt: skip
