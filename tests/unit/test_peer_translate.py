"""Translating peer-format files into effect specs, without GL: detection, ISF header rules, pass graphs."""

from __future__ import annotations

from pathlib import Path

import pytest

from fxlab.peer.common import PeerFormatError
from fxlab.peer.detect import detect
from fxlab.peer.translate import translate

DATA = Path(__file__).parent.parent / "gl" / "data" / "peer"


def isf(tmp_path: Path, header: str, body: str = "void main() { gl_FragColor = vec4(1.0); }\n") -> Path:
    path = tmp_path / "x.fs"
    path.write_text(f"/*{header}*/\n{body}")
    return path


def test_detect_tells_the_formats_apart(tmp_path: Path) -> None:
    assert detect(DATA / "isf_inputs.fs") == "isf"
    assert detect(DATA / "toy_uniforms.glsl") == "shadertoy" and detect(DATA / "toy_multi") == "shadertoy"
    assert detect(DATA / "viewer_mouse.frag") == "glslviewer"
    (tmp_path / "lib.glsl").write_text("float f(float x) { return x; }\n")  # an include, not a shader
    (tmp_path / "fx").mkdir()
    (tmp_path / "fx" / "effect.yaml").write_text("passes: []\n")
    (tmp_path / "fx" / "image.glsl").write_text("void mainImage(out vec4 c, in vec2 p) {}\n")
    assert detect(tmp_path / "lib.glsl") is None and detect(tmp_path / "fx") is None


def test_isf_target_sizes_persistence_and_float(tmp_path: Path) -> None:
    path = isf(tmp_path, """{"INPUTS": [{"NAME": "div", "TYPE": "float", "DEFAULT": 4}],
        "PERSISTENT_BUFFERS": ["old"],
        "PASSES": [{"TARGET": "old"}, {"TARGET": "quarter", "WIDTH": "floor($WIDTH / $div)",
                   "HEIGHT": "floor($HEIGHT/$div)"}, {"TARGET": "fixed", "WIDTH": 64, "HEIGHT": "32", "FLOAT": true},
                   {}]}""")
    res = translate(path).spec.resources
    assert res["old"].persistent and not res["quarter"].persistent
    assert res["quarter"].size.factor == 0.25 and res["fixed"].size.absolute == (64, 32)
    assert res["fixed"].format == "rgba32f" and res["old"].format == "rgba8"


def test_isf_header_problems_name_their_lines(tmp_path: Path) -> None:
    path = isf(tmp_path, """{
        "INPUTS": [
            {"NAME": "ok", "TYPE": "float"},
            {"NAME": "bad", "TYPE": "vec3"}
        ],
        "IMPORTED": {"pic": {"PATH": "missing.png"}},
        "PASSES": [{"TARGET": "w", "WIDTH": "$WIDTH", "HEIGHT": "$HEIGHT * 2"}, {}]
    }""")
    with pytest.raises(PeerFormatError) as exc:
        translate(path)
    text = str(exc.value)
    assert f"{path}:4: error: input 'bad': TYPE 'vec3' is not one of" in text
    assert f"{path}:6: error: IMPORTED 'pic': file 'missing.png' not found" in text
    assert "scale differently with the output" in text


def test_a_buffer_read_before_its_writer_gets_a_previous_frame_twin() -> None:
    spec = translate(DATA / "toy_multi").spec
    names = [p.name for p in spec.passes]
    assert names == ["bufferA", "bufferA_keep", "bufferB", "bufferB_keep", "image"]
    a = spec.passes[0]
    assert dict(a.reads) == {"iChannel0": "bufferA_prev", "iChannel1": "bufferB_prev"}
    assert dict(spec.passes[2].reads) == {"iChannel0": "bufferA", "iChannel1": "bufferB_prev"}
    assert spec.resources["bufferA_prev"].persistent and spec.resources["bufferA"].format == "rgba32f"


def test_glslviewer_buffer_passes_compile_with_their_define() -> None:
    spec = translate(DATA / "viewer_buffers.frag").spec
    assert [(p.name, p.defines) for p in spec.passes] == [("buffer_0", (("BUFFER_0", ""),)), ("u_buffer0_keep", ()),
                                                        ("main", ())]  # fmt: skip
    assert spec.passes[-1].reads == (("u_buffer0", "u_buffer0"),)


def test_a_shadertoy_folder_needs_an_image_tab_with_main_image(tmp_path: Path) -> None:
    (tmp_path / "image.glsl").write_text("void main() {}\n")
    with pytest.raises(PeerFormatError, match="image tab has no mainImage"):
        translate(tmp_path)


def test_isf_inputs_are_located_and_warned_about_at_their_header_line(tmp_path: Path) -> None:
    from fxlab.effects import load_effect

    path = isf(tmp_path, """{
        "INPUTS": [
            {"NAME": "gain", "TYPE": "float", "DEFAULT": 5, "MIN": 0, "MAX": 1}
        ]
    }""", "void main() { gl_FragColor = vec4(gain); }\n")
    eff = load_effect(path)
    p = eff.param("gain")
    assert p is not None and p.location is not None and (p.location.path, p.location.line) == (str(path), 3)
    assert any(w.startswith(f"{path}:3:") and "outside @range" in w for w in eff.warnings), eff.warnings
