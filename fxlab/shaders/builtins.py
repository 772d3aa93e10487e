"""Built-in uniforms: values the runtime feeds every frame, never shown as sliders.

This table is the single source for docs/builtins.md, the parameter builder (which skips
these names) and the runtime (which sets them when a program declares them).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Builtin:
    name: str
    type: str
    meaning: str
    array_size: int | None = None
    also: tuple[str, ...] = ()  # other types the runtime feeds it as (the first components)


BUILTINS: tuple[Builtin, ...] = (
    Builtin("u_time", "float", "seconds since the effect started (fixed by --time in headless renders)"),
    Builtin("u_timeDelta", "float", "seconds since the previous frame"),
    Builtin("u_frame", "int", "frame index, starting at 0 (fixed by --frame)"),
    Builtin("u_resolution", "vec2", "size in pixels of the target the pass draws into"),
    Builtin("u_outputResolution", "vec2", "size in pixels of the effect's output"),
    Builtin("u_texelSize", "vec2", "1 / u_resolution"),
    Builtin(
        "u_mouse", "vec4", "xy: pointer in output pixels, zw: position of the last press (ShaderToy style); "
        "a vec2 declaration (glslViewer) gets xy", also=("vec2",),
    ),
    Builtin("u_date", "vec4", "year, month (1-12), day (1-31), seconds since midnight, local time (ShaderToy iDate)"),
    Builtin("u_iteration", "int", "index of the current repetition of a pass with repeat: N"),
    Builtin("u_model", "mat4", "object to world transform of the mesh being drawn"),
    Builtin("u_view", "mat4", "world to view transform of the camera (or of the cube face)"),
    Builtin("u_projection", "mat4", "view to clip transform of the camera (or of the cube face)"),
    Builtin("u_modelView", "mat4", "u_view * u_model"),
    Builtin("u_modelViewProjection", "mat4", "u_projection * u_view * u_model"),
    Builtin("u_viewProjection", "mat4", "u_projection * u_view"),
    Builtin("u_normalMatrix", "mat3", "inverse transpose of the upper 3x3 of u_model (world-space normals)"),
    Builtin("u_modelInverse", "mat4", "inverse of u_model"),
    Builtin("u_viewInverse", "mat4", "inverse of u_view (camera to world)"),
    Builtin("u_projectionInverse", "mat4", "inverse of u_projection"),
    Builtin("u_cameraPosition", "vec3", "camera position in world space"),
    Builtin("u_cameraNear", "float", "near clip distance of the camera"),
    Builtin("u_cameraFar", "float", "far clip distance of the camera"),
    Builtin("u_face", "int", "cube face being drawn (0..5: +X, -X, +Y, -Y, +Z, -Z) in a cube pass, else 0"),
    Builtin("u_faceView", "mat4", "world to view transform of the cube face being drawn"),
    Builtin("u_faceProjection", "mat4", "90 degree projection of the cube faces"),
    Builtin("u_faceViews", "mat4", "world to view transforms of all six cube faces", 6),
    Builtin("u_layer", "int", "array layer or 3d slice being drawn in a layered pass"),
    Builtin("u_meshIndex", "int", "position of the mesh being drawn in the pass's draw.meshes list (0, 1, ...)"),
)

BUILTIN_NAMES: frozenset[str] = frozenset(b.name for b in BUILTINS)


def is_builtin(name: str) -> bool:
    return name in BUILTIN_NAMES
