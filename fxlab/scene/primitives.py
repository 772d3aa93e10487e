"""Procedural meshes: the analytic shapes the techniques need as test subjects and stand-ins.

Every primitive is a complete MeshData (positions, normals, uvs, tangents), front faces CCW
seen from outside (GL's default), normals outward. Parametric surfaces are built so that the
uv map is not mirrored seen from outside (tangent w = +1): then CCW in uv space is CCW on
screen, which is how the winding is guaranteed rather than patched.

Sizes and orientation (Y up; ``character`` and ``hand`` face +Z):

===============  =======================================================================
generator        arguments (defaults)
===============  =======================================================================
``sphere``       radius 1, segments [slices 50, stacks 50] (or slices/stacks)
``torus``        major 1, minor 0.3, segments [64, 24]; ring in XZ around +Y
``capsule``      radius 0.5, height 2 (tip to tip, along Y, centred), segments [32, 8]
                 (slices, rings per cap), cylinder_rings 1
``box``          size [1, 1, 1] (number or 3-vector), inward false
``plane``        size [1, 1] (X, Z), segments [1, 1]; in XZ facing +Y
``character``    height 1.8 (stands on y = 0), arm_angle 20 (degrees from vertical),
                 detail 24 (slices per piece)
``hand``         length 2 (wrist end to middle fingertip, centred on the origin, fingers +Y,
                 palm facing +Z), spread 8 (degrees between fingers), curl 0 (degrees per
                 joint, towards the palm), side right|left, detail 24
``hand_bones``   the same arguments as hand, plus bone_ratio 0.35: thin capsules inside each
                 finger, the palm and the wrist (an internal skeleton for thickness effects)
``room``         size [5, 3, 5]: an inward-facing box with the floor at y = 0; furniture false
                 (true adds a shelf against -Z and a table)
``toolbox``      size [0.5, 0.25, 0.22]: body, lid and handle, standing on y = 0
``shelf``        width 1.2, height 1.8, depth 0.35, shelves 4, standing on y = 0, back at -Z
``table``        size [1.4, 0.75, 0.8] (width, height, depth), standing on y = 0
===============  =======================================================================

Pieces of composite shapes (character, hand, room furniture) are closed meshes that overlap
rather than one watertight union: each piece renders correctly, but an all-layers thickness
pass counts overlaps twice.

The shapes live in fxlab.scene.shapes, the composite figures in fxlab.scene.figures and the
room furniture in fxlab.scene.furniture; this module re-exports them all and holds the
``generate()`` dispatch from effect.yaml arguments.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from fxlab import limits
from fxlab.scene.figures import (
    Capsule,
    Ellipsoid,
    Part,
    character,
    character_parts,
    hand,
    hand_bones,
    hand_parts,
    parts_contain,
    parts_mesh,
)
from fxlab.scene.furniture import room, shelf, table, toolbox
from fxlab.scene.hair_generators import gen_hair_ribbons, gen_head
from fxlab.scene.mesh import ArgReader, MeshData, SceneError, unknown_name_message
from fxlab.scene.shapes import F64, Vec3, box, capsule, plane, sphere, torus

__all__ = [
    "F64",
    "GENERATORS",
    "MESH_ENTRY_KEYS",
    "Capsule",
    "Ellipsoid",
    "Part",
    "Vec3",
    "box",
    "capsule",
    "character",
    "character_parts",
    "generate",
    "hand",
    "hand_bones",
    "hand_parts",
    "parts_contain",
    "parts_mesh",
    "plane",
    "room",
    "shelf",
    "sphere",
    "table",
    "toolbox",
    "torus",
]


# --- dispatch from effect.yaml ---------------------------------------------------------------

# Keys of a mesh entry that belong to the caller (placement), not to the generator.
MESH_ENTRY_KEYS = ("generator", "translate", "rotate", "scale")


def _segments2(
    r: ArgReader, default: tuple[int, int], minimum: int, names: tuple[str, str] | None = None
) -> tuple[int, int]:
    seg = r.ints("segments", default, 2, scalar=True, lo=minimum)
    a, b = seg
    if names is not None:
        a = r.integer(names[0], a, lo=minimum)
        b = r.integer(names[1], b, lo=minimum)
    _check_vertices(r, "segments", f"{a}x{b}", (a + 1) * (b + 1))
    return a, b


def _check_vertices(r: ArgReader, key: str, shown: str, vertices: int) -> None:
    """Refuse a mesh before allocating it when its vertex count is over the limit."""
    limit = limits.MESH_VERTICES
    if vertices > limit.value:
        raise r.error(key, f"{shown} needs about {vertices:,} vertices, over the limit of "
                           f"{limit.value:,} (set {limit.env} to raise it)")  # fmt: skip


def _detail(r: ArgReader) -> int:
    """Slices per piece of a composite figure; each piece has about 2·detail² vertices."""
    detail = r.integer("detail", 24, lo=6)
    _check_vertices(r, "detail", str(detail), 2 * detail * detail)
    return detail


def _gen_sphere(r: ArgReader) -> MeshData:
    radius = r.number("radius", 1.0, positive=True)
    slices, stacks = _segments2(r, (50, 50), 3, ("slices", "stacks"))
    r.finish()
    return sphere(radius, slices, stacks)


def _gen_torus(r: ArgReader) -> MeshData:
    major = r.number("major", 1.0, positive=True)
    minor = r.number("minor", 0.3, positive=True)
    seg = _segments2(r, (64, 24), 3)
    r.finish()
    return torus(major, minor, seg)


def _gen_capsule(r: ArgReader) -> MeshData:
    radius = r.number("radius", 0.5, positive=True)
    height = r.number("height", 2.0, positive=True)
    seg = _segments2(r, (32, 8), 1)
    rings = r.integer("cylinder_rings", 1, lo=1)
    r.finish()
    return capsule(radius, height, seg, rings)


def _gen_box(r: ArgReader) -> MeshData:
    size = r.vec("size", (1.0, 1.0, 1.0), 3, scalar=True, positive=True)
    inward = r.flag("inward", False)
    r.finish()
    return box(size, inward)


def _gen_plane(r: ArgReader) -> MeshData:
    size = r.vec("size", (1.0, 1.0), 2, scalar=True, positive=True)
    seg = _segments2(r, (1, 1), 1)
    r.finish()
    return plane(size, seg)


def _gen_character(r: ArgReader) -> MeshData:
    height = r.number("height", 1.8, positive=True)
    arm = r.number("arm_angle", 20.0, lo=0.0, hi=90.0)
    detail = r.integer("detail", 24, lo=6)
    r.finish()
    return character(height, arm, detail)


def _hand_args(r: ArgReader) -> tuple[float, float, float, str, int]:
    return (
        r.number("length", 2.0, positive=True),
        r.number("spread", 8.0, lo=-10.0, hi=30.0),
        r.number("curl", 0.0, lo=-30.0, hi=90.0),
        r.choice("side", "right", ("right", "left")),
        _detail(r),
    )


def _gen_hand(r: ArgReader) -> MeshData:
    args = _hand_args(r)
    r.finish()
    return hand(*args)


def _gen_hand_bones(r: ArgReader) -> MeshData:
    length, spread, curl, side, detail = _hand_args(r)
    ratio = r.number("bone_ratio", 0.35, lo=0.05, hi=0.9)
    r.finish()
    return hand_bones(length, spread, curl, side, detail, ratio)


def _gen_room(r: ArgReader) -> MeshData:
    size = r.vec("size", (5.0, 3.0, 5.0), 3, scalar=True, positive=True)
    furniture = r.flag("furniture", False)
    r.finish()
    return room(size, furniture)


def _gen_toolbox(r: ArgReader) -> MeshData:
    size = r.vec("size", (0.5, 0.25, 0.22), 3, scalar=True, positive=True)
    r.finish()
    return toolbox(size)


def _gen_shelf(r: ArgReader) -> MeshData:
    width = r.number("width", 1.2, positive=True)
    height = r.number("height", 1.8, positive=True)
    depth = r.number("depth", 0.35, positive=True)
    shelves = r.integer("shelves", 4, lo=0, hi=50)
    r.finish()
    return shelf(width, height, depth, shelves)


def _gen_table(r: ArgReader) -> MeshData:
    size = r.vec("size", (1.4, 0.75, 0.8), 3, scalar=True, positive=True)
    r.finish()
    return table(size)


GENERATORS: dict[str, Callable[[ArgReader], MeshData]] = {
    "sphere": _gen_sphere,
    "torus": _gen_torus,
    "capsule": _gen_capsule,
    "box": _gen_box,
    "plane": _gen_plane,
    "character": _gen_character,
    "hand": _gen_hand,
    "hand_bones": _gen_hand_bones,
    "room": _gen_room,
    "toolbox": _gen_toolbox,
    "shelf": _gen_shelf,
    "table": _gen_table,
    "head": gen_head,  # fxlab.scene.hair_generators
    "hair_ribbons": gen_hair_ribbons,
}


def generate(name: str, args: Mapping[str, object] | None = None) -> MeshData:
    """Build the mesh generator `name` with `args` (a mesh entry minus placement keys).

    The placement keys ``generator``, ``translate``, ``rotate`` and ``scale`` are ignored if
    present, so a whole mesh entry may be passed; the caller applies the model matrix.
    """
    if name not in GENERATORS:
        raise SceneError(unknown_name_message("mesh generator", str(name), GENERATORS))
    reader = ArgReader(f"mesh generator '{name}'", args, ignore=MESH_ENTRY_KEYS)
    return GENERATORS[name](reader)
