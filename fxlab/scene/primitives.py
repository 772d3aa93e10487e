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
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TypeAlias

import numpy as np
from numpy.typing import NDArray

from fxlab.scene.mesh import ArgReader, MeshData, SceneError, merge_meshes, unknown_name_message
from fxlab.scene.tangents import compute_tangents
from fxlab.scene.transforms import rotation_axis_angle, rotation_between, scaling, translation

F64 = NDArray[np.float64]
Vec3 = tuple[float, float, float]


# --- building blocks -------------------------------------------------------------------------


def _grid_indices(rows: int, cols: int) -> NDArray[np.int64]:
    """Two CCW-in-uv triangles per cell of a (rows+1) x (cols+1) vertex grid (u along cols, v along rows)."""
    j, i = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    v00 = (j * (cols + 1) + i).ravel()
    v01 = v00 + 1
    v10 = v00 + cols + 1
    v11 = v10 + 1
    return np.concatenate([np.stack([v00, v01, v11], 1), np.stack([v00, v11, v10], 1)])


def _finish(
    positions: F64, normals: F64, uvs: F64, indices: NDArray[np.int64], drop_degenerate: bool = True
) -> MeshData:
    """Drop zero-area triangles (poles, cone tips), derive tangents, pack into MeshData."""
    if drop_degenerate and indices.size:
        p = positions
        area2 = np.linalg.norm(
            np.cross(p[indices[:, 1]] - p[indices[:, 0]], p[indices[:, 2]] - p[indices[:, 0]]), axis=1
        )
        scale = max(float(np.ptp(p, axis=0).max()), 1e-30) if p.size else 1.0
        indices = indices[area2 > 1e-12 * scale * scale]
    tangents = compute_tangents(positions, normals, uvs, indices)
    return MeshData(positions, normals, uvs, tangents, indices)


def _lathe(profile_r: F64, profile_y: F64, normal_r: F64, normal_y: F64, v: F64, slices: int) -> MeshData:
    """Surface of revolution about +Y from a profile ordered bottom to top (v increasing).

    The angle phi = 2*pi*u runs from +X towards -Z (counter-clockwise seen from +Y), which with
    v increasing upwards makes the uv map unmirrored seen from outside.
    """
    u = np.linspace(0.0, 1.0, slices + 1)
    phi = 2.0 * math.pi * u
    cos_p, sin_p = np.cos(phi), -np.sin(phi)
    rows = len(profile_r)
    pos = np.stack(
        [
            profile_r[:, None] * cos_p[None, :],
            np.repeat(profile_y[:, None], slices + 1, 1),
            profile_r[:, None] * sin_p[None, :],
        ],
        axis=-1,
    ).reshape(-1, 3)
    nrm = np.stack(
        [
            normal_r[:, None] * cos_p[None, :],
            np.repeat(normal_y[:, None], slices + 1, 1),
            normal_r[:, None] * sin_p[None, :],
        ],
        axis=-1,
    ).reshape(-1, 3)
    uvs = np.stack([np.tile(u, rows), np.repeat(v, slices + 1)], axis=1).reshape(rows, slices + 1, 2)
    # At a pole all columns meet in one point and each cell keeps one triangle touching it: give
    # that triangle's pole vertex the cell's centre u, so the texture does not twist there.
    if abs(profile_r[0]) < 1e-12:
        uvs[0, :, 0] = np.minimum(u + 0.5 / slices, 1.0)  # bottom cell i uses pole column i
    if abs(profile_r[-1]) < 1e-12:
        uvs[-1, :, 0] = np.maximum(u - 0.5 / slices, 0.0)  # top cell i uses pole column i + 1
    return _finish(pos, nrm, uvs.reshape(-1, 2), _grid_indices(rows - 1, slices))


def _check_segments(name: str, value: int, minimum: int) -> int:
    if value < minimum:
        raise SceneError(f"{name}: needs at least {minimum} segments, got {value}")
    return value


def sphere(radius: float = 1.0, slices: int = 50, stacks: int = 50) -> MeshData:
    """UV sphere centred on the origin; u around +Y from +X, v = 0 at the south pole, 1 at the north."""
    _check_segments("sphere slices", slices, 3)
    _check_segments("sphere stacks", stacks, 2)
    theta = np.linspace(math.pi, 0.0, stacks + 1)  # polar angle from +Y, south to north
    nr, ny = np.sin(theta), np.cos(theta)
    nr[0] = nr[-1] = 0.0
    v = np.linspace(0.0, 1.0, stacks + 1)
    return _lathe(radius * nr, radius * ny, nr, ny, v, slices)


