"""Per-frame inputs and the built-in uniform values derived from them."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fxlab.scene.camera import OrbitCamera, cube_face_projection, cube_face_views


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


@dataclass
class DrawContext:
    """Built-in values for one draw: camera, target and object."""

    output_size: tuple[int, int]
    target_size: tuple[int, int]
    view: np.ndarray
    projection: np.ndarray
    camera_position: np.ndarray
    near: float
    far: float
    model: np.ndarray = field(default_factory=lambda: np.eye(4))
    face: int = 0
    face_views: np.ndarray | None = None
    layer: int = 0
    iteration: int = 0

    def values(self, inputs: FrameInputs) -> dict[str, Any]:
        m, v, p = self.model, self.view, self.projection
        vp = p @ v
        normal = np.linalg.inv(m[:3, :3]).T
        w, h = self.target_size
        out: dict[str, Any] = {
            "u_time": float(inputs.time),
            "u_timeDelta": float(inputs.time_delta),
            "u_frame": int(inputs.frame),
            "u_resolution": (float(w), float(h)),
            "u_outputResolution": (float(self.output_size[0]), float(self.output_size[1])),
            "u_texelSize": (1.0 / max(w, 1), 1.0 / max(h, 1)),
            "u_mouse": tuple(float(x) for x in inputs.mouse),
            "u_iteration": int(self.iteration),
            "u_model": m,
            "u_view": v,
            "u_projection": p,
            "u_modelView": v @ m,
            "u_modelViewProjection": vp @ m,
            "u_viewProjection": vp,
            "u_normalMatrix": normal,
            "u_modelInverse": np.linalg.inv(m),
            "u_viewInverse": np.linalg.inv(v),
            "u_projectionInverse": np.linalg.inv(p),
            "u_cameraPosition": tuple(float(x) for x in self.camera_position),
            "u_cameraNear": float(self.near),
            "u_cameraFar": float(self.far),
            "u_face": int(self.face),
            "u_layer": int(self.layer),
        }
        if self.face_views is not None:
            out["u_faceView"] = self.face_views[self.face]
            out["u_faceViews"] = self.face_views
            out["u_faceProjection"] = p
        return out


def camera_context(camera: OrbitCamera, output: tuple[int, int], target: tuple[int, int]) -> DrawContext:
    aspect = target[0] / max(target[1], 1)
    return DrawContext(
        output_size=output,
        target_size=target,
        view=camera.view(),
        projection=camera.projection(aspect),
        camera_position=np.asarray(camera.eye(), dtype=np.float64),
        near=camera.near,
        far=camera.far,
    )


def cube_context(
    origin: np.ndarray, near: float, far: float, output: tuple[int, int], target: tuple[int, int]
) -> DrawContext:
    views = np.stack(cube_face_views(origin))
    return DrawContext(
        output_size=output,
        target_size=target,
        view=views[0],
        projection=cube_face_projection(near, far),
        camera_position=np.asarray(origin, dtype=np.float64),
        near=near,
        far=far,
        face_views=views,
    )
