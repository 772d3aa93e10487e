"""Composite figures built from analytic parts: the character, the hand and its bones.

Split out of fxlab.scene.primitives because these carry their own geometry (capsule and
ellipsoid parts with inside tests, used as the oracle for inner meshes), not just meshes.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TypeAlias

import numpy as np
from numpy.typing import NDArray

from fxlab.scene.mesh import MeshData, SceneError, merge_meshes
from fxlab.scene.shapes import F64, Vec3, _check_segments, capsule, sphere
from fxlab.scene.transforms import rotation_axis_angle, rotation_between, scaling, translation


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