def capsule(
    radius: float = 0.5, height: float = 2.0, segments: tuple[int, int] = (32, 8), cylinder_rings: int = 1
) -> MeshData:
    """Capsule along Y centred on the origin; height is tip to tip (>= 2 * radius), rings per hemisphere."""
    slices, rings = segments
    _check_segments("capsule slices", slices, 3)
    _check_segments("capsule rings", rings, 1)
    if height < 2 * radius:
        raise SceneError(f"capsule: height {height} is less than 2 * radius {radius}")
    half = height / 2.0 - radius
    a = np.linspace(-math.pi / 2, 0.0, rings + 1)  # bottom cap: latitude -90 .. 0
    b = np.linspace(0.0, math.pi / 2, rings + 1)
    nr_b, ny_b = np.cos(a), np.sin(a)
    nr_t, ny_t = np.cos(b), np.sin(b)
    cyl = np.linspace(-half, half, cylinder_rings + 1)[1:-1]
    nr = np.concatenate([nr_b, np.ones_like(cyl), nr_t]) if half > 0 else np.concatenate([nr_b, nr_t[1:]])
    ny = np.concatenate([ny_b, np.zeros_like(cyl), ny_t]) if half > 0 else np.concatenate([ny_b, ny_t[1:]])
    y = np.concatenate([radius * ny_b - half, cyl, radius * ny_t + half]) if half > 0 else radius * ny
    nr[0] = nr[-1] = 0.0
    r = radius * nr
    # v by arc length along the profile, so texels are evenly sized.
    steps = np.hypot(np.diff(r), np.diff(y))
    v = np.concatenate([[0.0], np.cumsum(steps)])
    v /= v[-1]
    return _lathe(r, y, nr, ny, v, slices)


def torus(major: float = 1.0, minor: float = 0.3, segments: tuple[int, int] = (64, 24)) -> MeshData:
    """Torus around +Y in the XZ plane; u along the ring (from +X towards -Z), v around the tube."""
    seg_u, seg_v = segments
    _check_segments("torus segments", seg_u, 3)
    _check_segments("torus segments", seg_v, 3)
    if minor <= 0 or major <= minor:
        raise SceneError(f"torus: need 0 < minor < major, got major={major}, minor={minor}")
    u = np.linspace(0.0, 1.0, seg_u + 1)
    v = np.linspace(0.0, 1.0, seg_v + 1)
    vv, uu = np.meshgrid(v, u, indexing="ij")
    phi, th = 2 * math.pi * uu, 2 * math.pi * vv
    ring = major + minor * np.cos(th)
    pos = np.stack([ring * np.cos(phi), minor * np.sin(th), -ring * np.sin(phi)], -1).reshape(-1, 3)
    nrm = np.stack([np.cos(th) * np.cos(phi), np.sin(th), -np.cos(th) * np.sin(phi)], -1).reshape(-1, 3)
    uvs = np.stack([uu.ravel(), vv.ravel()], 1)
    return _finish(pos, nrm, uvs, _grid_indices(seg_v, seg_u))


_BOX_FACES: tuple[tuple[Vec3, Vec3, Vec3], ...] = (
    # normal, u axis, v axis with u x v = normal (unmirrored seen from outside)
    ((1, 0, 0), (0, 0, -1), (0, 1, 0)),
    ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
    ((0, 1, 0), (1, 0, 0), (0, 0, -1)),
    ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
    ((0, 0, 1), (1, 0, 0), (0, 1, 0)),
    ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
)


def box(size: float | Sequence[float] = (1.0, 1.0, 1.0), inward: bool = False) -> MeshData:
    """Axis-aligned box centred on the origin, 4 vertices per face (flat normals, uv 0..1 per face).

    inward=True turns it into a room: faces and normals point in, uvs unmirrored seen from inside.
    """
    s = np.broadcast_to(np.asarray(size, dtype=np.float64), (3,))
    if np.any(s <= 0):
        raise SceneError(f"box: size must be > 0, got {size!r}")
    half = s / 2.0
    pos, nrm, uvs, idx = [], [], [], []
    corners = ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0))
    for k, (n, ua, va) in enumerate(_BOX_FACES):
        nv, uv_, vv = (np.asarray(x, dtype=np.float64) for x in (n, ua, va))
        if inward:
            uv_ = -uv_
        for cu, cv in corners:
            pos.append((nv + (2 * cu - 1) * uv_ + (2 * cv - 1) * vv) * half)
            nrm.append(-nv if inward else nv)
            uvs.append((cu, cv))
        b = 4 * k
        idx += [(b, b + 1, b + 2), (b, b + 2, b + 3)]
    return _finish(np.array(pos), np.array(nrm), np.array(uvs), np.array(idx, dtype=np.int64))


