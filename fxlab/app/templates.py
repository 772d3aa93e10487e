"""Starting points for `fxlab new` and `fxlab init`: a working effect per template, and a project file.

Each template is a complete effect (effect.yaml, annotated shaders) plus a `default` preset,
small enough to read in a minute; `fxlab check` passes on every one and each renders a
non-blank image (tests/cli/test_project_cli.py).
"""

from __future__ import annotations

import json

TEMPLATES = ("single", "mesh", "post", "multipass")

_SINGLE_FRAG = """\
// {name}: one fullscreen pass. Every uniform with a default becomes a slider.
in vec2 v_uv;
out vec4 fragColor;

uniform float u_time;                                    // built-in: fxlab feeds it, no slider
uniform vec3 tint = vec3(1.0, 0.55, 0.2);                // @color @group("Look")
uniform float frequency = 10.0;                          // @range(1, 40) @group("Look") @tip("Stripes across")
uniform float speed = 1.0;                               // @range(0, 10) @tip("Cycles per second")
uniform int mode = 0;                                    // @enum(Stripes, Rings)

void main() {{
    vec2 p = v_uv - 0.5;
    float x = mode == 0 ? v_uv.x : length(p) * 2.0;
    float wave = 0.5 + 0.5 * sin(x * frequency + u_time * speed * 6.2831853);
    fragColor = vec4(tint * (0.25 + 0.75 * wave), 1.0);
}}
"""

_MESH_FRAG = """\
// {name}: a lit mesh. The built-in fxlab/mesh.vert passes world-space position, normal and uv.
in vec3 v_worldPos;
in vec3 v_normal;
in vec2 v_uv;
out vec4 fragColor;

uniform vec3 u_cameraPosition;                           // built-in
uniform vec3 albedo = vec3(0.8, 0.35, 0.25);             // @color @group("Surface")
uniform float specPower = 48.0;                          // @range(1, 512) @log @group("Surface")
uniform float specAmount = 0.5;                          // @range(0, 1) @group("Surface")
uniform vec3 lightDir = vec3(0.5, 0.8, 0.4);             // @range(-1, 1) @group("Light") @tip("Towards the light")
uniform float ambient = 0.12;                            // @range(0, 1) @group("Light")

void main() {{
    vec3 n = normalize(v_normal);
    vec3 l = normalize(lightDir);
    vec3 v = normalize(u_cameraPosition - v_worldPos);
    vec3 h = normalize(l + v);
    float diffuse = max(dot(n, l), 0.0);
    float spec = pow(max(dot(n, h), 0.0), specPower) * specAmount * step(0.0, dot(n, l));
    fragColor = vec4(albedo * (ambient + diffuse) + vec3(spec), 1.0);
}}
"""

_POST_SCENE_FRAG = """\
// {name}, pass 1: a procedural picture to post-process (replace it with your scene).
in vec2 v_uv;
out vec4 fragColor;

uniform float cells = 6.0;                               // @range(1, 20) @group("Scene")

void main() {{
    vec2 c = floor(v_uv * cells);
    float checker = mod(c.x + c.y, 2.0);
    fragColor = vec4(mix(vec3(0.15, 0.2, 0.3), vec3(0.95, 0.8, 0.5), checker), 1.0);
}}
"""

_POST_FRAG = """\
// {name}, pass 2: post-processing what pass 1 rendered (bound by `reads` in effect.yaml).
in vec2 v_uv;
out vec4 fragColor;

uniform sampler2D u_scene;                               // from the graph: no slider
uniform float vignette = 0.6;                            // @range(0, 2) @group("Post")
uniform float saturation = 1.0;                          // @range(0, 2) @group("Post")
uniform float exposure = 0.0;                            // @range(-4, 4) @group("Post") @tip("Stops")

void main() {{
    vec3 c = texture(u_scene, v_uv).rgb * exp2(exposure);
    float grey = dot(c, vec3(0.2126, 0.7152, 0.0722));
    c = mix(vec3(grey), c, saturation);
    vec2 p = v_uv - 0.5;
    c *= clamp(1.0 - vignette * dot(p, p) * 2.0, 0.0, 1.0);
    fragColor = vec4(c, 1.0);
}}
"""

_BLUR_FRAG = """\
// {name}: one direction of a separable box blur; the pass's defines pick the axis.
in vec2 v_uv;
out vec4 fragColor;

uniform sampler2D u_source;                              // from the graph
uniform vec2 u_texelSize;                                // built-in: 1 / target size
uniform float radius = 4.0;                              // @range(0, 16) @step(1) @group("Glow")

void main() {{
    vec4 sum = vec4(0.0);
    int r = int(radius);
    for (int i = -r; i <= r; ++i) {{
        sum += texture(u_source, v_uv + AXIS * float(i) * u_texelSize);
    }}
    fragColor = sum / float(2 * r + 1);
}}
"""

_COMPOSITE_FRAG = """\
// {name}, last pass: the sharp mesh plus its blurred glow.
in vec2 v_uv;
out vec4 fragColor;

uniform sampler2D u_sharp;                               // from the graph
uniform sampler2D u_glow;                                // from the graph
uniform float glow = 0.8;                                // @range(0, 4) @group("Glow")

void main() {{
    vec3 c = texture(u_sharp, v_uv).rgb + glow * texture(u_glow, v_uv).rgb;
    fragColor = vec4(c / (1.0 + c), 1.0);                // Reinhard keeps the sum displayable
}}
"""

