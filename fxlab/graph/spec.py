"""The declared effect: frozen dataclasses loaded from effect.yaml (docs/effect-format.md).

This is the "declare" phase of the render graph. Everything here is plain, immutable data
with the YAML line of each declaration, so that the compiler and the executor can report
problems where the user wrote them. `load_effect_spec` is the entry point; the YAML reading
behind it is in `fxlab.graph.load`, kept apart so that each module stays readable.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from fxlab.graph.errors import GraphDiagnostic
from fxlab.sandbox import effect_folders

KINDS = ("2d", "cube", "3d", "depth", "depth_cube", "2d_array")
INPUT_KINDS = ("scene", *KINDS)  # what a chain's `inputs` may be: a host pass drawing the scene, or a resource
DEPTH_KINDS = ("depth", "depth_cube")
COLOR_FORMATS: dict[str, int] = {  # bytes per texel
    "r8": 1, "rg8": 2, "rgba8": 4,
    "r16f": 2, "rg16f": 4, "rgba16f": 8,
    "r32f": 4, "rg32f": 8, "rgba32f": 16,
}  # fmt: skip
DEPTH_FORMATS: dict[str, int] = {"depth24": 4, "depth32f": 4}  # depth24 is stored padded to 32 bits
FILTERS = ("linear", "nearest")
WRAPS = ("clamp", "repeat", "mirror")
COMPARES = ("none", "less_equal", "less", "greater", "greater_equal")
DEPTH_FUNCS = ("never", "less", "equal", "less_equal", "greater", "not_equal", "greater_equal", "always")
CULLS = ("none", "back", "front")
BLEND_FACTORS = (
    "zero", "one", "src_color", "one_minus_src_color", "dst_color", "one_minus_dst_color",
    "src_alpha", "one_minus_src_alpha", "dst_alpha", "one_minus_dst_alpha",
    "constant_color", "one_minus_constant_color", "constant_alpha", "one_minus_constant_alpha",
    "src_alpha_saturate",
)  # fmt: skip
BLEND_OPS = ("add", "subtract", "reverse_subtract", "min", "max")
MESH_GENERATORS = ("sphere", "torus", "capsule", "box", "plane", "character", "hand", "hand_bones",
                   "room", "toolbox", "shelf", "table", "head", "hair_ribbons")  # fxlab.scene.primitives.GENERATORS
# Texture generator arguments that name a file of the effect folder (fxlab.scene.hair_generators):
# watched by live reload and copied by exports like a resource's `file`.
GENERATOR_FILE_ARGS: dict[str, tuple[str, ...]] = {"hair_strands": ("style",), "equirect": ("file",)}
MAX_SIDE = 16384  # pixels per side of any target
MAX_FACTOR = 8.0  # a size number up to this is a factor of the output size
MAX_BYTES = 2 << 30  # 2 GiB of targets in total
MAX_REPEAT = 4096
MAX_INSTANCES = 65536  # copies of a pass's meshes in one instanced draw (`draw: {instances: N}`)
CUBE_FACES = (0, 1, 2, 3, 4, 5)
SAMPLE_COUNTS = (1, 2, 4, 8)  # `samples` of a 2d or depth target: MSAA renderbuffers resolved after each pass
MULTISAMPLE_KINDS = ("2d", "depth")  # GL renderbuffers are 2d: no cube, array or 3d multisampling



def _no_lines() -> Mapping[str, int]:
    return MappingProxyType({})


def _empty() -> Mapping[str, Any]:
    return MappingProxyType({})


@dataclass(frozen=True)
class SizeSpec:
    """A target size: a factor of the output size, or absolute pixels ((w, h) or (w, h, d))."""

    factor: float | None = 1.0
    absolute: tuple[int, ...] | None = None

    def resolve(self, output: tuple[int, int]) -> tuple[int, ...]:
        """Pixel size for an output size: a factor rounds and never goes below 1."""
        if self.absolute is not None:
            return self.absolute
        f = 1.0 if self.factor is None else self.factor
        return (max(1, round(output[0] * f)), max(1, round(output[1] * f)))

    def __str__(self) -> str:
        if self.absolute is not None:
            return "x".join(str(v) for v in self.absolute)
        return f"{self.factor:g}x output"


@dataclass(frozen=True)
class ResourceSpec:
    """A named texture: an input (file or generator) or a render target."""

    name: str
    kind: str = "2d"
    format: str = ""  # "" picks the kind's default: rgba8, or depth24 for depth kinds
    size: SizeSpec = field(default_factory=SizeSpec)
    layers: int = 1  # 2d_array layers, or the depth of a 3d texture
    filter: str = "linear"
    wrap: str = "clamp"
    mipmaps: bool = False
    compare: str = "none"
    persistent: bool = False
    file: tuple[str, ...] | None = None  # relative to the effect root; 6 entries for cube faces
    generator: str | None = None
    args: Mapping[str, object] = field(default_factory=_empty)
    line: int = 0
    clear: tuple[float, ...] = ()  # initial contents of a persistent resource: 4 colour floats or 1 depth
    implicit: bool = False  # the implicit `output` resource
    samples: int = 1  # > 1: passes draw into an MSAA renderbuffer, resolved into the texture after each pass
    lines: Mapping[str, int] = field(default_factory=_no_lines, compare=False, repr=False)

    def __post_init__(self) -> None:
        if not self.format:
            object.__setattr__(self, "format", "depth24" if self.kind in DEPTH_KINDS else "rgba8")

    @property
    def is_input(self) -> bool:
        return self.file is not None or self.generator is not None

    @property
    def is_depth(self) -> bool:
        return self.kind in DEPTH_KINDS

    @property
    def is_cube(self) -> bool:
        return self.kind in ("cube", "depth_cube")

    @property
    def is_float(self) -> bool:
        """True for formats that store floats (16f, 32f, depth32f), which PNG cannot hold."""
        return self.format.endswith("f")

    @property
    def bytes_per_texel(self) -> int:
        return COLOR_FORMATS.get(self.format) or DEPTH_FORMATS.get(self.format, 4)

    @property
    def initial_clear(self) -> tuple[float, ...]:
        """What a persistent resource starts as: `clear`, else zeros (colour) or 1.0 (depth)."""
        if self.clear:
            return self.clear
        return (1.0,) if self.is_depth else (0.0, 0.0, 0.0, 0.0)

    def dims(self, output: tuple[int, int]) -> tuple[int, int, int]:
        """(width, height, layers-or-depth) in pixels for an output size."""
        size = self.size.resolve(output)
        depth = size[2] if len(size) > 2 else (self.layers if self.kind in ("3d", "2d_array") else 1)
        return size[0], size[1], depth

    @property
    def multisampled(self) -> bool:
        return self.samples > 1

    def byte_size(self, output: tuple[int, int]) -> int:
        """GPU bytes of one texture of this resource (faces, layers and mip chain included),
        plus its multisample renderbuffer when it has `samples`."""
        w, h, d = self.dims(output)
        msaa = w * h * self.samples * self.bytes_per_texel if self.multisampled else 0
        faces = 6 if self.is_cube else 1
        total = 0
        while True:
            total += w * h * d
            if not self.mipmaps or (w == 1 and h == 1 and (d == 1 or self.kind != "3d")):
                break
            w, h = max(1, w // 2), max(1, h // 2)
            if self.kind == "3d":
                d = max(1, d // 2)
        return total * faces * self.bytes_per_texel + msaa

    def line_of(self, key: str) -> int:
        return self.lines.get(key, self.line)


@dataclass(frozen=True)
class BlendSpec:
    """Blend state with GL-style lowercase factor and equation names."""

    src: str = "one"
    dst: str = "zero"
    op: str = "add"
    src_alpha: str = "one"
    dst_alpha: str = "zero"
    op_alpha: str = "add"
    constant: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)  # for constant_* factors


def _preset(src: str, dst: str, op: str, src_a: str | None = None, dst_a: str | None = None) -> BlendSpec:
    return BlendSpec(src, dst, op, src_a or src, dst_a or dst, op)


# GL's FUNC_SUBTRACT is src - dst: `subtract` draws src minus what is there; `reverse_subtract`
# takes the drawn colour away from what is there (dst - src). min/max ignore the factors.
BLEND_PRESETS: dict[str, BlendSpec] = {
    "add": _preset("one", "one", "add"),
    "subtract": _preset("one", "one", "subtract"),
    "reverse_subtract": _preset("one", "one", "reverse_subtract"),
    "alpha": _preset("src_alpha", "one_minus_src_alpha", "add", "one", "one_minus_src_alpha"),
    "premultiplied": _preset("one", "one_minus_src_alpha", "add"),
    "min": _preset("one", "one", "min"),
    "max": _preset("one", "one", "max"),
}


@dataclass(frozen=True)
class DepthSpec:
    """Depth state; `test` None means on exactly when the pass writes a depth resource."""

    test: bool | None = None
    func: str = "less"
    write: bool = True


@dataclass(frozen=True)
class ClearSpec:
    """What to clear before a pass; a None member is left as it is."""

    color: tuple[float, float, float, float] | None = (0.0, 0.0, 0.0, 0.0)
    depth: float | None = 1.0


@dataclass(frozen=True)
class DrawSpec:
    """What a pass draws: the fullscreen triangle, or the named meshes in order, each as `instances`
    copies in one instanced draw (the vertex stage tells them apart by gl_InstanceID)."""

    kind: str = "fullscreen"  # "fullscreen" | "meshes"
    meshes: tuple[str, ...] = ()
    instances: int = 1


@dataclass(frozen=True)
class PassSpec:
    """One declared pass. `lines` maps 'reads.U', 'writes.R', 'draw.M' and pass keys to YAML lines."""

    name: str
    vertex: str | None = None
    geometry: str | None = None
    fragment: str = ""
    defines: tuple[tuple[str, str], ...] = ()
    draw: DrawSpec = field(default_factory=DrawSpec)
    reads: tuple[tuple[str, str], ...] = ()  # (sampler uniform, resource)
    color_writes: tuple[str, ...] = ()
    depth_write: str | None = None
    clear: ClearSpec | None = None  # None: the default rule (see PlannedPass.clear)
    blend: BlendSpec | None = None
    depth: DepthSpec = field(default_factory=DepthSpec)
    cull: str = "none"
    polygon_offset: tuple[float, float] | None = None
    polygon_offset_params: tuple[str, str] | None = None  # float parameters (factor, units), read every frame
    color_mask: tuple[bool, bool, bool, bool] = (True, True, True, True)
    viewport: tuple[int, int, int, int] | None = None
    faces: tuple[int, ...] | None = None  # None: not given (all faces of a cube target)
    layer: int | None = None
    repeat: int = 1
    enabled_by: str | None = None
    cube_origin: tuple[float, float, float] | None = None
    cube_origin_param: str | None = None  # a vec3 parameter holding the origin (checked by load_effect)
    cube_near: float = 0.05
    cube_far: float = 100.0
    seamless: bool = True  # seamless cube filtering while this pass samples (off: per-face, e.g. atlas lookups)
    seamless_param: str | None = None  # a bool parameter that decides `seamless` every frame
    scene: str | None = None  # a chain pass re-rendering the host pass bound to this `scene` input
    camera_near: float | str | None = None  # the camera's near plane for this pass: a number or a float parameter
    camera_far: float | str | None = None  # the camera's far plane for this pass (None: the camera's own)
    alpha_to_coverage: bool = False  # fragment alpha becomes MSAA sample coverage (multisampled targets only)
    line: int = 0
    lines: Mapping[str, int] = field(default_factory=_no_lines, compare=False, repr=False)

    @property
    def writes(self) -> tuple[str, ...]:
        """Every resource written, colour attachments first, then the depth target."""
        return self.color_writes + ((self.depth_write,) if self.depth_write is not None else ())

    @property
    def read_resources(self) -> tuple[str, ...]:
        """Resources read, each once, in declaration order."""
        return tuple(dict.fromkeys(r for _, r in self.reads))

    def line_of(self, key: str) -> int:
        return self.lines.get(key, self.line)


@dataclass(frozen=True)
class MeshSpec:
    """A named mesh: a generator with args, or a file; plus its model transform."""

    name: str
    generator: str | None = None
    file: str | None = None
    args: Mapping[str, object] = field(default_factory=_empty)
    translate: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rotate: tuple[float, float, float] = (0.0, 0.0, 0.0)  # Euler degrees, XYZ
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)
    line: int = 0
    enabled_by: str | None = None  # a condition (see condition_holds); off: passes skip this mesh
    # level of detail: the generator's `detail` / `segments` lowered as far as keeps the mesh
    # within this many output pixels of the full one (fxlab.runtime.lod); None: as given
    lod_error: float | None = None


@dataclass(frozen=True)
class CameraSpec:
    """The orbit camera that feeds u_view, u_projection and the other matrix built-ins."""

    type: str = "perspective"
    fov: float = 45.0
    extent: tuple[float, float, float, float] = (-1.25, 1.25, -1.25, 1.25)
    near: float = 0.1
    far: float = 100.0
    target: tuple[float, float, float] = (0.0, 0.0, 0.0)
    distance: float = 3.0
    yaw: float = 30.0
    pitch: float = 15.0
    up: tuple[float, float, float] = (0.0, 1.0, 0.0)


@dataclass(frozen=True)
class InputSpec:
    """A chain's declared input (`inputs:`): a host resource of a kind, or a host pass drawing the scene."""

    name: str
    kind: str = "2d"  # "scene" or one of KINDS
    line: int = 0