def plane(size: float | Sequence[float] = (1.0, 1.0), segments: tuple[int, int] = (1, 1)) -> MeshData:
    """Plane in XZ centred on the origin, facing +Y; u along +X, v along -Z (unmirrored from above)."""
    sx, sz = np.broadcast_to(np.asarray(size, dtype=np.float64), (2,))
    nx, nz = segments
    _check_segments("plane segments", nx, 1)
    _check_segments("plane segments", nz, 1)
    if sx <= 0 or sz <= 0:
        raise SceneError(f"plane: size must be > 0, got {size!r}")
    u = np.linspace(0.0, 1.0, nx + 1)
    v = np.linspace(0.0, 1.0, nz + 1)
    vv, uu = np.meshgrid(v, u, indexing="ij")
    pos = np.stack([(uu - 0.5) * sx, np.zeros_like(uu), (0.5 - vv) * sz], -1).reshape(-1, 3)
    nrm = np.tile([0.0, 1.0, 0.0], (pos.shape[0], 1))
    uvs = np.stack([uu.ravel(), vv.ravel()], 1)
    return _finish(pos, nrm, uvs, _grid_indices(nz, nx))


# --- composite shapes from analytic parts ----------------------------------------------------


@dataclass(frozen=True)
class Capsule:
    """All points within radius of the segment a-b."""

    a: Vec3
    b: Vec3
    radius: float

    def contains(self, points: F64, margin: float = 0.0) -> NDArray[np.bool_]:
        p = np.asarray(points, dtype=np.float64)
        a, b = np.asarray(self.a), np.asarray(self.b)
        ab = b - a
        denom = float(ab @ ab)
        t = np.clip(((p - a) @ ab) / denom, 0.0, 1.0) if denom > 0 else np.zeros(len(p))
        d = np.linalg.norm(p - (a + t[:, None] * ab), axis=1)
        return np.asarray(d <= self.radius - margin)

    def mesh(self, slices: int, rings: int) -> MeshData:
        a, b = np.asarray(self.a, dtype=np.float64), np.asarray(self.b, dtype=np.float64)
        length = float(np.linalg.norm(b - a))
        m = capsule(self.radius, length + 2 * self.radius, (slices, rings))
        if length > 1e-12:
            m = m.transformed(rotation_between((0.0, 1.0, 0.0), b - a))
        return m.transformed(translation((a + b) / 2))


@dataclass(frozen=True)
class Ellipsoid:
    """All points with sum(((p - centre) / radii)^2) <= 1 (axis-aligned)."""

    centre: Vec3
    radii: Vec3

    def contains(self, points: F64, margin: float = 0.0) -> NDArray[np.bool_]:
        r = np.asarray(self.radii) - margin
        q = (np.asarray(points, dtype=np.float64) - np.asarray(self.centre)) / r
        return np.asarray(np.sum(q * q, axis=1) <= 1.0)

    def mesh(self, slices: int, rings: int) -> MeshData:
        m = sphere(1.0, slices, max(2 * rings, 4))
        return m.transformed(translation(self.centre) @ scaling(self.radii))


Part: TypeAlias = Capsule | Ellipsoid