_YAML = {
    "single": """\
description: {description}
passes:
  - name: main
    fragment: main.frag
""",
    "mesh": """\
description: {description}
camera: {{type: perspective, fov: 40, distance: 3.2, yaw: 30, pitch: 15}}
meshes:
  ball: {{generator: sphere, segments: [48, 32], radius: 1.0}}
passes:
  - name: main
    vertex: fxlab/mesh.vert
    fragment: main.frag
    draw: {{mesh: ball}}
    writes: {{color: [output], depth: depth}}
    clear: {{color: [0.05, 0.05, 0.06, 1.0], depth: 1.0}}
resources:
  depth: {{kind: depth}}
""",
    "post": """\
description: {description}
resources:
  scene: {{kind: 2d, format: rgba16f}}
passes:
  - name: scene
    fragment: scene.frag
    writes: [scene]
  - name: post
    fragment: post.frag
    reads: {{u_scene: scene}}
""",
    "multipass": """\
description: {description}
camera: {{type: perspective, fov: 40, distance: 3.2, yaw: 30, pitch: 15}}
meshes:
  ball: {{generator: torus, major: 0.8, minor: 0.3, segments: [64, 24]}}
resources:
  sharp: {{kind: 2d, format: rgba16f}}
  depth: {{kind: depth}}
  glow_x: {{kind: 2d, format: rgba16f, size: 0.5}}
  glow_y: {{kind: 2d, format: rgba16f, size: 0.5}}
passes:
  - name: mesh
    vertex: fxlab/mesh.vert
    fragment: mesh.frag
    draw: {{mesh: ball}}
    writes: {{color: [sharp], depth: depth}}
    clear: {{color: [0, 0, 0, 1], depth: 1.0}}
  - name: blur_x
    fragment: blur.frag
    defines: {{AXIS: "vec2(1.0, 0.0)"}}
    reads: {{u_source: sharp}}
    writes: [glow_x]
  - name: blur_y
    fragment: blur.frag
    defines: {{AXIS: "vec2(0.0, 1.0)"}}
    reads: {{u_source: glow_x}}
    writes: [glow_y]
  - name: composite
    fragment: composite.frag
    reads: {{u_sharp: sharp, u_glow: glow_y}}
""",
}

_SHADERS = {
    "single": {"main.frag": _SINGLE_FRAG},
    "mesh": {"main.frag": _MESH_FRAG},
    "post": {"scene.frag": _POST_SCENE_FRAG, "post.frag": _POST_FRAG},
    "multipass": {"mesh.frag": _MESH_FRAG, "blur.frag": _BLUR_FRAG, "composite.frag": _COMPOSITE_FRAG},
}

_DESCRIPTIONS = {
    "single": "one fullscreen pass",
    "mesh": "a lit sphere drawn with the built-in mesh vertex shader",
    "post": "a procedural scene and a post-processing pass that reads it",
    "multipass": "a mesh, a two-pass separable blur and a glow composite",
}

_PRESET = {
    "single": "description: Starting look\nvalues:\n  frequency: 14.0\n  tint: [0.3, 0.7, 1.0]\n",
    "mesh": "description: Starting look\nvalues:\n  albedo: [0.25, 0.5, 0.85]\n  specPower: 96.0\n",
    "post": "description: Starting look\nvalues:\n  vignette: 0.9\n  saturation: 0.8\n",
    "multipass": "description: Starting look\nvalues:\n  glow: 1.2\n  radius: 6.0\n",
}


def effect_files(name: str, template: str) -> dict[str, str]:
    """Relative path -> text of a new effect folder."""
    description = f"{_DESCRIPTIONS[template].capitalize()} (from fxlab new --template {template})"
    files = {"effect.yaml": _YAML[template].format(description=json.dumps(description))}  # JSON strings are YAML
    files.update({path: text.format(name=name) for path, text in _SHADERS[template].items()})
    return files


def preset_text(name: str, template: str) -> str:
    return f"effect: {name}\nversion: 1\n" + _PRESET[template]


PROJECT_TOML = """\
# fxlab project file (docs/projects.md): paths are relative to this folder.
effects = ["effects"]
presets = ["presets"]
golden = "tests/golden"

[snapshot]
size = [128, 128]
"""

PYTEST_TEST = '''\
"""Golden-image tests for this project's effects (fxlab's pytest plugin, docs/testing.md).

Bless new goldens with `pytest --fxlab-update-goldens` (or `fxlab snapshot --update`).
"""

from pathlib import Path

import pytest

from fxlab.app.opening import effect_presets, open_effect
from fxlab.project import discover

PROJECT = discover(Path(__file__).parent)


def _presets(name):
    """The cases `fxlab snapshot` renders: every preset, or the defaults of an effect without any."""
    return sorted(effect_presets(open_effect(name, project=PROJECT).effect)) or [None]


CASES = [(name, preset) for name in sorted(PROJECT.own_effects()) for preset in _presets(name)]


@pytest.mark.parametrize(("effect", "preset"), CASES)
def test_effect_matches_its_golden(fxlab_snapshot, effect, preset):
    fxlab_snapshot.check(effect, preset)
'''
