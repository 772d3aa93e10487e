"""The parameter model: what one tunable uniform of an effect is.

A ParamSpec is built from a uniform declaration in GLSL source plus its annotations
(see docs/annotations.md). The UI turns it into a widget, presets store values for it,
exporters translate it. It is plain, frozen data with no GL in sight.

Values are plain Python: bool, int, float, str (texture paths), or tuples of those
(vectors, flattened column-major matrices, arrays of any of these).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Literal, TypeAlias

Value: TypeAlias = "bool | int | float | str | tuple[Value, ...] | None"

BaseType = Literal["float", "int", "uint", "bool", "sampler"]


@dataclass(frozen=True)
class GlslType:
    """Shape of a GLSL type: base scalar kind, component count and matrix columns."""

    name: str
    base: BaseType
    components: int = 1  # scalars 1, vecN N, matCxR C*R
    columns: int = 1  # matrices only: number of columns

    @property
    def is_matrix(self) -> bool:
        return self.name.startswith(("mat", "dmat"))

    @property
    def is_vector(self) -> bool:
        return self.components > 1 and not self.is_matrix

    @property
    def is_sampler(self) -> bool:
        return self.base == "sampler"


def _build_types() -> dict[str, GlslType]:
    types: dict[str, GlslType] = {
        "float": GlslType("float", "float"),
        "int": GlslType("int", "int"),
        "uint": GlslType("uint", "uint"),
        "bool": GlslType("bool", "bool"),
    }
    for n in (2, 3, 4):
        types[f"vec{n}"] = GlslType(f"vec{n}", "float", n)
        types[f"ivec{n}"] = GlslType(f"ivec{n}", "int", n)
        types[f"uvec{n}"] = GlslType(f"uvec{n}", "uint", n)
        types[f"bvec{n}"] = GlslType(f"bvec{n}", "bool", n)
        types[f"mat{n}"] = GlslType(f"mat{n}", "float", n * n, n)
        for r in (2, 3, 4):
            types[f"mat{n}x{r}"] = GlslType(f"mat{n}x{r}", "float", n * r, n)
    for s in (
        "sampler1D",
        "sampler2D",
        "sampler3D",
        "samplerCube",
        "sampler2DShadow",
        "samplerCubeShadow",
        "sampler2DArray",
        "sampler2DArrayShadow",
        "sampler2DRect",
        "isampler2D",
        "usampler2D",
        "isampler3D",
        "usampler3D",
        "sampler2DMS",
    ):
        types[s] = GlslType(s, "sampler")
    return types


GLSL_TYPES: dict[str, GlslType] = _build_types()


class Widget(StrEnum):
    """How the workbench presents a parameter."""

    SLIDER = "slider"  # float/int with a range
    DRAG = "drag"  # float/int without a known range
    COLOR = "color"  # vec3/vec4 with @color
    CHECKBOX = "checkbox"  # bool
    BUTTON = "button"  # bool with @button: true for the one frame after a click (an ISF event)
    COMBO = "combo"  # int with @enum
    TEXTURE = "texture"  # samplers
    VECTOR = "vector"  # vecN / ivecN / bvecN without @color
    MATRIX = "matrix"  # matN
    NONE = "none"  # @hidden


@dataclass(frozen=True)
class SourceLocation:
    """A place in an original (pre-include) source file."""

    path: str
    line: int

    def __str__(self) -> str:
        return f"{self.path}:{self.line}"


@dataclass(frozen=True)
class ParamSpec:
    """One tunable uniform.

    `minimum`/`maximum` apply per component for vectors; `range_inferred` says the range
    was guessed from the default (no @range). Enum parameters store the chosen index as
    an int; `choices` holds the labels.
    """

    name: str
    type: str
    default: Value
    widget: Widget
    array_size: int | None = None
    minimum: float | None = None
    maximum: float | None = None
    step: float | None = None
    log: bool = False
    range_inferred: bool = False
    choices: tuple[str, ...] = ()
    group: str = "Parameters"
    label: str = ""
    tip: str = ""
    texture: str | None = None
    hidden: bool = False
    active: bool = True
    inactive_reason: str = ""
    location: SourceLocation | None = None
    passes: tuple[str, ...] = field(default=())  # passes whose shaders declare it
    order: float | None = None  # @order(n): where its group goes in the panel (lowest first)
    direction: bool = False  # @direction: a unit vec3 with a sphere gizmo
    hdr: float | None = None  # @hdr: a colour stored as linear colour x intensity; the top intensity
    audio: str = ""  # @audio: "wave" or "fft", a sampler2D fed from a WAV file (fxlab.runtime.audio)

    @property
    def glsl(self) -> GlslType:
        return GLSL_TYPES[self.type]

    @property
    def display_label(self) -> str:
        return self.label or self.name