@dataclass(frozen=True)
class UseSpec:
    """One entry of `uses:`: another effect or chain folder run as a sub-graph under `prefix`."""

    prefix: str
    chain: str  # a chain name (chains/, then effects/) or a folder path relative to the using file
    group: str | None = None  # panel group of the chain's parameters (default: the chain's name)
    bind: Mapping[str, str] = field(default_factory=_empty)  # chain input -> host resource or pass
    output: str | None = None  # host resource the chain's output becomes (default: the host's output)
    values: Mapping[str, object] = field(default_factory=_empty)  # this host's defaults for chain parameters
    line: int = 0
    lines: Mapping[str, int] = field(default_factory=_no_lines, compare=False, repr=False)

    def line_of(self, key: str) -> int:
        return self.lines.get(key, self.line)


@dataclass(frozen=True)
class SubgraphSpec:
    """What one expanded use brought into the flat spec: for diagnostics, the panel and `fxlab graph`."""

    prefix: str  # "dof", or "outer.inner" for a chain used by a chain
    name: str  # the chain's name
    path: Path  # the chain's yaml file
    used_at: str  # "FILE:LINE" of the `uses` entry
    group: str
    passes: tuple[str, ...] = ()  # every pass it added (prefixed names)
    own_passes: tuple[str, ...] = ()  # those running the chain's own shaders (not scene re-renders)
    resources: tuple[str, ...] = ()  # resources it added (prefixed names)
    bindings: Mapping[str, str] = field(default_factory=_empty)  # chain input or output -> host name
    defaults: Mapping[str, object] = field(default_factory=_empty)  # the use's `values`: new parameter defaults
    defaults_at: Mapping[str, str] = field(default_factory=_empty)  # "FILE:LINE" of each of them


