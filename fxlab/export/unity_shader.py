"""The SubShaders of an exported Unity shader: each pass's fragment code cross-compiled to HLSL.

One SubShader for URP (tagged `RenderPipeline = UniversalPipeline`, including URP's Core.hlsl)
and one for the Built-in pipeline (UnityCG.cginc), each with a `Pass` per fxlab pass, named
after it, with its cull, depth, blend and colour-mask state from effect.yaml. The fragment stage
is fxlab's own code through glslang and SPIRV-Cross (fxlab.export.crosscompile), so uniform names
are the parameter names and the material's properties feed them. The vertex stage is written
here: it provides the varyings fxlab's built-in vertex shaders give (`v_uv` for a full-screen
pass; `v_worldPos`, `v_normal`, `v_tangent`, `v_uv` for a mesh pass) from Unity's mesh data and
matrices. A pass keeps its own vertex shader, cross-compiled too, where the generated stage would
not do: an instanced pass (`draw: {instances: N}`), which places the copies by gl_InstanceID
(SV_InstanceID), and a pass whose fragment stage reads a varying other than those (indirect's
`room`: a flat material colour its vertex shader picks by u_meshIndex). fxlab built-in uniforms that
Unity has (time, camera, matrices) are defined from Unity's; the others stay uniforms for a script
to set, and are reported.

The pass the engine draws on its own (LightMode `UniversalForward` in URP, none in Built-in) is
the last pass (of those that reach Unity) that draws meshes, else the last pass; the others get
LightMode `fxlab_<pass>`, so a render feature or command buffer runs them by name (docs/export.md).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from fxlab.effects import Effect
from fxlab.export.common import ExportJob
from fxlab.export.crosscompile import cross_compile
from fxlab.graph.spec import PassSpec
from fxlab.params.spec import ParamSpec

# GLSL `A * v` comes out of SPIRV-Cross as `mul(v, A)`, so a matrix Unity multiplies as
# `mul(M, v)` goes in transposed.
UNITY_BUILTINS = {
    "u_time": "_Time.y",
    "u_timeDelta": "unity_DeltaTime.x",
    "u_resolution": "_ScreenParams.xy",
    "u_outputResolution": "_ScreenParams.xy",
    "u_texelSize": "(1.0 / _ScreenParams.xy)",
    "u_cameraPosition": "_WorldSpaceCameraPos",
    "u_cameraNear": "_ProjectionParams.y",
    "u_cameraFar": "_ProjectionParams.z",
    "u_model": "transpose(unity_ObjectToWorld)",
    "u_modelInverse": "transpose(unity_WorldToObject)",
    "u_view": "transpose(UNITY_MATRIX_V)",
    "u_projection": "transpose(UNITY_MATRIX_P)",
    "u_viewProjection": "transpose(UNITY_MATRIX_VP)",
    "u_modelView": "transpose(mul(UNITY_MATRIX_V, unity_ObjectToWorld))",
    "u_modelViewProjection": "transpose(mul(UNITY_MATRIX_VP, unity_ObjectToWorld))",
    "u_viewInverse": "transpose(UNITY_MATRIX_I_V)",
    "u_projectionInverse": "transpose(unity_CameraInvProjection)",
    "u_normalMatrix": "((float3x3)unity_WorldToObject)",  # transpose of the inverse, transposed back
}
VARYINGS = {  # what the generated vertex stage writes for each varying of fxlab's vertex shaders
    "v_uv": "v.uv",
    "v_worldPos": "world.xyz",
    "v_normal": "normalize(mul(v.normal, (float3x3)unity_WorldToObject))",
    "v_tangent": "float4(normalize(mul((float3x3)unity_ObjectToWorld, v.tangent.xyz)), v.tangent.w)",
}
UNITY_MAX_INSTANCES = 1023  # CommandBuffer.DrawMeshInstanced's limit per call
BUILTIN_VERTEX = ("fxlab/fullscreen.vert", "fxlab/mesh.vert")
CULL = {"none": "Off", "back": "Back", "front": "Front"}
ZTEST = {"less": "Less", "lequal": "LEqual", "less_equal": "LEqual", "equal": "Equal", "greater": "Greater",
         "gequal": "GEqual", "greater_equal": "GEqual", "notequal": "NotEqual", "not_equal": "NotEqual",
         "always": "Always", "never": "Never"}  # fmt: skip
BLEND_FACTOR = {"zero": "Zero", "one": "One", "src_color": "SrcColor", "one_minus_src_color": "OneMinusSrcColor",
                "dst_color": "DstColor", "one_minus_dst_color": "OneMinusDstColor", "src_alpha": "SrcAlpha",
                "one_minus_src_alpha": "OneMinusSrcAlpha", "dst_alpha": "DstAlpha",
                "one_minus_dst_alpha": "OneMinusDstAlpha"}  # fmt: skip
BLEND_OP = {"add": "Add", "subtract": "Sub", "reverse_subtract": "RevSub", "min": "Min", "max": "Max"}
PIPELINES = {
    "URP": ('Tags { "RenderPipeline" = "UniversalPipeline" "RenderType" = "Opaque" "Queue" = "Geometry" }',
            '#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/Core.hlsl"', "UniversalForward"),
    "Built-in": ('Tags { "RenderType" = "Opaque" "Queue" = "Geometry" }', '#include "UnityCG.cginc"', ""),
}  # fmt: skip
_INPUT = re.compile(r"struct SPIRV_Cross_Input\s*\{([^}]*)\};")
_MEMBER = re.compile(r"(\w+)\s+(\w+)\s*:\s*(\w+)\s*;")
_ENTRY = re.compile(r"^(SPIRV_Cross_Output|void) main\(", re.M)
_UNIFORM = re.compile(r"^uniform\s+(\w+)\s+(\w+)\s*(=[^;]*)?;", re.M)
_STATIC = re.compile(r"^static\s+(?:const\s+)?\w+\s+(\w+)", re.M)
_FUNCTION = re.compile(r"^\w+\s+(\w+)\s*\(", re.M)
_SHARED_GLOBAL = re.compile(r"#define |uniform |(?:Texture\w*(?:<[^>]*>)?|SamplerState|SamplerComparisonState)\s+\w+;$")
ATTRIBUTES = {"a_position": "POSITION", "a_normal": "NORMAL", "a_tangent": "TANGENT", "a_uv": "TEXCOORD0"}
_DECL = re.compile(r"^uniform\s+((?:row_major\s+|column_major\s+)?\w+)\s+(\w+)\s*(\[\d+\])?\s*(?:=[^;]*)?;"
                   r"[ \t]*\n?", re.M)  # fmt: skip


@dataclass
class UnityPasses:
    """The SubShader text, and what could not be carried across (by pass), and softer notes."""

    text: str = ""
    names: list[str] = field(default_factory=list)  # the Pass names in order: a pass's index in the shader
    unsupported: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def _unity_uniforms(hlsl: str, where: str, out: UnityPasses) -> str:
    """fxlab built-ins Unity has become #defines of Unity's; bools become floats; the rest are noted."""
    left: list[str] = []

    def uniform(m: re.Match[str]) -> str:
        kind, name = m.group(1), m.group(2)
        if name in UNITY_BUILTINS:
            return f"#define {name} ({UNITY_BUILTINS[name]})"
        if name.startswith("u_"):
            left.append(name)
        if kind == "bool":  # a [Toggle] property is a float; HLSL tests a float as a bool alike
            return f"uniform float {name}{' = ' + ('1.0' if 'true' in (m.group(3) or '') else '0.0')};"
        return m.group(0)

    hlsl = _UNIFORM.sub(uniform, hlsl)
    if left:
        out.notes.append(f"{where} reads {', '.join(left)}, which Unity does not provide; a script sets them")
    return hlsl


