"""Camera matrices against known values, the orbit controller, and cube face geometry (TECHNIQUES §0.1)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from fxlab.scene.camera import (
    CUBE_FACE_FORWARD_UP,
    OrbitCamera,
    cube_direction,
    cube_face_for_direction,
    cube_face_projection,
    cube_face_views,
    cube_faces_for_directions,
    cube_texel_directions,
    gl_bytes,
    gl_tuple,
    look_at,
    orthographic,
    perspective,
)
from fxlab.scene.mesh import SceneError


def apply(m: np.ndarray, p: list[float] | np.ndarray, w: float = 1.0) -> np.ndarray:
    return m @ np.append(np.asarray(p, dtype=np.float64), w)


def test_look_at_maps_eye_to_origin_and_target_down_minus_z() -> None:
    v = look_at([1.0, 2.0, 3.0], [1.0, 2.0, -2.0], [0.0, 1.0, 0.0])
    assert np.allclose(apply(v, [1, 2, 3]), [0, 0, 0, 1])
    assert np.allclose(apply(v, [1, 2, -2]), [0, 0, -5, 1])
    assert np.allclose(apply(v, [2, 2, 3]), [1, 0, 0, 1])  # +X stays right looking down -Z
    assert np.allclose(v[:3, :3] @ v[:3, :3].T, np.eye(3))
    with pytest.raises(SceneError, match="parallel"):
        look_at([0, 0, 0], [0, 1, 0], [0, 1, 0])
    with pytest.raises(SceneError, match="coincide"):
        look_at([1, 1, 1], [1, 1, 1])


def test_perspective_known_values() -> None:
    p = perspective(90.0, 2.0, 1.0, 3.0)
    expected = np.array([[0.5, 0, 0, 0], [0, 1, 0, 0], [0, 0, -2, -3], [0, 0, -1, 0]], dtype=np.float64)
    assert np.allclose(p, expected)
    near, far = apply(p, [0, 0, -1]), apply(p, [0, 0, -3])
    assert math.isclose(near[2] / near[3], -1.0) and math.isclose(far[2] / far[3], 1.0)
    f = 1 / math.tan(math.radians(22.5))
    assert math.isclose(perspective(45.0, 1.0, 0.1, 100.0)[1, 1], f)
    with pytest.raises(SceneError):
        perspective(45.0, 1.0, 0.0, 1.0)


def test_orthographic_known_values() -> None:
    o = orthographic(-2.0, 2.0, -1.0, 1.0, 0.5, 10.5)
    expected = np.array([[0.5, 0, 0, 0], [0, 1, 0, 0], [0, 0, -0.2, -1.1], [0, 0, 0, 1]], dtype=np.float64)
    assert np.allclose(o, expected)
    assert np.allclose(apply(o, [2, 1, -0.5]), [1, 1, -1, 1])
    assert np.allclose(apply(o, [-2, -1, -10.5]), [-1, -1, 1, 1])


def test_gl_bytes_are_column_major_float32() -> None:
    m = np.arange(16, dtype=np.float64).reshape(4, 4)
    raw = np.frombuffer(gl_bytes(m), dtype=np.float32)
    assert raw.size == 16
    assert np.array_equal(raw.reshape(4, 4).T, m)  # memory holds the columns one after another
    t = np.eye(4)
    t[:3, 3] = [7, 8, 9]
    assert np.array_equal(np.frombuffer(gl_bytes(t), np.float32)[12:15], [7, 8, 9])  # GL translation slot
    assert gl_tuple(t)[12:15] == (7.0, 8.0, 9.0)


# --- cube faces -----------------------------------------------------------------------------


@pytest.mark.parametrize("face", range(6))
def test_cube_face_view_forward_is_minus_z_and_selects_its_face(face: int) -> None:
    forward, up = (np.array(v, dtype=np.float64) for v in CUBE_FACE_FORWARD_UP[face])
    origin = np.array([0.5, -1.0, 2.0])
    v = cube_face_views(origin)[face]
    assert np.allclose(apply(v, forward, 0.0)[:3], [0, 0, -1])
    assert np.allclose(apply(v, up, 0.0)[:3], [0, 1, 0])
    assert np.allclose(apply(v, origin)[:3], 0)
    f, s, t = cube_face_for_direction(forward)
    assert (f, s, t) == (face, 0.5, 0.5)


def test_cube_face_table_matches_techniques() -> None:
    assert CUBE_FACE_FORWARD_UP == (
        ((1, 0, 0), (0, -1, 0)),
        ((-1, 0, 0), (0, -1, 0)),
        ((0, 1, 0), (0, 0, 1)),
        ((0, -1, 0), (0, 0, -1)),
        ((0, 0, 1), (0, -1, 0)),
        ((0, 0, -1), (0, -1, 0)),
    )


def test_rendered_face_position_equals_lookup_coordinates() -> None:
    """A direction drawn through face f's view + 90 degree projection lands at NDC (2s-1, 2t-1),
    where (s, t) is what the GL face-selection table gives: render and lookup agree."""
    rng = np.random.default_rng(3)
    d = rng.normal(size=(2000, 3))
    faces, s, t = cube_faces_for_directions(d)
    proj = cube_face_projection(0.05, 100.0)
    views = cube_face_views([0, 0, 0])
    for k in range(len(d)):
        clip = proj @ views[faces[k]] @ np.append(d[k], 1.0)
        ndc = clip[:3] / clip[3]
        assert clip[3] > 0
        assert abs(ndc[0] - (2 * s[k] - 1)) < 1e-9 and abs(ndc[1] - (2 * t[k] - 1)) < 1e-9


def test_face_selection_table_rows() -> None:
    # (direction, face, sc, tc) straight from the GL table, with |ma| = 2.
    cases = [
        ((2, 0.5, 1), 0, -1, -0.5),
        ((-2, 0.5, 1), 1, 1, -0.5),
        ((1, 2, 0.5), 2, 1, 0.5),
        ((1, -2, 0.5), 3, 1, -0.5),
        ((1, 0.5, 2), 4, 1, -0.5),
        ((1, 0.5, -2), 5, -1, -0.5),
    ]
    for d, face, sc, tc in cases:
        f, s, t = cube_face_for_direction(d)
        assert f == face
        assert math.isclose(s, (sc / 2 + 1) / 2) and math.isclose(t, (tc / 2 + 1) / 2)


def test_cube_direction_inverts_face_selection() -> None:
    rng = np.random.default_rng(5)
    for face in range(6):
        s, t = rng.uniform(0, 1, 50), rng.uniform(0, 1, 50)
        f2, s2, t2 = cube_faces_for_directions(cube_direction(face, s, t))
        assert np.all(f2 == face) and np.allclose(s2, s) and np.allclose(t2, t)


def test_cube_texel_directions_hit_their_own_texel_centres() -> None:
    n = 8
    dirs = cube_texel_directions(n)
    assert dirs.shape == (6, n, n, 3)
    assert np.allclose(np.linalg.norm(dirs, axis=-1), 1.0)
    f, s, t = cube_faces_for_directions(dirs)
    rows, cols = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    for face in range(6):
        assert np.all(f[face] == face)
        assert np.allclose(t[face] * n, rows + 0.5) and np.allclose(s[face] * n, cols + 0.5)


# --- orbit camera ---------------------------------------------------------------------------


def test_orbit_camera_eye_and_view() -> None:
    cam = OrbitCamera(distance=3.0, yaw=0.0, pitch=0.0)
    assert np.allclose(cam.eye(), [0, 0, 3])
    cam.yaw = 90.0
    assert np.allclose(cam.eye(), [3, 0, 0])
    cam = OrbitCamera(target=(1.0, 2.0, 3.0), distance=2.0, yaw=0.0, pitch=90.0)
    assert cam.pitch == 89.0
    assert np.allclose(cam.eye(), [1, 2 + 2 * math.sin(math.radians(89)), 3 + 2 * math.cos(math.radians(89))])
    v = OrbitCamera(target=(1.0, 0.0, 0.0), yaw=30.0, pitch=15.0, distance=4.0).view()
    assert np.allclose(apply(v, [1, 0, 0]), [0, 0, -4, 1])


def test_orbit_clamps_pitch_and_wraps_yaw() -> None:
    cam = OrbitCamera(yaw=0.0, pitch=0.0)
    cam.orbit(370.0, 200.0)
    assert cam.pitch == 89.0 and math.isclose(cam.yaw, 10.0)
    cam.orbit(0.0, -500.0)
    assert cam.pitch == -89.0
    assert np.isfinite(cam.view()).all()


def test_zoom_and_pan() -> None:
    cam = OrbitCamera(distance=4.0, yaw=20.0, pitch=10.0)
    cam.zoom(0.5)
    assert math.isclose(cam.distance, 2.0)
    before = cam.view().copy()
    cam.pan(0.3, -0.2)
    assert np.allclose(np.asarray(cam.target) @ before[0, :3], 0.3)
    assert np.allclose(np.asarray(cam.target) @ before[1, :3], -0.2)
    assert np.allclose(cam.view()[:3, :3], before[:3, :3])  # pan does not rotate
    ortho = OrbitCamera(type="orthographic", extent=(-1.0, 1.0, -2.0, 2.0))
    ortho.zoom(2.0)
    assert ortho.extent == (-2.0, 2.0, -4.0, 4.0)


def test_projection_types_and_aspect_fit() -> None:
    cam = OrbitCamera(fov=60.0, near=0.5, far=50.0)
    assert np.allclose(cam.projection(1.5), perspective(60.0, 1.5, 0.5, 50.0))
    ortho = OrbitCamera(type="orthographic", extent=(-1.0, 1.0, -1.0, 1.0), near=0.1, far=10.0)
    assert np.allclose(ortho.projection(1.0), orthographic(-1, 1, -1, 1, 0.1, 10))
    assert np.allclose(ortho.projection(2.0), orthographic(-2, 2, -1, 1, 0.1, 10))
    assert np.allclose(ortho.projection(0.5), orthographic(-1, 1, -2, 2, 0.1, 10))
    assert np.allclose(ortho.projection(2.0, fit_aspect=False), orthographic(-1, 1, -1, 1, 0.1, 10))


def test_from_spec_takes_objects_and_mappings() -> None:
    spec = SimpleNamespace(
        type="orthographic",
        fov=30,
        extent=[-2, 2, -1, 1],
        near=0.2,
        far=20,
        target=[0, 1, 0],
        distance=5,
        yaw=45,
        pitch=100,
        up=[0, 1, 0],
    )
    cam = OrbitCamera.from_spec(spec)
    assert cam.type == "orthographic" and cam.extent == (-2.0, 2.0, -1.0, 1.0) and cam.pitch == 89.0
    assert cam.target == (0.0, 1.0, 0.0) and cam.distance == 5.0
    partial = OrbitCamera.from_spec({"distance": 7})
    assert partial.distance == 7.0 and partial.fov == 45.0
    with pytest.raises(SceneError, match="perspective or orthographic"):
        OrbitCamera.from_spec({"type": "fisheye"})


def test_orbit_about_a_tilted_up_axis() -> None:
    cam = OrbitCamera(up=(0.0, 0.0, 1.0), distance=2.0, pitch=0.0, yaw=0.0)
    eye = cam.eye()
    assert abs(eye @ np.array([0, 0, 1.0])) < 1e-9  # on the horizon of the Z-up frame
    cam.orbit(0, 89)
    assert cam.eye()[2] > 1.99
    assert np.isfinite(cam.view()).all()


def test_a_saved_view_round_trips_and_keeps_the_rest_of_the_camera() -> None:
    cam = OrbitCamera(fov=30.0, near=0.5, target=(0.5, 1.0, 0.0), distance=4.0, yaw=10.0, pitch=5.0)
    cam.orbit(25.0, -8.0)
    cam.zoom(0.5)
    view = cam.view_state()
    assert view == {"yaw": 35.0, "pitch": -3.0, "distance": 2.0, "target": [0.5, 1.0, 0.0], "fov": 30.0}
    back = OrbitCamera(near=0.5).with_view(view)
    assert np.allclose(back.view(), cam.view()) and back.near == 0.5
    ortho = OrbitCamera(type="orthographic", extent=(-2.0, 2.0, -1.0, 1.0))
    assert ortho.view_state()["extent"] == [-2.0, 2.0, -1.0, 1.0] and "fov" not in ortho.view_state()
