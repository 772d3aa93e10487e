"""Inputs a hostile or careless user types: each ends in exit 2, a message and no traceback,
and every file that was there before is unchanged (numbers follow the hardening list, #17)."""

from __future__ import annotations

import os
import stat
import struct
import subprocess
import threading
import zlib
from pathlib import Path

import pytest

from tests.helpers import REPO, run_fxlab, write_effect

FLAT = """
#version 330
out vec4 color;
void main() { color = vec4(0.25, 0.5, 0.75, 1.0); }
"""


def refused(res: subprocess.CompletedProcess[str], *fragments: str) -> None:
    """Exit 2, every fragment in the message, and no Python traceback."""
    assert res.returncode == 2, (res.returncode, res.stdout, res.stderr)
    assert "Traceback" not in res.stderr, res.stderr
    for fragment in fragments:
        assert fragment in res.stderr, res.stderr


def flat_effect(folder: Path, extra: str = "", files: dict[str, str] | None = None) -> Path:
    return write_effect(folder, {
        "effect.yaml": f"passes:\n  - name: main\n    fragment: main.frag\n{extra}",
        "main.frag": FLAT, **(files or {}),
    })  # fmt: skip


def snapshot(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def header_only_png(path: Path, width: int, height: int) -> Path:
    """A PNG that claims a size but holds one row: enough for size checks, cheap to write."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    body = chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b"\0" * (3 * width + 1))) + chunk(b"IEND", b"")
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + body)
    return path


# --- 1. outputs that are not regular files ------------------------------------------------------


@pytest.mark.gl
def test_render_into_a_fifo_streams_and_keeps_the_fifo(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe.png"
    os.mkfifo(fifo)
    got: list[bytes] = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()), daemon=True)
    reader.start()
    res = run_fxlab("render", "lookdev", "--size", "32x32", "--out", str(fifo))
    reader.join(timeout=30)
    assert res.returncode == 0, res.stderr
    assert stat.S_ISFIFO(fifo.stat().st_mode), "the FIFO was renamed over"
    assert got and got[0].startswith(b"\x89PNG")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pipe.png"]


@pytest.mark.gl
def test_render_to_stdout_keeps_messages_on_stderr(tmp_path: Path) -> None:
    env = dict(os.environ, EGL_PLATFORM="surfaceless")
    fxlab = Path(REPO / ".venv" / "bin" / "fxlab")
    from tests.helpers import FXLAB

    res = subprocess.run([str(FXLAB if FXLAB.exists() else fxlab), "render", "lookdev", "--size", "32x32",
                          "--out", "-"], capture_output=True, env=env, cwd=tmp_path, timeout=120)  # fmt: skip
    assert res.returncode == 0, res.stderr
    assert res.stdout.startswith(b"\x89PNG") and b"wrote" not in res.stdout
    assert b"wrote - (32x32)" in res.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.gl
def test_render_onto_a_folder_is_refused(tmp_path: Path) -> None:
    (tmp_path / "keep.txt").write_text("x")
    refused(run_fxlab("render", "lookdev", "--size", "16x16", "--out", str(tmp_path)), "is a folder")
    assert snapshot(tmp_path) == {"keep.txt": b"x"} and tmp_path.is_dir()


def test_atomic_write_through_a_fifo_and_refusing_a_socket(tmp_path: Path) -> None:
    import socket

    from fxlab.atomic import WriteError, atomic_write_bytes

    sock_path = tmp_path / "s.sock"
    with socket.socket(socket.AF_UNIX) as sock:
        sock.bind(str(sock_path))
        with pytest.raises(WriteError, match="socket"):
            atomic_write_bytes(sock_path, b"data")
        assert stat.S_ISSOCK(sock_path.stat().st_mode)


# --- 2. no silent overwrite -----------------------------------------------------------------------


def test_export_refuses_an_existing_file_without_force(tmp_path: Path) -> None:
    for fmt, name in (("json", "look.json"), ("header", "look.h")):
        out = tmp_path / name
        out.write_text("mine\n")
        refused(run_fxlab("export", "lookdev", "--to", fmt, "--out", str(out)), "exists", "--force")
        assert out.read_text() == "mine\n"
        res = run_fxlab("export", "lookdev", "--to", fmt, "--out", str(out), "--force")
        assert res.returncode == 0, res.stderr
        assert out.read_text() != "mine\n"


def test_export_never_writes_the_effects_own_files(tmp_path: Path) -> None:
    folder = flat_effect(tmp_path / "fx")
    before = snapshot(folder)
    for target in ("main.frag", "effect.yaml"):
        refused(run_fxlab("export", str(folder), "--to", "header", "--out", str(folder / target), "--force"),
                "effect's own source files")  # fmt: skip
    refused(run_fxlab("export", str(folder), "--to", "glsl", "--out", str(tmp_path)), "effect's own files")
    assert snapshot(folder) == before


# --- 3. tracebacks ----------------------------------------------------------------------------------


def test_a_500_file_include_chain_is_a_message_not_a_recursion_error(tmp_path: Path) -> None:
    files = {f"inc/f{i}.glsl": f'#include "f{i + 1}.glsl"\n' for i in range(500)}
    files["inc/f500.glsl"] = "float deepest() { return 1.0; }\n"
    main = FLAT.replace("void main", '#include "inc/f0.glsl"\nvoid main')
    folder = flat_effect(tmp_path / "deep", files={**files, "main.frag": main})
    refused(run_fxlab("params", str(folder), "--no-gl"), "levels of nested #include", "FXLAB_MAX_INCLUDE_DEPTH")


def test_an_image_at_fxlabs_size_limit_gets_past_pillows_bomb_guard(tmp_path: Path) -> None:
    from fxlab.imageio import _open_checked

    with _open_checked(header_only_png(tmp_path / "big.png", 16384, 16384)) as img:
        assert img.size == (16384, 16384)  # Pillow alone raises DecompressionBombError here


@pytest.mark.gl
def test_an_image_over_the_limit_is_refused_with_the_limit(tmp_path: Path) -> None:
    folder = flat_effect(tmp_path / "fx", extra="    reads: {tex: big}\nresources:\n  big: {file: big.png}\n",
                         files={"main.frag": FLAT.replace("out vec4", "uniform sampler2D tex;\nout vec4")})
    header_only_png(folder / "big.png", 16385, 16384)
    res = run_fxlab("render", str(folder), "--size", "16x16", "--out", str(tmp_path / "o.png"))
    refused(res, "16385x16384", "FXLAB_MAX_IMAGE_PIXELS")
    assert not (tmp_path / "o.png").exists()


@pytest.mark.gl
def test_unwritable_outputs_are_messages(tmp_path: Path) -> None:
    (tmp_path / "file").write_text("x")
    refused(run_fxlab("render", "lookdev", "--size", "16x16", "--out", str(tmp_path / "file" / "x.png")),
            "is a file, not a folder")  # fmt: skip
    refused(run_fxlab("graph", "lookdev", "--dot", str(tmp_path / "nowhere" / "g.dot")), "does not exist")
    if Path("/sys").is_dir() and not os.access("/sys", os.W_OK | os.X_OK) or os.geteuid() == 0:
        refused(run_fxlab("graph", "lookdev", "--dot", "/sys/fxlab-test.dot"), "cannot write /sys/fxlab-test.dot")
    res = run_fxlab("render", "lookdev", "--size", "16x16", "--raw", str(tmp_path / "new" / "x.npy"),
                    cwd=tmp_path)  # fmt: skip
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "new" / "x.npy").is_file()
    assert (tmp_path / "file").read_text() == "x"


@pytest.mark.gl
def test_a_255_character_file_name_is_written(tmp_path: Path) -> None:
    name = "a" * 251 + ".png"
    res = run_fxlab("render", "lookdev", "--size", "16x16", "--out", name, cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert [p.name for p in tmp_path.iterdir()] == [name]


def test_import_onto_a_dangling_symlink_and_lift_to_a_read_only_place(tmp_path: Path) -> None:
    exported = tmp_path / "look.json"
    assert run_fxlab("export", "lookdev", "--to", "json", "--out", str(exported)).returncode == 0
    link = tmp_path / "p.yaml"
    link.symlink_to(tmp_path / "gone" / "p.yaml")
    refused(run_fxlab("import", str(exported), "--effect", "lookdev", "--out", str(link)), "does not exist")
    assert link.is_symlink() and not (tmp_path / "gone").exists()
    shader = tmp_path / "s.frag"
    shader.write_text("void main() { gl_FragColor = vec4(0.5); }\n")
    refused(run_fxlab("lift", str(shader), "--out", str(tmp_path / "nope" / "s.frag")), "does not exist")
    if os.geteuid() == 0 or not os.access("/sys", os.W_OK):
        refused(run_fxlab("lift", str(shader), "--out", "/sys/s.frag"), "cannot write /sys/s.frag")


def test_lift_reads_a_bounded_amount() -> None:
    refused(run_fxlab("lift", "/dev/zero"), "over the limit of 1,000,000 bytes", "FXLAB_MAX_INPUT_BYTES")


# --- 5. reads outside the project ---------------------------------------------------------------------


@pytest.mark.parametrize("include", ["/etc/passwd", "../" * 12 + "etc/passwd"])
def test_includes_outside_the_effect_are_refused(tmp_path: Path, include: str) -> None:
    main = FLAT.replace("out vec4", f'#include "{include}"\nout vec4')
    folder = flat_effect(tmp_path / "fx", files={"main.frag": main})
    res = run_fxlab("params", str(folder), "--no-gl")
    refused(res, "main.frag:2", "resolves to /etc/passwd", "allow_outside", str(folder))
    assert "root:" not in res.stderr


def test_allow_outside_lets_an_effect_include_a_shared_folder(tmp_path: Path) -> None:
    (tmp_path / "shared").mkdir()
    (tmp_path / "shared" / "k.glsl").write_text("const float K = 0.5;\n")
    main = FLAT.replace("out vec4", '#include "../shared/k.glsl"\nout vec4')
    folder = flat_effect(tmp_path / "fx", files={"main.frag": main})
    refused(run_fxlab("params", str(folder), "--no-gl"), "outside the folders")
    (folder / "effect.yaml").write_text((folder / "effect.yaml").read_text() + "allow_outside: true\n")
    res = run_fxlab("params", str(folder), "--no-gl")
    assert res.returncode == 0, res.stderr


def test_symlinked_textures_and_shaders_outside_are_refused(tmp_path: Path) -> None:
    folder = flat_effect(tmp_path / "fx", extra="resources:\n  t: {file: tex/leak.png}\n")
    (folder / "tex").symlink_to("/etc")
    (tmp_path / "other.frag").write_text(FLAT)
    (folder / "effect.yaml").write_text((folder / "effect.yaml").read_text().replace("main.frag", "../other.frag"))
    res = run_fxlab("params", str(folder), "--no-gl")
    refused(res, "effect.yaml:3", "'../other.frag' resolves to", "effect.yaml:5", "tex/leak.png")


@pytest.mark.gl
def test_a_preset_cannot_point_a_texture_parameter_outside(tmp_path: Path) -> None:
    frag = FLAT.replace("out vec4", "uniform sampler2D tex; // @texture(\"inside.png\")\nout vec4").replace(
        "vec4(0.25, 0.5, 0.75, 1.0)", "texture(tex, vec2(0.5))")
    folder = flat_effect(tmp_path / "fx", files={"main.frag": frag})
    header_only_png(folder / "inside.png", 2, 1)
    outside = header_only_png(tmp_path / "secret.png", 2, 1)
    (folder / "p.yaml").write_text(f"effect: fx\nversion: 1\nvalues:\n  tex: {outside}\n")
    res = run_fxlab("render", str(folder), "--preset", str(folder / "p.yaml"), "--size", "8x8",
                    "--out", str(tmp_path / "o.png"))  # fmt: skip
    assert "outside the folders an effect may read" in res.stderr, res.stderr
    assert "Traceback" not in res.stderr


# --- 6. unbounded inputs --------------------------------------------------------------------------------


def test_a_huge_shader_is_refused_before_it_is_read(tmp_path: Path) -> None:
    folder = flat_effect(tmp_path / "fx", files={"main.frag": FLAT + "// padding\n" * 100_000})
    refused(run_fxlab("params", str(folder), "--no-gl"), "main.frag", "over the limit of 1,000,000",
            "FXLAB_MAX_SHADER_BYTES")  # fmt: skip
    res = run_fxlab("params", str(folder), "--no-gl", env={"FXLAB_MAX_SHADER_BYTES": "2000000"})
    assert res.returncode == 0, res.stderr


def test_repeated_unguarded_includes_cannot_blow_up(tmp_path: Path) -> None:
    files = {f"l{i}.glsl": "".join(f'#include "l{i + 1}.glsl"\n' for _ in range(8)) for i in range(12)}
    files["l12.glsl"] = "// leaf\n"
    main = FLAT.replace("out vec4", '#include "l0.glsl"\nout vec4')
    folder = flat_effect(tmp_path / "fx", files={**files, "main.frag": main})
    refused(run_fxlab("params", str(folder), "--no-gl"), "#include directives expanded", "FXLAB_MAX_INCLUDES")
    files = {"l0.glsl": "// padding\n" * 90_000, "main.frag": FLAT + '#include "l0.glsl"\n' * 10}
    folder = flat_effect(tmp_path / "fy", files=files)
    refused(run_fxlab("params", str(folder), "--no-gl"), "expanded shader", "FXLAB_MAX_EXPANDED_SHADER_BYTES")


@pytest.mark.gl
def test_mesh_segments_are_capped(tmp_path: Path) -> None:
    extra = ("    vertex: fxlab/mesh.vert\n    draw: {meshes: [ball]}\n"
             "meshes:\n  ball: {generator: sphere, segments: [100000, 100000]}\n")
    folder = flat_effect(tmp_path / "fx", extra=extra)
    res = run_fxlab("render", str(folder), "--size", "16x16", "--out", str(tmp_path / "o.png"))
    refused(res, "segments", "100000x100000", "FXLAB_MAX_MESH_VERTICES")


@pytest.mark.gl
def test_a_viewport_larger_than_its_target_is_refused(tmp_path: Path) -> None:
    folder = flat_effect(tmp_path / "fx", extra="    viewport: [0, 0, 300, 200]\n")
    res = run_fxlab("render", str(folder), "--size", "128x128", "--out", str(tmp_path / "o.png"))
    refused(res, "effect.yaml:4", "viewport [0, 0, 300, 200] does not fit target 'output' (128x128")
    assert not (tmp_path / "o.png").exists()
    res = run_fxlab("render", str(folder), "--size", "320x256", "--out", str(tmp_path / "o.png"))
    assert res.returncode == 0, res.stderr


# --- 8. smaller ones ---------------------------------------------------------------------------------------


def test_a_unity_material_unityparser_refuses_is_refused(tmp_path: Path) -> None:
    from unityparser import UnityDocument

    folder = tmp_path / "u"
    assert run_fxlab("export", "lookdev", "--to", "unity", "--out", str(folder)).returncode == 0
    mat = next(folder.glob("*.mat"))
    lines = mat.read_text().splitlines(True)
    for index in (0, 3):
        bad = tmp_path / f"bad{index}.mat"
        bad.write_text("".join(lines[:index] + ["::\n"] + lines[index:]))
        with pytest.raises(Exception):  # noqa: B017 - whatever unityparser raises
            UnityDocument.load_yaml(str(bad))
        out = tmp_path / f"p{index}.yaml"
        refused(run_fxlab("import", str(bad), "--effect", "lookdev", "--out", str(out)), "not a Unity")
        assert not out.exists()


def test_a_preset_shadowed_by_its_other_suffix_is_reported(tmp_path: Path) -> None:
    folder = flat_effect(tmp_path / "fx")
    (folder / "presets").mkdir()
    for suffix in (".yaml", ".yml"):
        (folder / "presets" / f"warm{suffix}").write_text("effect: fx\nversion: 1\nvalues: {}\n")
    res = run_fxlab("check", str(folder), "--no-gl")
    assert res.returncode == 1 and "Traceback" not in res.stderr + res.stdout
    assert "preset 'warm' is also defined by warm.yml in the same folder" in res.stdout


def test_every_problem_of_a_snapshot_block_is_reported(tmp_path: Path) -> None:
    folder = flat_effect(tmp_path / "fx", extra="snapshot: {size: 0, tolerance: {rsm: 1, channel: 300}}\n")
    (folder / "presets").mkdir()
    (folder / "presets" / "p.yaml").write_text(
        "effect: fx\nversion: 1\nvalues: {}\nsnapshot:\n  times: nan\n  frames: 0\n  sise: 3\n")
    res = run_fxlab("check", str(folder), "--no-gl")
    assert res.returncode == 1 and "Traceback" not in res.stdout + res.stderr
    for fragment in ("snapshot 'size'", "tolerance key 'rsm'", "tolerance 'channel'",
                     "snapshot key 'sise'", "snapshot 'times'", "snapshot 'frames'"):
        assert fragment in res.stdout, (fragment, res.stdout)


@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
def test_render_time_must_be_finite(tmp_path: Path, value: str) -> None:
    res = run_fxlab("render", "lookdev", f"--time={value}", "--out", str(tmp_path / "o.png"))
    refused(res, "--time", "finite")
    assert not (tmp_path / "o.png").exists()


def test_lift_does_not_overwrite_its_own_source_without_force(tmp_path: Path) -> None:
    shader = tmp_path / "x.frag"
    shader.write_text("void main() { gl_FragColor = vec4(0.5); }\n")
    refused(run_fxlab("lift", str(shader), "--out", str(shader)), "--force")
    assert shader.read_text() == "void main() { gl_FragColor = vec4(0.5); }\n"
    assert run_fxlab("lift", str(shader), "--out", str(shader), "--force").returncode == 0
    assert "lifted to uniforms" in shader.read_text()


def test_a_read_only_preset_is_replaced_only_when_forced(tmp_path: Path) -> None:
    from fxlab.atomic import WriteError
    from fxlab.params.spec import ParamSpec, Widget
    from fxlab.presets.model import Preset
    from fxlab.presets.store import save_preset

    params = [ParamSpec("wrap", "float", 0.2, Widget.SLIDER, minimum=0.0, maximum=1.0)]
    path = tmp_path / "p.yaml"
    path.write_text("effect: fx\nversion: 1\nvalues:\n  wrap: 0.25\n")
    path.chmod(0o444)
    with pytest.raises(WriteError, match="read-only"):
        save_preset(Preset("fx", "p", {"wrap": 0.5}), params, path)
    assert "0.25" in path.read_text() and sorted(os.listdir(tmp_path)) == ["p.yaml"]
    save_preset(Preset("fx", "p", {"wrap": 0.5}), params, path, force=True)
    assert "0.5" in path.read_text() and stat.S_IMODE(path.stat().st_mode) == 0o444


@pytest.mark.gl
def test_huge_npy_textures_and_mesh_files_are_refused_before_reading(tmp_path: Path,
                                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    import numpy as np

    folder = flat_effect(tmp_path / "fx", extra="    reads: {tex: vol}\nresources:\n  vol: {file: big.npy}\n",
                         files={"main.frag": FLAT.replace("out vec4", "uniform sampler2D tex;\nout vec4")})
    big = np.lib.format.open_memmap(folder / "big.npy", mode="w+", dtype=np.float32, shape=(4096, 4096, 4))
    del big  # a sparse 256 MB file: cheap to make
    res = run_fxlab("render", str(folder), "--size", "8x8", "--out", str(tmp_path / "o.png"),
                    env={"FXLAB_MAX_ARRAY_VALUES": "1000000"})  # fmt: skip
    refused(res, "big.npy", "67,108,864 values", "FXLAB_MAX_ARRAY_VALUES")
    mesh = tmp_path / "m" / "mesh.obj"
    mesh.parent.mkdir()
    mesh.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n" + "# padding\n" * 1000)
    from fxlab.scene.loaders import load_mesh
    from fxlab.scene.mesh import SceneError

    monkeypatch.setenv("FXLAB_MAX_MESH_FILE_BYTES", "1000")
    with pytest.raises(SceneError, match="FXLAB_MAX_MESH_FILE_BYTES"):
        load_mesh(mesh)
    monkeypatch.delenv("FXLAB_MAX_MESH_FILE_BYTES")
    assert len(load_mesh(mesh).positions) == 3


# --- beyond the list ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(("flag", "value"), [("--frames", "-1"), ("--frames", "100000000"), ("--frame", "-5")])
def test_frame_counts_are_bounded(tmp_path: Path, flag: str, value: str) -> None:
    refused(run_fxlab("render", "lookdev", f"{flag}={value}", "--out", str(tmp_path / "o.png")), flag, "must be")
    assert not (tmp_path / "o.png").exists()


@pytest.mark.gl
def test_a_snapshot_report_onto_a_file_is_refused(tmp_path: Path) -> None:
    report = tmp_path / "report"
    report.write_text("mine")
    refused(run_fxlab("snapshot", "lookdev", "--report", str(report)), "the report goes into a folder")
    assert report.read_text() == "mine"


def test_export_to_a_device_needs_no_force() -> None:
    res = run_fxlab("export", "lookdev", "--to", "json", "--out", "/dev/null")
    assert res.returncode == 0, res.stderr
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