def _fragment(hlsl: str, where: str, out: UnityPasses) -> tuple[str, list[tuple[str, str, str]]]:
    """SPIRV-Cross HLSL made Unity's: entry `fxlab_frag`, built-ins defined, bools as floats."""
    hlsl = _ENTRY.sub(lambda m: f"{m.group(1)} fxlab_frag(", hlsl, count=1)
    hlsl = _unity_uniforms(hlsl, where, out)
    block = _INPUT.search(hlsl)
    inputs = _MEMBER.findall(block.group(1)) if block else []
    return hlsl, inputs


def _cross_compiled_vertex(hlsl: str, inputs: list[tuple[str, str, str]], where: str, out: UnityPasses) -> str:
    """The pass's own vertex shader, cross-compiled, as the Pass's `fxlab_vert`: its globals, functions
    and structs renamed apart from the fragment stage's (one HLSLPROGRAM holds both), mesh attributes
    on Unity's semantics, varyings on the semantics the fragment stage reads them by. gl_InstanceID
    arrives as SV_InstanceID (OpenGL SPIR-V's InstanceId, which counts from 0 in every draw)."""
    hlsl = _ENTRY.sub(lambda m: f"{m.group(1)} fxlab_vert(", hlsl, count=1)
    hlsl = _unity_uniforms(hlsl, where, out)
    read = {name: sem for _t, name, sem in inputs}
    spare = iter(range(max((int(m) for m in re.findall(r"TEXCOORD(\d+)", " ".join(read.values()))), default=-1) + 1,
                       64))  # fmt: skip

    def member(block: str, attributes: bool) -> str:
        def one(m: re.Match[str]) -> str:
            kind, name, sem = m.group(1), m.group(2), m.group(3)
            if sem.upper().startswith("SV_"):
                return m.group(0)
            if attributes:
                if name not in ATTRIBUTES:
                    out.unsupported.append(f"{where}: vertex attribute '{name}' is not mesh data Unity provides")
                    return m.group(0)
                return f"{kind} {name} : {ATTRIBUTES[name]};"
            return f"{kind} {name} : {read[name] if name in read else f'TEXCOORD{next(spare)}'};"

        return _MEMBER.sub(one, block)

    for struct, attributes in (("SPIRV_Cross_Input", True), ("SPIRV_Cross_Output", False)):
        found = re.search(rf"struct {struct}\s*\{{([^}}]*)\}};", hlsl)
        if found is not None:
            body = member(found.group(1), attributes)
            hlsl = hlsl[: found.start(1)] + body + hlsl[found.end(1) :]
    written = set(_MEMBER.findall(hlsl.split("struct SPIRV_Cross_Output", 1)[-1].split("};", 1)[0]))
    for _t, name, sem in inputs:
        if not sem.upper().startswith("SV_") and name not in {n for _k, n, _x in written}:
            out.unsupported.append(f"{where}: its vertex shader writes no '{name}', which the fragment stage reads")
    renames = {"SPIRV_Cross_Input": "fxlab_Attributes", "SPIRV_Cross_Output": "fxlab_Varyings"}
    renames.update({n: f"fxlab_vs_{n}" for n in _STATIC.findall(hlsl)})
    renames.update({n: f"fxlab_vs_{n}" for n in _FUNCTION.findall(hlsl) if n != "fxlab_vert"})
    # members keep their names: not after `.`, not in a `name : SEMANTIC;` declaration
    names = "|".join(map(re.escape, renames))
    hlsl = re.sub(rf"(?<!\.)\b({names})\b(?!\s*:\s*\w+\s*;)", lambda m: renames[m.group(1)], hlsl)
    return f"// {where}'s own vertex shader, cross-compiled\n{hlsl.strip()}"


