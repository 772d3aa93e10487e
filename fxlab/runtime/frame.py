"""Per-frame inputs and the built-in uniform values derived from them (docs/builtins.md).

Built-ins are computed only when a program declares them: the executor asks for the active
names of each pass, so a pass that uses `u_time` alone never pays for matrix inverses.
Matrices are float64 numpy arrays in math convention; fxlab.gl transposes them on upload.
"""

from __future__ import annotations

import copy
import datetime
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fxlab.scene.camera import OrbitCamera, cube_face_projection, cube_face_views
from fxlab.shaders.builtins import BUILTIN_NAMES


@dataclass
class FrameInputs:
    """What changes from frame to frame outside the parameters.

    Headless renders fix time and frame (golden images must not depend on the clock).
    """

    time: float = 0.0
    time_delta: float = 1.0 / 60.0
    frame: int = 0
    mouse: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    camera: OrbitCamera | None = None


def _eye() -> np.ndarray:
    return np.eye(4)


@dataclass
class DrawContext:
    """Built-in values for one draw: camera (or cube face), target and object."""

    output_size: tuple[int, int]
    target_size: tuple[int, int]
    view: np.ndarray
    projection: np.ndarray
    camera_position: np.ndarray
    near: float
    far: float
    model: np.ndarray = field(default_factory=_eye)
    face: int = 0
    face_views: np.ndarray | None = None  # [6][4][4] in a cube pass
    layer: int = 0
    iteration: int = 0
    mesh_index: int = 0  # position of the mesh being drawn in the pass's draw.meshes
    # Matrices derived from view and projection (and model), computed once: shallow copies of a
    # cached context share this, so a camera that does not move costs no numpy work per frame.
    memo: dict[Any, Any] = field(default_factory=dict, repr=False)

    def values(self, inputs: FrameInputs, names: Iterable[str] | None = None) -> dict[str, Any]:
        """Values of the requested built-ins (all of them when `names` is None)."""
        out: dict[str, Any] = {}
        for n in BUILTIN_NAMES if names is None else names:
            get = _GETTERS.get(n)
            if get is None:
                continue
            if n in _CAMERA_MATRICES:
                key: Any = n
            elif n in _MODEL_MATRICES:
                key = (n, self.model.tobytes())
            else:
                out[n] = get(self, inputs)
                continue
            value = self.memo.get(key)
            if value is None:
                value = self.memo[key] = frozen(get(self, inputs))
            out[n] = value
        return out

    def for_face(self, face: int) -> DrawContext:
        """The same context looking through cube face `face` (u_view becomes the face's view)."""
        assert self.face_views is not None
        cached: DrawContext | None = self.memo.get(("face", face))
        if cached is None:  # kept in the memo, so that its own memo lives as long as the cube's
            cached = DrawContext(self.output_size, self.target_size, self.face_views[face], self.projection,
                                 self.camera_position, self.near, self.far, face=face, face_views=self.face_views)
            self.memo[("face", face)] = cached
        dc = copy.copy(cached)
        dc.model, dc.layer, dc.iteration, dc.mesh_index = self.model, self.layer, self.iteration, self.mesh_index
        return dc


def _face_views(d: DrawContext) -> np.ndarray:
    return d.face_views if d.face_views is not None else np.stack([d.view] * 6)


def _date() -> tuple[float, float, float, float]:
    """Local date as ShaderToy's iDate: year, month, day, seconds since midnight."""
    now = datetime.datetime.now()
    midnight = now.replace(hour=0, minute=0, second=0, microsecond=0)
    return (float(now.year), float(now.month), float(now.day), (now - midnight).total_seconds())