CHANNELS = ("r", "g", "b", "a")


@dataclass(frozen=True)
class ReadoutSpec:
    """A number the workbench shows beside the passes (`readouts:`), so counts need no script.

    Either the texels of `resource` (one `column` of it, when given) whose `channel` is above
    `above`, counted after each frame; or the generator argument `arg` of `mesh`.
    """

    label: str
    resource: str | None = None
    column: int | None = None
    channel: int = 0  # index into CHANNELS
    above: float = 0.0
    mesh: str | None = None
    arg: str | None = None
    enabled_by: str | None = None  # a condition (see condition_holds); off: not shown
    line: int = 0


@dataclass(frozen=True)
class EffectSpec:
    """A whole effect as declared; compile_plan turns it into a Plan without changing it."""

    name: str
    description: str = ""
    root: Path = Path(".")
    path: Path = Path("effect.yaml")
    output: str = "output"
    include_paths: tuple[Path, ...] = ()
    allow_outside: bool = False  # read files outside the effect's folders (fxlab.sandbox)
    defines: tuple[tuple[str, str], ...] = ()
    camera: CameraSpec = field(default_factory=CameraSpec)
    meshes: Mapping[str, MeshSpec] = field(default_factory=_empty)
    resources: Mapping[str, ResourceSpec] = field(default_factory=_empty)
    passes: tuple[PassSpec, ...] = ()
    snapshot: Mapping[str, object] = field(default_factory=_empty)
    warnings: tuple[GraphDiagnostic, ...] = ()
    # the `snapshot:` block as parsed, with its lines (a yamlio.LinedDict), and the line of its key:
    # snapshot settings name file:line in their messages without reading effect.yaml again
    snapshot_source: object = field(default=None, compare=False)
    snapshot_line: int = 0
    inputs: Mapping[str, InputSpec] = field(default_factory=_empty)  # a chain's inputs (docs/effect-format.md)
    uses: tuple[UseSpec, ...] = ()  # sub-graphs; load_effect_spec expands them into passes and resources
    subgraphs: tuple[SubgraphSpec, ...] = ()  # what the expansion added, outermost first
    readouts: tuple[ReadoutSpec, ...] = ()  # counts the workbench shows (docs/effect-format.md#readouts)

    def origins(self) -> dict[str, tuple[str, str]]:
        """Pass name -> (file that declared it, where it is used) for passes that came from a sub-graph."""
        out: dict[str, tuple[str, str]] = {}
        for sub in reversed(self.subgraphs):  # innermost first: a nested pass names its own file
            for name in sub.passes:
                out.setdefault(name, (str(sub.path), f"in '{sub.prefix}', used at {sub.used_at}"))
        return out

    def readable_folders(self) -> list[Path] | None:
        """Folders the effect's files must resolve into (None: anywhere); see fxlab.sandbox.

        A chain or effect the effect `uses` is readable too: naming it is the permission."""
        folders = effect_folders(self.root, self.include_paths, self.allow_outside)
        if folders is None:
            return None
        return list(dict.fromkeys([*folders, *(Path(s.path).parent.resolve() for s in self.subgraphs)]))

    def pass_named(self, name: str) -> PassSpec | None:
        return next((p for p in self.passes if p.name == name), None)


def condition_param(condition: str) -> str:
    """The bool parameter an `enabled_by` condition names: `NAME` or `!NAME`."""
    return condition[1:] if condition.startswith("!") else condition


def condition_holds(condition: str | None, values: Mapping[str, object]) -> bool:
    """`enabled_by`: NAME holds while the bool is true, !NAME while it is false; no condition always holds.

    A parameter missing from `values` counts as holding, so nothing vanishes for want of a value.
    """
    if not condition:
        return True
    name = condition_param(condition)
    if name not in values:
        return True
    return bool(values[name]) != condition.startswith("!")


def implicit_output() -> ResourceSpec:
    """The `output` resource every effect has unless it declares its own."""
    return ResourceSpec("output", implicit=True)


def load_effect_spec(folder_or_yaml: Path) -> EffectSpec:
    """Load an effect folder (or its effect.yaml) with its `uses` expanded; raises GraphError listing
    every problem."""
    from fxlab.graph.compose import expand_uses
    from fxlab.graph.load import read_effect_spec

    return expand_uses(read_effect_spec(Path(folder_or_yaml)))