def _declared_once(fragment: str, vertex: str) -> str:
    """The fragment stage without the global lines the vertex stage before it in the HLSLPROGRAM already
    has: a built-in's #define, a loose uniform, a texture or sampler both stages declare."""
    before = set(vertex.splitlines())
    return "\n".join(ln for ln in fragment.splitlines() if not (ln in before and _SHARED_GLOBAL.match(ln)))


def _needs_own_vertex(p: PassSpec, inputs: list[tuple[str, str, str]]) -> bool:
    """Whether the Pass takes the pass's own vertex shader (cross-compiled) rather than the generated
    stage: an instanced pass's copies are placed by it, and a varying the generated stage does not
    write (not in VARYINGS) comes only from it. Otherwise the generated stage is Unity's own
    transforms and mesh data, so a pass with fxlab/mesh.vert-like code keeps it."""
    if p.draw.instances > 1:
        return True
    if p.vertex is None or p.vertex in BUILTIN_VERTEX or p.draw.kind != "meshes":
        return False
    return any(name not in VARYINGS for _t, name, sem in inputs if not sem.upper().startswith("SV_"))


def _vertex(inputs: list[tuple[str, str, str]], fullscreen: bool, where: str, out: UnityPasses) -> str:
    # system values (gl_FragCoord, gl_FrontFacing) come from the rasteriser, not the vertex stage
    fields = [f"    {t} {n} : {s};" for t, n, s in inputs if not s.upper().startswith("SV_")]
    writes = []
    for _t, name, sem in inputs:
        if sem.upper().startswith("SV_"):
            continue
        if name not in VARYINGS:
            why = ", which a full-screen Pass does not take (drawn as Unity's quad)" if fullscreen else ""
            out.unsupported.append(f"{where}: varying '{name}' comes from its own vertex shader{why}; Unity's "
                                   "vertex stage writes 0 to it")  # fmt: skip
            writes.append(f"    o.{name} = ({_t})0;")
            continue
        writes.append(f"    o.{name} = {VARYINGS[name]};")
    position = "mul(UNITY_MATRIX_VP, world)"
    return "\n".join([
        "struct fxlab_Attributes",
        "{",
        "    float4 vertex : POSITION;",
        "    float3 normal : NORMAL;",
        "    float4 tangent : TANGENT;",
        "    float2 uv : TEXCOORD0;",
        "};",
        "struct fxlab_Varyings",
        "{",
        *fields,
        "    float4 fxlab_position : SV_POSITION;",
        "};",
        f"// {'a full-screen pass: Graphics.Blit / Blitter draw a quad whose uv is fxlab v_uv' if fullscreen else 'a mesh pass: world-space varyings as fxlab/mesh.vert writes them'}",  # noqa: E501
        "fxlab_Varyings fxlab_vert(fxlab_Attributes v)",
        "{",
        "    fxlab_Varyings o;",
        "    float4 world = mul(unity_ObjectToWorld, float4(v.vertex.xyz, 1.0));",
        f"    o.fxlab_position = {position};",
        *writes,
        "    return o;",
        "}",
    ])  # fmt: skip


