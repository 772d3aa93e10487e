"""The designer's own mesh in an effect's mesh slot: loaded through trimesh, drawn, saved in a preset.

The test effect (tests/gl/data/meshslot) looks down -z through an orthographic camera, so the
silhouette of the tetrahedron written here is known exactly (tests/mesh_files.py).
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from fxlab.app.mesh_override import MeshOverrideError, with_meshes
from fxlab.app.opening import open_effect
from fxlab.presets.model import PresetError, dump_preset, load_preset
from fxlab.runtime.executor import RenderError
from fxlab.runtime.render import render_effect
from fxlab.scene.loaders import load_mesh
from tests.helpers import run_fxlab
from tests.mesh_files import UVS, silhouette, tetra_vertices, write_tetra_obj, write_tetra_ply

pytestmark = pytest.mark.gl

DATA = Path(__file__).parent / "data" / "meshslot"
N = 64


def _effect_copy(tmp_path: Path) -> Path:
    return Path(shutil.copytree(DATA, tmp_path / "meshslot"))


def _covered(image: np.ndarray) -> np.ndarray:
    return np.asarray(image[..., :3], dtype=np.int32).sum(-1) > 0


def test_an_obj_without_normals_gets_them_keeps_its_uvs_and_a_ply_loads_the_same(tmp_path: Path) -> None:
    obj = load_mesh(write_tetra_obj(tmp_path / "tetra.obj"))
    ply = load_mesh(write_tetra_ply(tmp_path / "tetra.ply"))
    for mesh in (obj, ply):
        np.testing.assert_allclose(np.unique(mesh.positions, axis=0), np.unique(tetra_vertices(), axis=0), atol=1e-6)
        np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-5)
        centre = mesh.positions.mean(axis=0)  # a convex solid: every made-up normal points away from its middle
        assert np.all(((mesh.positions - centre) * mesh.normals).sum(axis=1) > 0)
        np.testing.assert_allclose(np.linalg.norm(mesh.tangents[:, :3], axis=1), 1.0, atol=1e-5)
    seen = {tuple(np.round(p, 5)): tuple(np.round(uv, 5)) for p, uv in zip(obj.positions, obj.uvs, strict=True)}
    for p, uv in zip(tetra_vertices(), UVS, strict=True):
        assert seen[tuple(np.round(p.astype(np.float32), 5))] == pytest.approx(uv)


def test_a_mesh_file_in_the_slot_casts_its_silhouette(gl_ctx: Any, tmp_path: Path) -> None:
    opened = open_effect(DATA)
    own = _covered(render_effect(opened.effect, {}, (N, N), ctx=gl_ctx).image)
    effect = with_meshes(opened.effect, {"model": str(write_tetra_obj(tmp_path / "tetra.obj"))})
    image = render_effect(effect, {}, (N, N), ctx=gl_ctx).image
    want = silhouette(N, gl_rows=True)
    assert (_covered(image) != want).sum() <= N // 4  # at most a few edge pixels differ
    assert (own != want).sum() > 0.15 * N * N  # the effect's own sphere is something else
    assert effect.spec.meshes["model"].translate == opened.effect.spec.meshes["model"].translate
    with pytest.raises(MeshOverrideError, match="its mesh slots: model"):
        with_meshes(opened.effect, {"head": "tetra.obj"})
    with pytest.raises(MeshOverrideError, match="unsupported format '.stl'"):
        with_meshes(opened.effect, {"model": "tetra.stl"})


def test_the_preset_mesh_override_renders_the_same_from_the_cli(gl_ctx: Any, tmp_path: Path) -> None:
    folder = _effect_copy(tmp_path)
    write_tetra_obj(folder / "tetra.obj")
    preset = folder / "presets" / "mine.yaml"
    preset.parent.mkdir()
    preset.write_text("effect: meshslot\nversion: 1\nmeshes:\n  model: tetra.obj\nvalues: {}\n")
    opened = open_effect(folder, str(preset))
    loaded, _ = load_preset(preset, opened.effect.params, "meshslot")
    assert dict(loaded.meshes) == {"model": "tetra.obj"}
    assert "meshes:\n  model: tetra.obj\n" in dump_preset(loaded, opened.effect.params)  # a save keeps it
    image = render_effect(opened.effect, {}, (N, N), ctx=gl_ctx).image
    assert (_covered(image) != silhouette(N, gl_rows=True)).sum() <= N // 4
    out = tmp_path / "cli.png"
    res = run_fxlab("render", str(folder), "--preset", str(preset), "--size", f"{N}x{N}", "--out", str(out))
    assert res.returncode == 0, res.stderr
    png = np.asarray(Image.open(out).convert("RGBA"))
    assert np.array_equal(png, image[::-1])  # the PNG is top-down, the GL image bottom-up


def test_bad_mesh_overrides_are_refused_with_a_message(gl_ctx: Any, tmp_path: Path,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    folder = _effect_copy(tmp_path)
    write_tetra_obj(folder / "tetra.obj")
    (folder / "presets").mkdir()

    def preset(name: str, body: str) -> str:
        (folder / "presets" / f"{name}.yaml").write_text(f"effect: meshslot\nversion: 1\n{body}values: {{}}\n")
        return str(folder / "presets" / f"{name}.yaml")

    res = run_fxlab("render", str(folder), "--preset", preset("slot", "meshes:\n  head: tetra.obj\n"),
                    "--size", "16x16", "--out", str(tmp_path / "x.png"))
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr
    assert "mesh slot 'head' is not a mesh of meshslot; its mesh slots: model" in res.stderr
    assert not (tmp_path / "x.png").exists()
    with pytest.raises(PresetError, match="'meshes' must be a mapping of mesh slot to file"):
        open_effect(folder, preset("form", "meshes: [tetra.obj]\n"))
    with pytest.raises(PresetError, match="meshes.model must be a file path"):
        open_effect(folder, preset("empty", "meshes: {model: 3}\n"))
    missing = open_effect(folder, preset("missing", "meshes:\n  model: gone.obj\n")).effect
    with pytest.raises(RenderError, match="gone.obj does not exist"):
        render_effect(missing, {}, (16, 16), ctx=gl_ctx)
    monkeypatch.setenv("FXLAB_MAX_MESH_VERTICES", "3")  # the tetrahedron has 4
    big = open_effect(folder, preset("big", "meshes:\n  model: tetra.obj\n")).effect
    with pytest.raises(RenderError, match="over the limit of 3 .set FXLAB_MAX_MESH_VERTICES"):
        render_effect(big, {}, (16, 16), ctx=gl_ctx)


def test_the_session_swaps_meshes_with_a_preset_and_back(gl_ctx: Any, tmp_path: Path) -> None:
    from fxlab.app.session import Session

    folder = _effect_copy(tmp_path)
    write_tetra_obj(folder / "tetra.obj")
    (folder / "presets").mkdir()
    (folder / "presets" / "tetra.yaml").write_text("effect: meshslot\nversion: 1\nmeshes: {model: tetra.obj}\n"
                                                  "values: {}\n")
    session = Session(gl_ctx, folder, size=(N, N), watch=False)
    try:
        def covered() -> np.ndarray:
            session.render(force=True)
            assert session.renderer is not None and not session.broken
            return _covered(session.renderer.read("output"))

        want = silhouette(N, gl_rows=True)
        own = covered()
        assert (own != want).sum() > 0.15 * N * N
        assert session.switch_preset("tetra")
        assert (covered() != want).sum() <= N // 4 and session.mesh_overrides == {"model": "tetra.obj"}
        assert not session.set_mesh("head", "tetra.obj")  # no such slot: refused, logged, nothing changes
        assert "mesh slot 'head' is not a mesh" in session.log.entries[-1].text
        assert session.set_mesh("model", None)  # the effect's own mesh again
        assert np.array_equal(covered(), own)
        assert not session.set_mesh("model", "gone.obj")  # unreadable: the last good build stays
        assert session.mesh_overrides == {} and session.broken  # the error is shown over the last good image
        assert any("gone.obj does not exist" in str(e) for e in session.errors)
        assert session.renderer is not None and np.array_equal(_covered(session.renderer.read("output")), own)
    finally:
        session.close()