def parts_mesh(parts: Sequence[Part], detail: int) -> MeshData:
    """Merge the meshes of analytic parts (detail = slices around each piece)."""
    _check_segments("detail", detail, 6)
    rings = max(detail // 4, 2)
    return merge_meshes([p.mesh(detail, rings) for p in parts])


def parts_contain(parts: Sequence[Part], points: F64, margin: float = 0.0) -> NDArray[np.bool_]:
    """True where a point lies inside at least one part (shrunk by margin): the oracle for inner meshes."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    inside = np.zeros(len(p), dtype=bool)
    for part in parts:
        inside |= part.contains(p, margin)
    return inside


def _scaled(parts: Sequence[Part], k: float, offset: Vec3 = (0.0, 0.0, 0.0)) -> list[Part]:
    o = np.asarray(offset)
    out: list[Part] = []
    for p in parts:
        if isinstance(p, Capsule):
            out.append(Capsule(_v3(np.asarray(p.a) * k + o), _v3(np.asarray(p.b) * k + o), p.radius * k))
        else:
            out.append(Ellipsoid(_v3(np.asarray(p.centre) * k + o), _v3(np.asarray(p.radii) * k)))
    return out


def _v3(a: F64 | Sequence[float]) -> Vec3:
    x, y, z = (float(v) for v in np.asarray(a, dtype=np.float64).reshape(3))
    return (x, y, z)


def character_parts(height: float = 1.8, arm_angle: float = 20.0) -> list[Part]:
    """Head, neck, chest, belly, pelvis, arms, hands, legs and feet of a figure facing +Z on y = 0."""
    a = math.radians(arm_angle)
    parts: list[Part] = [
        Ellipsoid((0.0, 1.685, 0.01), (0.095, 0.115, 0.105)),  # head (top at 1.80)
        Capsule((0.0, 1.46, 0.0), (0.0, 1.58, 0.0), 0.052),  # neck
        Ellipsoid((0.0, 1.27, 0.0), (0.19, 0.2, 0.115)),  # chest
        Ellipsoid((0.0, 1.03, 0.0), (0.155, 0.17, 0.105)),  # belly
        Ellipsoid((0.0, 0.9, 0.0), (0.17, 0.11, 0.115)),  # pelvis
    ]
    for side in (-1.0, 1.0):
        shoulder = np.array([side * 0.2, 1.41, 0.0])
        down = np.array([side * math.sin(a), -math.cos(a), 0.0])
        elbow = shoulder + 0.29 * down
        wrist = elbow + 0.26 * down + np.array([0.0, 0.0, 0.02])
        hand_end = wrist + 0.12 * down
        parts += [
            Ellipsoid(_v3(shoulder + [-side * 0.02, -0.01, 0.0]), (0.07, 0.06, 0.065)),  # shoulder
            Capsule(_v3(shoulder), _v3(elbow), 0.048),  # upper arm
            Capsule(_v3(elbow), _v3(wrist), 0.038),  # forearm
            Capsule(_v3(wrist + 0.03 * down), _v3(hand_end), 0.035),  # hand (mitten)
            Capsule((side * 0.095, 0.86, 0.0), (side * 0.1, 0.48, 0.01), 0.07),  # thigh
            Capsule((side * 0.1, 0.48, 0.01), (side * 0.1, 0.1, -0.01), 0.052),  # shin
            Ellipsoid((side * 0.1, 0.04, 0.05), (0.05, 0.04, 0.115)),  # foot (sole at y = 0)
        ]
    return _scaled(parts, height / 1.8)


def character(height: float = 1.8, arm_angle: float = 20.0, detail: int = 24) -> MeshData:
    """A figure about `height` tall standing on y = 0, facing +Z, arms angled out from the body."""
    if height <= 0:
        raise SceneError(f"character: height must be > 0, got {height}")
    return parts_mesh(character_parts(height, arm_angle), detail)


# Finger layout in units of the hand's length (wrist y = 0 to middle fingertip y = 1), right
# hand, palm facing +Z: base x, base y, phalanx lengths, base radius.
_FINGERS = (
    (0.135, 0.38, (0.19, 0.12, 0.10), 0.046),  # index
    (0.045, 0.40, (0.21, 0.135, 0.11), 0.048),  # middle
    (-0.045, 0.39, (0.20, 0.125, 0.10), 0.045),  # ring
    (-0.13, 0.36, (0.16, 0.10, 0.085), 0.039),  # little
)


def _finger_chain(
    base: F64, direction: F64, lengths: Sequence[float], radius: float, curl: float
) -> list[Capsule]:
    """Phalanges as capsules, each bent `curl` degrees towards +Z (the palm side) from the previous one."""
    out: list[Capsule] = []
    p, d = base, direction / np.linalg.norm(direction)
    axis = np.cross(d, [0.0, 0.0, 1.0])
    for k, length in enumerate(lengths):
        if k > 0 and curl and np.linalg.norm(axis) > 1e-9:
            d = rotation_axis_angle(axis, curl)[:3, :3] @ d
        q = p + length * d
        out.append(Capsule(_v3(p), _v3(q), radius * (1.0 - 0.08 * k)))
        p = q
    return out


def hand_parts(
    length: float = 2.0, spread: float = 8.0, curl: float = 0.0, side: str = "right", bone_ratio: float = 0.35
) -> tuple[list[Part], list[Part]]:
    """(flesh, bones) of a hand: palm, wrist, four fingers of three phalanges and a thumb.

    Bones follow the same chains, shortened at each joint and `bone_ratio` times as thick, plus
    metacarpals in the palm and two forearm-bone stubs in the wrist, so each lies inside the
    flesh. Final coordinates: centred on the origin, fingers along +Y, palm facing +Z.
    """
    if side not in ("right", "left"):
        raise SceneError(f"hand: side must be right or left, got {side!r}")
    if not 0 < bone_ratio < 1:
        raise SceneError(f"hand: bone_ratio must be in (0, 1), got {bone_ratio}")
    flesh: list[Part] = [
        Ellipsoid((0.0, 0.22, 0.0), (0.2, 0.25, 0.075)),  # palm
        Ellipsoid((0.0, -0.02, 0.0), (0.13, 0.17, 0.068)),  # wrist
    ]
    chains: list[list[Capsule]] = []
    for i, (bx, by, lengths, radius) in enumerate(_FINGERS):
        ang = math.radians(spread * (1.5 - i) - 2.0)
        d = np.array([math.sin(ang), math.cos(ang), 0.0])
        chains.append(_finger_chain(np.array([bx, by, 0.0]), d, lengths, radius, curl))
    # Thumb: from the palm's lower +X edge, up, out and a little towards the palm side.
    th = math.radians(32.0 + spread)
    chains.append(
        _finger_chain(
            np.array([0.14, 0.1, 0.02]),
            np.array([math.sin(th), math.cos(th), 0.25]),
            (0.13, 0.11, 0.09),
            0.055,
            curl * 0.5,
        )
    )
    bones: list[Part] = []
    for chain in chains:
        flesh += chain
        for c in chain:
            a, b = np.asarray(c.a), np.asarray(c.b)
            seg = b - a
            bones.append(Capsule(_v3(a + 0.12 * seg), _v3(b - 0.12 * seg), c.radius * bone_ratio))
    for bx, by, _lengths, _radius in _FINGERS:  # metacarpals, wrist to each finger base
        bones.append(Capsule((bx * 0.45, 0.07, 0.0), (bx * 0.95, by - 0.04, 0.0), 0.06 * bone_ratio))
    bones += [  # radius and ulna stubs
        Capsule((0.045, -0.12, 0.0), (0.05, 0.04, 0.0), 0.075 * bone_ratio),
        Capsule((-0.045, -0.12, 0.0), (-0.05, 0.04, 0.0), 0.07 * bone_ratio),
    ]
    # Scale so that the wrist's end to the highest fingertip is `length`, centred on y = 0.
    tip = max(float(np.asarray(c.b)[1]) + c.radius for chain in chains for c in chain)
    wrist = flesh[1]
    assert isinstance(wrist, Ellipsoid)
    bottom = wrist.centre[1] - wrist.radii[1]
    k = length / (tip - bottom)
    offset = (0.0, -k * (tip + bottom) / 2, 0.0)
    flesh = _scaled(flesh, k, offset)
    bones = _scaled(bones, k, offset)
    if side == "left":
        flesh = [_mirror_x(p) for p in flesh]
        bones = [_mirror_x(p) for p in bones]
    return flesh, bones


def _mirror_x(p: Part) -> Part:
    if isinstance(p, Capsule):
        return Capsule((-p.a[0], p.a[1], p.a[2]), (-p.b[0], p.b[1], p.b[2]), p.radius)
    return Ellipsoid((-p.centre[0], p.centre[1], p.centre[2]), p.radii)


def hand(
    length: float = 2.0, spread: float = 8.0, curl: float = 0.0, side: str = "right", detail: int = 24
) -> MeshData:
    """A hand centred on the origin, fingers +Y, palm facing +Z, `length` from wrist end to fingertips."""
    if length <= 0:
        raise SceneError(f"hand: length must be > 0, got {length}")
    return parts_mesh(hand_parts(length, spread, curl, side)[0], detail)


def hand_bones(
    length: float = 2.0,
    spread: float = 8.0,
    curl: float = 0.0,
    side: str = "right",
    detail: int = 24,
    bone_ratio: float = 0.35,
) -> MeshData:
    """The skeleton of hand(...) with the same arguments: thin capsules in every finger, palm and wrist."""
    if length <= 0:
        raise SceneError(f"hand_bones: length must be > 0, got {length}")
    return parts_mesh(hand_parts(length, spread, curl, side, bone_ratio)[1], detail)


# --- room and furniture ----------------------------------------------------------------------


def _box_at(size: Sequence[float], centre: Sequence[float]) -> MeshData:
    return box(size).transformed(translation(centre))


def room(size: Sequence[float] = (5.0, 3.0, 5.0), furniture: bool = False) -> MeshData:
    """The inside of a room: an inward-facing box (floor at y = 0, centred on x and z)."""
    w, h, d = (float(v) for v in size)
    parts = [box((w, h, d), inward=True).transformed(translation((0.0, h / 2, 0.0)))]
    if furniture:
        shelf_w = min(1.2, 0.4 * w)
        parts.append(
            shelf(shelf_w, min(1.8, 0.8 * h), 0.35).transformed(translation((-w / 4, 0.0, -d / 2 + 0.18)))
        )
        parts.append(
            table((min(1.4, 0.4 * w), 0.75, min(0.8, 0.3 * d))).transformed(translation((w / 4, 0.0, 0.0)))
        )
    return merge_meshes(parts)


def toolbox(size: Sequence[float] = (0.5, 0.25, 0.22)) -> MeshData:
    """A toolbox standing on y = 0: body, a slightly wider lid, a handle bar on two posts."""
    w, h, d = (float(v) for v in size)
    if min(w, h, d) <= 0:
        raise SceneError(f"toolbox: size must be > 0, got {size!r}")
    body_h = 0.8 * h
    lid_h = h - body_h
    post_h = 0.35 * h
    bar_r = 0.06 * min(h, d)
    parts = [
        _box_at((w, body_h, d), (0.0, body_h / 2, 0.0)),
        _box_at((w * 1.03, lid_h, d * 1.04), (0.0, body_h + lid_h / 2, 0.0)),
        _box_at((0.05 * w, post_h, 0.1 * d), (-0.3 * w, h + post_h / 2, 0.0)),
        _box_at((0.05 * w, post_h, 0.1 * d), (0.3 * w, h + post_h / 2, 0.0)),
        Capsule((-0.3 * w, h + post_h, 0.0), (0.3 * w, h + post_h, 0.0), bar_r).mesh(12, 3),
    ]
    return merge_meshes(parts)


def shelf(width: float = 1.2, height: float = 1.8, depth: float = 0.35, shelves: int = 4) -> MeshData:
    """Open bookshelf on y = 0, back panel at -Z: two sides, top, bottom, `shelves` boards in between."""
    if min(width, height, depth) <= 0 or shelves < 0:
        raise SceneError("shelf: width, height and depth must be > 0 and shelves >= 0")
    t = 0.03
    parts = [
        _box_at((t, height, depth), (-width / 2 + t / 2, height / 2, 0.0)),
        _box_at((t, height, depth), (width / 2 - t / 2, height / 2, 0.0)),
        _box_at((width, t / 2, depth), (0.0, height - t / 4, 0.0)),
        _box_at((width - 2 * t, t / 2, depth), (0.0, 0.05, 0.0)),
        _box_at((width - 2 * t, height - 0.02, t / 3), (0.0, height / 2, -depth / 2 + t / 6)),
    ]
    for k in range(1, shelves + 1):
        y = 0.05 + k * (height - 0.1) / (shelves + 1)
        parts.append(_box_at((width - 2 * t, t / 2, depth - t / 2), (0.0, y, t / 4)))
    return merge_meshes(parts)


def table(size: Sequence[float] = (1.4, 0.75, 0.8)) -> MeshData:
    """Table on y = 0: a top slab on four square legs."""
    w, h, d = (float(v) for v in size)
    if min(w, h, d) <= 0:
        raise SceneError(f"table: size must be > 0, got {size!r}")
    top = 0.04
    leg = 0.06
    parts = [_box_at((w, top, d), (0.0, h - top / 2, 0.0))]
    for sx in (-1, 1):
        for sz in (-1, 1):
            parts.append(
                _box_at((leg, h - top, leg), (sx * (w / 2 - leg), (h - top) / 2, sz * (d / 2 - leg)))
            )
    return merge_meshes(parts)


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
    return a, b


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
        r.integer("detail", 24, lo=6),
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