def _state(p: PassSpec) -> list[str]:
    depth_on = p.depth.test if p.depth.test is not None else p.depth_write is not None
    lines = [f"Cull {CULL.get(p.cull, 'Off')}"]
    if depth_on:
        lines.append(f"ZTest {ZTEST.get(p.depth.func, 'LEqual')}")
    else:
        lines.append("ZTest Always")
    lines.append(f"ZWrite {'On' if depth_on and p.depth.write and p.depth_write is not None else 'Off'}")
    if p.blend is not None:
        b = p.blend
        f = BLEND_FACTOR.get
        lines.append(f"Blend {f(b.src, 'One')} {f(b.dst, 'Zero')}, {f(b.src_alpha, 'One')} {f(b.dst_alpha, 'Zero')}")
        lines.append(f"BlendOp {BLEND_OP.get(b.op, 'Add')}, {BLEND_OP.get(b.op_alpha, 'Add')}")
    if p.color_mask != (True, True, True, True):
        mask = "".join(c for c, on in zip("RGBA", p.color_mask, strict=True) if on) or "0"
        lines.append(f"ColorMask {mask}")
    if p.polygon_offset is not None:
        lines.append(f"Offset {p.polygon_offset[0]}, {p.polygon_offset[1]}")
    if p.alpha_to_coverage:
        lines.append("AlphaToMask On")  # effective where the camera's target has MSAA
    return lines


def _hlsl_type(spec: ParamSpec) -> str:
    """The HLSL declaration type of a parameter no pass's code declares (so SPIRV-Cross wrote none)."""
    t = spec.glsl
    if t.is_matrix:
        return f"float{t.columns}x{t.components // t.columns}"
    if t.base == "bool":  # a bool is a [Toggle] float; a bvec has no material slot and stays bool
        return "float" if t.components == 1 else f"bool{t.components}"
    base = {"int": "int", "uint": "uint"}.get(t.base, "float")
    return base if t.components == 1 else f"{base}{t.components}"


def per_material_block(job: ExportJob, programs: list[tuple[PassSpec, str]]) -> tuple[str, list[str]]:
    """The `UnityPerMaterial` cbuffer every Pass declares (the SRP Batcher needs one layout in all of
    them) and the parameters in it. Every parameter that is not a texture goes in, in one order, with the
    type SPIRV-Cross gave it; loose initialisers are dropped (Unity feeds uniforms from the material)."""
    decls: dict[str, str] = {}
    for _p, text in programs:
        for m in _DECL.finditer(text):
            decls.setdefault(m.group(2), f"{m.group(1)} {m.group(2)}{m.group(3) or ''}")
    names: list[str] = []
    lines = ["CBUFFER_START(UnityPerMaterial)"]
    for spec in job.params():
        if spec.glsl.is_sampler:
            continue
        size = f"[{spec.array_size}]" if spec.array_size else ""
        lines.append(f"    {decls.get(spec.name, f'{_hlsl_type(spec)} {spec.name}{size}')};")
        names.append(spec.name)
    lines.append("CBUFFER_END")
    return "\n".join(lines), names