_Getter = Callable[[DrawContext, FrameInputs], Any]
_GETTERS: dict[str, _Getter] = {
    "u_time": lambda d, i: float(i.time),
    "u_timeDelta": lambda d, i: float(i.time_delta),
    "u_frame": lambda d, i: int(i.frame),
    "u_resolution": lambda d, i: (float(d.target_size[0]), float(d.target_size[1])),
    "u_outputResolution": lambda d, i: (float(d.output_size[0]), float(d.output_size[1])),
    "u_texelSize": lambda d, i: (1.0 / max(d.target_size[0], 1), 1.0 / max(d.target_size[1], 1)),
    "u_mouse": lambda d, i: tuple(float(x) for x in i.mouse),
    "u_date": lambda d, i: _date(),
    "u_iteration": lambda d, i: int(d.iteration),
    "u_model": lambda d, i: d.model,
    "u_view": lambda d, i: d.view,
    "u_projection": lambda d, i: d.projection,
    "u_modelView": lambda d, i: d.view @ d.model,
    "u_modelViewProjection": lambda d, i: d.projection @ d.view @ d.model,
    "u_viewProjection": lambda d, i: d.projection @ d.view,
    "u_normalMatrix": lambda d, i: np.linalg.inv(d.model[:3, :3]).T,
    "u_modelInverse": lambda d, i: np.linalg.inv(d.model),
    "u_viewInverse": lambda d, i: np.linalg.inv(d.view),
    "u_projectionInverse": lambda d, i: np.linalg.inv(d.projection),
    "u_cameraPosition": lambda d, i: tuple(float(x) for x in d.camera_position),
    "u_cameraNear": lambda d, i: float(d.near),
    "u_cameraFar": lambda d, i: float(d.far),
    "u_face": lambda d, i: int(d.face),
    "u_faceView": lambda d, i: _face_views(d)[d.face],
    "u_faceViews": lambda d, i: _face_views(d),
    "u_faceProjection": lambda d, i: d.projection,
    "u_layer": lambda d, i: int(d.layer),
    "u_meshIndex": lambda d, i: int(d.mesh_index),
}
_CAMERA_MATRICES = frozenset(("u_view", "u_projection", "u_viewProjection", "u_viewInverse", "u_projectionInverse",
                              "u_faceView", "u_faceViews", "u_faceProjection"))  # fmt: skip
_MODEL_MATRICES = frozenset(("u_model", "u_modelView", "u_modelViewProjection", "u_normalMatrix", "u_modelInverse"))
# Built-ins that change with the mesh being drawn; the others are set once per pass draw.
MODEL_BUILTINS = frozenset(("u_model", "u_modelView", "u_modelViewProjection", "u_normalMatrix",
                            "u_modelInverse", "u_meshIndex"))  # fmt: skip
# Built-ins that change from one cube face to the next.
FACE_BUILTINS = frozenset(("u_face", "u_faceView", "u_view", "u_modelView", "u_modelViewProjection",
                           "u_viewProjection", "u_viewInverse"))  # fmt: skip


def frozen(m: np.ndarray) -> np.ndarray:
    """A read-only float64 copy: the executor reuses these across frames, and a uniform that is
    handed the same read-only array again is not re-uploaded."""
    out = np.array(m, dtype=np.float64)
    out.setflags(write=False)
    return out


def camera_context(camera: OrbitCamera, output: tuple[int, int], target: tuple[int, int]) -> DrawContext:
    """The effect camera seen through a target of the given size (its aspect ratio)."""
    aspect = target[0] / max(target[1], 1)
    return DrawContext(
        output_size=output,
        target_size=target,
        view=frozen(camera.view()),
        projection=frozen(camera.projection(aspect)),
        camera_position=np.asarray(camera.eye(), dtype=np.float64),
        near=camera.near,
        far=camera.far,
    )


def cube_context(
    origin: np.ndarray, near: float, far: float, output: tuple[int, int], target: tuple[int, int]
) -> DrawContext:
    """The six 90-degree face cameras of a cube pass, looking out from `origin` (face 0 selected)."""
    views = frozen(np.stack(cube_face_views(origin)))
    return DrawContext(
        output_size=output,
        target_size=target,
        view=views[0],
        projection=frozen(cube_face_projection(near, far)),
        camera_position=np.asarray(origin, dtype=np.float64),
        near=near,
        far=far,
        face_views=views,
    )
