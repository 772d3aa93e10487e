"""The designer's own HDRI as an environment cube: read, prefiltered, uploaded as mip levels, drawn.

tests/gl/data/envprobe looks its cube up at the centre of every texel of one mip level, so the
uploaded chain is compared texel by texel with fxlab.scene.hdri's numpy chain. The suit test
puts a bright spot in the direction of one background pixel (turned by the override's rotation)
and finds it there, through a preset rendered by `fxlab render --preset`.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import OpenEXR
import pytest

from fxlab.app.env_override import EnvOverride, EnvOverrideError, with_environments
from fxlab.app.opening import open_effect
from fxlab.runtime.render import render_effect
from fxlab.scene.camera import OrbitCamera, cube_texel_directions
from fxlab.scene.equirect import direction_to_equirect, equirect_to_direction, rotate_y
from fxlab.scene.hdri import environment_chain
from tests.helpers import run_fxlab

pytestmark = pytest.mark.gl

DATA = Path(__file__).parent / "data" / "envprobe"


def _write_exr(path: Path, image: np.ndarray) -> Path:
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    with OpenEXR.File(header, {"RGB": np.ascontiguousarray(image, dtype=np.float32)}) as f:
        f.write(str(path))
    return path


def _sky_with_spot(direction: np.ndarray, w: int = 256, radius_deg: float = 3.0) -> np.ndarray:
    """An equirect [h][w][3] (row 0 up): a dim blue gradient and a bright round spot around `direction`."""
    h = w // 2
    u, v = np.meshgrid((np.arange(w) + 0.5) / w, (np.arange(h) + 0.5) / h)
    d = equirect_to_direction(u, v)
    sky = np.stack([0.02 + 0.0 * v, 0.03 + 0.05 * (1 - v), 0.05 + 0.1 * (1 - v)], axis=-1)
    cos = d @ (direction / np.linalg.norm(direction))
    spot = cos > math.cos(math.radians(radius_deg))
    sky[spot] = [40.0, 30.0, 20.0]
    return sky


def _probe_dirs(level: int, size: int = 32) -> np.ndarray:
    """[32][192][4] texel-centre directions of one mip level, in GL order (row 0 = t = 0)."""
    n = size >> level
    out = np.zeros((size, 6 * size, 4), np.float32)
    dirs = cube_texel_directions(n)
    for face in range(6):
        out[:n, face * n:(face + 1) * n, :3] = dirs[face]
    return out


def test_the_prefiltered_chain_is_uploaded_as_the_cubes_mip_levels(gl_ctx: Any, tmp_path: Path) -> None:
    root = Path(shutil.copytree(DATA, tmp_path / "envprobe"))
    sky = _write_exr(root / "sky.exr", _sky_with_spot(np.array([1.0, 0.3, -0.2]), w=128, radius_deg=8.0))
    chain = environment_chain(sky, 32)
    np.save(root / "dirs.npy", _probe_dirs(0))
    effect = open_effect(root).effect
    for level in (0, 1, 3):
        np.save(root / "dirs.npy", _probe_dirs(level))
        image = render_effect(effect, {"level": float(level)}, (192, 32), ctx=gl_ctx).image
        n = 32 >> level
        got = np.concatenate([image[:n, f * n:(f + 1) * n, :3] for f in range(6)])
        want = np.concatenate(list(chain[level][..., :3]))
        np.testing.assert_allclose(got, want, rtol=4e-3, atol=1e-4)  # float16 texels
        if level == 3:  # a built (box) mip would not be the lobe: the spot is spread wider than 2x2 boxes
            box = chain[0][..., :3].reshape(6, n, 8, n, 8, 3).mean(axis=(2, 4))
            assert np.abs(np.concatenate(list(box)) - want).max() > 0.05 * want.max()


def _background_direction(camera: OrbitCamera, px: float, py: float, size: int) -> np.ndarray:
    """World direction through pixel centre (px, py) (GL order) of a square view, as background.frag computes it."""
    inv = np.linalg.inv(camera.projection(1.0) @ camera.view())
    ndc = np.array([(px + 0.5) / size * 2 - 1, (py + 0.5) / size * 2 - 1, 1.0, 1.0])
    far = inv @ ndc
    d = far[:3] / far[3] - camera.eye()
    return np.asarray(d / np.linalg.norm(d))


def test_a_preset_hdri_shows_in_the_suits_background_where_it_points(tmp_path: Path) -> None:
    size = 96
    effect = open_effect("suit").effect
    camera = OrbitCamera.from_spec(effect.spec.camera)
    px, py = 76, 70  # upper right: background, clear of the figure, the ball and the ring
    want = _background_direction(camera, px, py, size)
    # the file holds the spot a quarter turn back, so only the preset's rotation brings it to `want`
    _write_exr(tmp_path / "spot.exr", _sky_with_spot(rotate_y(want, -90.0)))
    preset = tmp_path / "spot.yaml"
    preset.write_text("effect: suit\nvalues: {backgroundBlur: 0.0, backgroundLevel: 1.0}\n"
                      f"environments:\n  env: {{file: {tmp_path / 'spot.exr'}, rotation: 90, size: 64}}\n")
    raw = tmp_path / "bg.npy"
    done = run_fxlab("render", "suit", "--preset", str(preset), "--size", f"{size}x{size}", "--pass", "background",
                     "--raw", str(raw))
    assert done.returncode == 0, done.stderr
    image = np.load(raw)[..., :3].sum(-1)
    lit = image > 0.5 * image.max()  # the filmic curve flattens the spot's core: take the middle of it
    ys, xs = np.nonzero(lit)
    assert abs(xs.mean() - px) <= 1.5 and abs(ys.mean() - py) <= 1.5, (xs.mean(), ys.mean())
    assert lit.sum() < 0.1 * lit.size and image.max() > 4 * np.median(image)  # a spot, not a general brightening


@pytest.mark.parametrize("env, message", [
    ("env={missing}", "no such file"),
    ("env={text}", "cannot read it as an image"),
    ("sky={hdr}", "'sky' is not a resource of suit; its environment cubes: env"),
    ("depth={hdr}", "'depth' is not an environment cube of suit"),
    ("env={png}", "unsupported format '.png'"),
])
def test_bad_environment_files_and_resources_exit_2_with_a_message(tmp_path: Path, env: str, message: str) -> None:
    (tmp_path / "text.hdr").write_text("not an image\n")
    (tmp_path / "picture.png").write_bytes(b"\x89PNG\r\n")
    hdr = _write_exr(tmp_path / "sky.exr", _sky_with_spot(np.array([0.0, 1.0, 0.0]), w=32))
    arg = env.format(missing=tmp_path / "none.hdr", text=tmp_path / "text.hdr", hdr=hdr, png=tmp_path / "picture.png")
    out = tmp_path / "out.png"
    done = run_fxlab("render", "suit", "--size", "32x32", "--env", arg, "--out", str(out))
    assert done.returncode == 2, done.stderr
    assert message in done.stderr and "Traceback" not in done.stderr
    assert not out.exists()


def test_a_preset_naming_a_non_cube_is_refused_and_overrides_keep_the_cube_size(tmp_path: Path) -> None:
    effect = open_effect("suit").effect
    with pytest.raises(EnvOverrideError, match="not an environment cube"):
        with_environments(effect, {"colorMap": EnvOverride("sky.hdr")})
    env = with_environments(effect, {"env": EnvOverride("/x/sky.hdr", rotation=30)}).spec.resources["env"]
    assert env.generator == "equirect" and env.mipmaps and env.format == "rgba16f"
    assert dict(env.args) == {"file": "/x/sky.hdr", "size": 128, "rotation": 30.0, "intensity": 1.0}
    preset = tmp_path / "bad.yaml"
    preset.write_text("effect: suit\nenvironments: {colorMap: sky.hdr}\n")
    done = run_fxlab("render", "suit", "--preset", str(preset), "--size", "32x32", "--out", str(tmp_path / "o.png"))
    assert done.returncode == 2 and "not an environment cube" in done.stderr and "Traceback" not in done.stderr


def test_the_equirect_convention_used_here_matches_the_converter() -> None:
    d = np.array([[1.0, 0.0, 0.0]])
    u, v = direction_to_equirect(d)
    assert u[0] == pytest.approx(0.75) and v[0] == pytest.approx(0.5)


def test_the_session_swaps_hdris_with_a_preset_keeps_them_on_reload_and_saves_them(gl_ctx: Any,
                                                                                 tmp_path: Path) -> None:
    from fxlab.app.session import Session

    root = Path(shutil.copytree(DATA, tmp_path / "envprobe"))
    _write_exr(root / "sky.exr", _sky_with_spot(np.array([1.0, 0.0, 0.0]), w=64, radius_deg=10.0))
    _write_exr(root / "other.exr", _sky_with_spot(np.array([-1.0, 0.0, 0.0]), w=64, radius_deg=10.0))
    np.save(root / "dirs.npy", _probe_dirs(0))
    (root / "presets").mkdir()
    (root / "presets" / "other.yaml").write_text("effect: envprobe\nversion: 1\nvalues: {}\n"
                                                 "environments: {env: {file: other.exr, size: 32}}\n")
    session = Session(gl_ctx, root, size=(192, 32), watch=False)
    try:
        def brightest_face() -> int:
            session.render(force=True)
            assert session.renderer is not None and not session.broken
            img = session.renderer.read("output")[..., :3].sum(-1)
            return int(np.unravel_index(int(img.argmax()), img.shape)[1]) // 32

        assert brightest_face() == 0  # +X: the effect's own sky.exr
        assert session.switch_preset("other")
        assert brightest_face() == 1 and session.env_overrides == {"env": EnvOverride("other.exr", size=32)}
        assert session.reload_effect(["effect.yaml changed"])  # a live reload keeps the preset's HDRI
        assert brightest_face() == 1
        assert session.set_environment("env", EnvOverride("other.exr", rotation=180.0, size=32))
        assert brightest_face() == 0  # turned half round: back at +X
        saved = session.save_preset("turned")
        assert saved is not None and "rotation: 180" in Path(saved).read_text()
        assert not session.set_environment("output", EnvOverride("other.exr"))  # no cube: refused and logged
        assert "not an environment cube" in session.log.entries[-1].text
        assert not session.set_environment("env", EnvOverride("gone.exr"))  # unreadable: the last good build stays
        assert session.env_overrides["env"].rotation == 180.0 and session.broken  # shown over the last good image
        assert any("gone.exr: no such file" in str(e) for e in session.errors)
        assert session.set_environment("env", None)
        assert brightest_face() == 0 and session.env_overrides == {}
    finally:
        session.close()