def _into_block(program: str, block: str, names: list[str]) -> str:
    """A Pass's HLSL with its loose parameter uniforms replaced by the shared cbuffer."""
    wanted = set(names)
    program = _DECL.sub(lambda m: "" if m.group(2) in wanted else m.group(0), program)
    return f"{block}\n\n{program}"


def _drawn_by_engine(passes: list[PassSpec]) -> str:
    if not passes:
        return ""
    meshes = [p.name for p in passes if p.draw.kind == "meshes"]
    return meshes[-1] if meshes else passes[-1].name


def unity_pass_names(effect: Effect) -> list[str]:
    """The passes that become Passes of the Unity shader, in order (a Pass's index is its place here):
    every pass but those with a geometry stage."""
    return [p.name for p in effect.spec.passes if "geometry" not in effect.sources[p.name].stages()]


def unity_passes(job: ExportJob) -> UnityPasses:
    """Both SubShaders, each with one Pass per fxlab pass that cross-compiles."""
    out = UnityPasses()
    programs: list[tuple[PassSpec, str]] = []
    reach = set(unity_pass_names(job.effect))
    for p in job.effect.spec.passes:
        where = f"pass '{p.name}'"
        stages = job.effect.sources[p.name].stages()
        if p.name not in reach:
            out.unsupported.append(f"{where}: a geometry shader (SPIRV-Cross writes no HLSL geometry stage); "
                                   "no Unity pass")  # fmt: skip
            continue
        hlsl, inputs = _fragment(cross_compile(stages["fragment"].text, "fragment", where).hlsl, where, out)
        own = _needs_own_vertex(p, inputs)
        if p.vertex is not None and p.vertex not in BUILTIN_VERTEX and not own:
            out.notes.append(f"{where}: its vertex shader '{p.vertex}' is not translated; Unity's vertex stage "
                             "provides fxlab/mesh.vert's varyings")  # fmt: skip
        if own:
            if p.draw.instances > UNITY_MAX_INSTANCES:
                out.unsupported.append(f"{where}: {p.draw.instances} instances; Unity draws at most "
                                       f"{UNITY_MAX_INSTANCES} in one DrawMeshInstanced call")  # fmt: skip
            compiled = cross_compile(stages["vertex"].text, "vertex", where).hlsl
            vertex = _cross_compiled_vertex(compiled, inputs, where, out)
            hlsl = _declared_once(hlsl, vertex)
        else:
            vertex = _vertex(inputs, p.draw.kind != "meshes", where, out)
        programs.append((p, f"{vertex}\n\n{hlsl.strip()}"))
    if len(job.effect.spec.passes) > 1:
        out.notes.append("a multi-pass graph: each pass is a Pass of the shader; <Effect>FxlabGraph.cs runs them in "
                         "graph order with their targets (docs/export.md)")  # fmt: skip
    out.names = [p.name for p, _ in programs]
    block, in_block = per_material_block(job, programs)
    programs = [(p, _into_block(text, block, in_block)) for p, text in programs]
    auto = _drawn_by_engine([p for p, _ in programs])
    blocks: list[str] = []
    for pipeline, (tags, include, light_mode) in PIPELINES.items():
        blocks += [f"    // {pipeline} render pipeline", "    SubShader", "    {", f"        {tags}"]
        for p, program in programs:
            mode = light_mode if p.name == auto else f"fxlab_{p.name}"
            pass_tags = f'        Tags {{ "LightMode" = "{mode}" }}' if mode else ""
            blocks += ["        Pass", "        {", f'            Name "{p.name}"']
            blocks += [f"    {pass_tags}"] if pass_tags else []
            blocks += [f"            {s}" for s in _state(p)]
            blocks += ["            HLSLPROGRAM", "            #pragma vertex fxlab_vert",
                       "            #pragma fragment fxlab_frag", "            #pragma target 3.5",
                       f"            {include}"]  # fmt: skip
            blocks += [f"            {ln}" if ln else "" for ln in program.splitlines()]
            blocks += ["            ENDHLSL", "        }"]
        blocks.append("    }")
    out.text = "\n".join(blocks)
    return out


__all__ = ["UNITY_BUILTINS", "UnityPasses", "unity_pass_names", "unity_passes"]
