"""The C# that runs a multi-pass graph in Unity: `<Effect>FxlabGraph.cs` and `<Effect>FxlabFeature.cs`.

A multi-pass effect's passes are Passes of one shader (fxlab.export.unity_shader); something has
to allocate the targets effect.yaml declares and draw the Passes in graph order with each pass's
textures bound. fxlab writes that script rather than documenting it:

- `<Effect>FxlabGraph.cs` (UnityEngine only): class `<Effect>FxlabGraph`, a MonoBehaviour to put
  on the camera. Its fields take the material, a Renderer for each mesh the graph draws and a
  texture for each file or generated input. `Record(cmd, camera, target)` allocates the render
  textures (size, format, depth bits, cube / 3D / array dimension, mipmaps, filter, wrap) and
  records every planned pass in execution order: its targets (a cube target's six faces with
  fxlab's face matrices, an array layer, a viewport), the clears fxlab's plan resolves, the
  pass's own copy of the material with its `reads` bound, `enabled_by` from the material's
  toggle, `repeat`, then a full-screen quad or `DrawRenderer` per mesh with the Pass index (an
  instanced pass: one `DrawMeshInstanced` of N copies per mesh, placed by its Pass's vertex stage);
  a pass whose shaders read u_meshIndex gets it before each mesh's draw (`SetGlobalInt`, as the
  cube passes get u_face), the mesh's place in its draw list as fxlab's renderer sets it.
  The last step copies the graph's output to the camera target. In the Built-in pipeline the
  component adds its command buffer to the camera (CameraEvent.BeforeImageEffects).
- `<Effect>FxlabFeature.cs` (needs URP, Unity 2021.3-2022.3 `Execute` API): a
  ScriptableRendererFeature that records the same graph from the camera's component. Delete the
  file in a project without URP.

A full-screen pass draws a quad through the inverse of the camera's GPU view-projection, so its
clip position is the quad's and the camera matrices (u_viewInverse, u_projectionInverse) stay the
camera's, as fxlab's full-screen passes expect.
"""

from __future__ import annotations

import re

from fxlab.export.common import ExportJob, number_text
from fxlab.graph.compile import compile_plan
from fxlab.graph.plan import Plan, PlannedPass
from fxlab.graph.spec import ResourceSpec, condition_param
from fxlab.scene.camera import CUBE_FACE_FORWARD_UP

FORMATS = {"r8": "R8", "rg8": "RG16", "rgba8": "ARGB32", "r16f": "RHalf", "rg16f": "RGHalf", "rgba16f": "ARGBHalf",
           "r32f": "RFloat", "rg32f": "RGFloat", "rgba32f": "ARGBFloat"}  # fmt: skip
DEPTH_BITS = {"depth24": 24, "depth32f": 32}
DIMENSION = {"2d": "Tex2D", "depth": "Tex2D", "cube": "Cube", "depth_cube": "Cube", "3d": "Tex3D",
             "2d_array": "Tex2DArray", "depth_array": "Tex2DArray"}  # fmt: skip
WRAP = {"clamp": "Clamp", "repeat": "Repeat", "mirror": "Mirror"}
_IDENT = re.compile(r"[^A-Za-z0-9_]")


def ident(name: str) -> str:
    """A C# identifier for an fxlab name (`dof.far` -> `dof_far`)."""
    return _IDENT.sub("_", name)


def class_name(effect: str) -> str:
    return "".join(part[:1].upper() + part[1:] for part in re.split(r"[^A-Za-z0-9]+", effect) if part) + "FxlabGraph"


def feature_name(graph_class: str) -> str:
    return graph_class.replace("FxlabGraph", "FxlabFeature")


def _float(x: float) -> str:
    return f"{number_text(float(x))}f"


def _colour(c: tuple[float, ...]) -> str:
    return f"new Color({', '.join(_float(v) for v in c)})"


def _alloc(res: ResourceSpec) -> list[str]:
    """C# lines that (re)allocate one render texture for width x height (the camera's pixels)."""
    name = ident(res.name)
    if res.size.absolute is not None:
        w, h = res.size.absolute[0], res.size.absolute[1]
        size = f"{w}, {h}"
    else:
        f = res.size.factor if res.size.factor is not None else 1.0
        size = f"Scaled(width, {_float(f)}), Scaled(height, {_float(f)})"
    if res.is_depth:
        fmt, bits = "RenderTextureFormat.Depth", DEPTH_BITS.get(res.format, 24)
    else:
        fmt, bits = f"RenderTextureFormat.{FORMATS.get(res.format, 'ARGBHalf')}", 0
    dims = res.size.absolute[2] if res.size.absolute is not None and len(res.size.absolute) > 2 else res.layers
    lines = [
        f'        {name} = Target({name}, "{res.name}", {size}, {fmt}, {bits}, '
        f"TextureDimension.{DIMENSION.get(res.kind, 'Tex2D')}, {dims}, {str(res.mipmaps).lower()}, "
        f"FilterMode.{'Point' if res.filter == 'nearest' else 'Bilinear'}, "
        f"TextureWrapMode.{WRAP.get(res.wrap, 'Clamp')});",
    ]
    return lines


def _condition(condition: str | None) -> str | None:
    """The C# test of an `enabled_by` condition on the material's toggle (a [Toggle] float)."""
    if not condition:
        return None
    name = condition_param(condition)
    test = f'material.GetFloat("{name}") != 0f'
    return f"!({test})" if condition.startswith("!") else test


def _plane(value: float | str | None, fallback: str) -> str:
    if value is None:
        return fallback
    if isinstance(value, str):
        return f'material.GetFloat("{value}")'
    return _float(value)


class _Writer:
    """Builds the Record method pass by pass."""

    def __init__(self, job: ExportJob, plan: Plan, pass_index: dict[str, int], inputs: dict[str, str]) -> None:
        self.job, self.plan, self.pass_index, self.inputs = job, plan, pass_index, inputs
        self.lines: list[str] = []
        self.skipped: list[str] = []

    def add_pass(self, planned: PlannedPass) -> None:
        p = planned.spec
        index = self.pass_index.get(p.name)
        out = self.lines
        what = f"meshes {', '.join(p.draw.meshes)}" if p.draw.kind == "meshes" else "full screen"
        if p.draw.instances > 1:
            what += f", {p.draw.instances} instances each"
        out.append(f"        // pass '{p.name}' ({what}) -> {', '.join(p.writes) or 'nothing'}")
        if index is None:
            self.skipped.append(p.name)
            out.append(f'        Debug.LogWarning("fxlab: pass \'{p.name}\' has no Unity Pass (a geometry shader); '
                       'skipped");')  # fmt: skip
            return
        cond = _condition(p.enabled_by)
        indent = "        "
        if cond is not None:
            out.append(f"        if ({cond})")
            out.append("        {")
            indent = "            "
        mat = f"passMaterials[{index}]"
        out.append(f"{indent}{mat}.CopyPropertiesFromMaterial(material);")
        for uniform, res in p.reads:
            if res in self.inputs:  # an unassigned input keeps the material's own texture
                tex = self.inputs[res]
                out.append(f'{indent}if ({tex} != null) {mat}.SetTexture("{uniform}", {tex});')
            else:
                out.append(f'{indent}{mat}.SetTexture("{uniform}", {ident(res)});')
        colors = ", ".join(f"{ident(r)}" for r in p.color_writes)
        depth = ident(p.depth_write) if p.depth_write is not None else "null"
        clear = planned.clear
        clear_color = clear.color is not None and bool(set(planned.clear_targets) & set(p.color_writes))
        clear_depth = clear.depth is not None and p.depth_write is not None and p.depth_write in planned.clear_targets
        proj = "camera.projectionMatrix"
        if p.camera_near is not None or p.camera_far is not None:
            near = _plane(p.camera_near, "camera.nearClipPlane")
            far = _plane(p.camera_far, "camera.farClipPlane")
            proj = f"Matrix4x4.Perspective(camera.fieldOfView, camera.aspect, {near}, {far})"
        faces = planned.faces if planned.target_kind == "cube" else ()
        layer = p.layer if p.layer is not None else -1
        repeat = max(1, p.repeat)
        face_list = "new int[] { " + ", ".join(str(f) for f in faces) + " }" if faces else "NoFaces"
        origin = "Vector3.zero"
        if p.cube_origin_param is not None:
            origin = f'(Vector3)material.GetVector("{p.cube_origin_param}")'
        elif p.cube_origin is not None:
            origin = f"new Vector3({', '.join(_float(c) for c in p.cube_origin)})"
        viewport = "null"
        if p.viewport is not None:
            x, y, w, h = p.viewport
            viewport = f"new Rect({x}, {y}, {w}, {h})"
        out.append(f"{indent}Targets(cmd, new RenderTexture[] {{ {colors} }}, {depth});")
        out.append(f"{indent}RunPass(cmd, camera, {mat}, {index}, new RenderTexture[] {{ {colors} }}, {depth}, "
                   f"{str(clear_color).lower()}, {_colour(clear.color or (0.0, 0.0, 0.0, 0.0))}, "
                   f"{str(clear_depth).lower()}, {_float(clear.depth if clear.depth is not None else 1.0)}, "
                   f"{face_list}, {origin}, {_float(p.cube_near)}, {_float(p.cube_far)}, {layer}, {viewport}, "
                   f"{proj}, {repeat}, {self.renderers(p.draw.meshes)}, {p.draw.instances}, "
                   f"{str(reads_mesh_index(self.job, p.name)).lower()});")  # fmt: skip
        if cond is not None:
            out.append("        }")

    def renderers(self, meshes: tuple[str, ...]) -> str:
        if not meshes:
            return "null"
        return "new Renderer[] { " + ", ".join(f"mesh_{ident(m)}" for m in meshes) + " }"


def reads_mesh_index(job: ExportJob, pass_name: str) -> bool:
    """Whether a pass's shaders declare u_meshIndex, which the script then sets before each mesh draw."""
    return any(d.name == "u_meshIndex" for d in job.effect.uniforms.get(pass_name, []))


def graph_script(job: ExportJob, pass_names: list[str]) -> tuple[str, str, list[str]]:
    """(<Effect>FxlabGraph.cs, <Effect>FxlabFeature.cs, notes) for the job's graph."""
    effect = job.effect
    plan = compile_plan(effect.spec, effect.shader_interfaces(), effect.bool_params())
    cls = class_name(effect.name)
    pass_index = {n: i for i, n in enumerate(pass_names)}
    targets = [r for r in plan.resources.values() if not r.is_input]
    input_res = [r for r in plan.resources.values() if r.is_input]
    inputs = {r.name: f"input_{ident(r.name)}" for r in input_res}
    writer = _Writer(job, plan, pass_index, inputs)
    for planned in plan.passes:
        writer.add_pass(planned)
    notes: list[str] = []
    if writer.skipped:
        notes.append(f"the Unity graph script skips {', '.join(writer.skipped)} (no Unity Pass), with a warning")
    pingpong = sorted(plan.pingpong)
    if pingpong:
        notes.append(f"the Unity graph script draws repeated passes into one texture ({', '.join(pingpong)}); "
                     "fxlab ping-pongs two")  # fmt: skip
    meshes = sorted({m for p in plan.passes for m in p.spec.draw.meshes})
    fields = ["    [Tooltip(\"The material made from the exported shader (EFFECT_PRESET.mat)\")]",
              "    public Material material;"]  # fmt: skip
    for m in meshes:
        fields.append(f'    [Tooltip("The renderer drawn for fxlab mesh \'{m}\'")] public Renderer mesh_{ident(m)};')
    for r in input_res:
        src = f"file {', '.join(r.file)}" if r.file else f"fxlab generator '{r.generator}': bake or assign one"
        fields.append(f'    [Tooltip("Input \'{r.name}\' ({src})")] public Texture {inputs[r.name]};')
    alloc = [line for r in targets for line in _alloc(r)]
    declare = [f"    RenderTexture {ident(r.name)};" for r in targets]
    release = [f"        Release(ref {ident(r.name)});" for r in targets]
    faces = ", ".join(f"new Vector3({', '.join(_float(c) for c in f)})" for f, _ in CUBE_FACE_FORWARD_UP)
    ups = ", ".join(f"new Vector3({', '.join(_float(c) for c in u)})" for _, u in CUBE_FACE_FORWARD_UP)
    output = ident(plan.output)
    text = "\n".join([
        f"// Generated by fxlab export from effect '{effect.name}': runs its {len(plan.passes)} passes in graph",
        "// order with the targets effect.yaml declares. Put the component on the camera and assign the",
        "// material, the renderers and the inputs. Built-in pipeline: it adds a command buffer to the camera.",
        f"// URP: also add the renderer feature {feature_name(cls)} to the renderer and untick builtInPipeline.",
        "// Unity 2021.3 LTS or later.",
        "using UnityEngine;",
        "using UnityEngine.Rendering;",
        "",
        "namespace Fxlab",
        "{",
        "[ExecuteAlways]",
        "[RequireComponent(typeof(Camera))]",
        f"public sealed class {cls} : MonoBehaviour",
        "{",
        *fields,
        "    [Tooltip(\"Off: the component only records for a URP renderer feature\")]",
        "    public bool builtInPipeline = true;",
        "",
        "    static readonly int[] NoFaces = new int[0];",
        f"    static readonly Vector3[] FaceForward = {{ {faces} }};",
        f"    static readonly Vector3[] FaceUp = {{ {ups} }};",
        f"    static readonly string[] PassNames = {{ {', '.join(chr(34) + n + chr(34) for n in pass_names)} }};",
        "    Material[] passMaterials;",
        "    Mesh quad;",
        "    CommandBuffer buffer;",
        "    Camera attached;",
        "    int width, height;",
        *declare,
        "",
        "    /// <summary>The graph's passes into `target` (the camera's colour target).</summary>",
        "    public void Record(CommandBuffer cmd, Camera camera, RenderTargetIdentifier target)",
        "    {",
        "        if (material == null) return;",
        "        Allocate(camera.pixelWidth, camera.pixelHeight);",
        *writer.lines,
        f"        cmd.Blit({output}, target);",
        "        cmd.SetViewProjectionMatrices(camera.worldToCameraMatrix, camera.projectionMatrix);",
        "    }",
        "",
        "    void Allocate(int w, int h)",
        "    {",
        "        if (passMaterials == null || passMaterials.Length != PassNames.Length)",
        "        {",
        "            passMaterials = new Material[PassNames.Length];",
        "            for (int i = 0; i < PassNames.Length; i++)",
        "                passMaterials[i] = new Material(material) { name = material.name + \"/\" + PassNames[i] };",
        "        }",
        "        if (quad == null) quad = FullScreenQuad();",
        "        if (w == width && h == height) return;",
        "        width = w;",
        "        height = h;",
        *alloc,
        "    }",
        "",
        "    static int Scaled(int pixels, float factor)",
        "    {",
        "        return Mathf.Max(1, Mathf.RoundToInt(pixels * factor));",
        "    }",
        "",
        "    static RenderTexture Target(RenderTexture old, string name, int w, int h, RenderTextureFormat format,",
        "                                int depthBits, TextureDimension dimension, int depth, bool mips,",
        "                                FilterMode filter, TextureWrapMode wrap)",
        "    {",
        "        if (old != null) { old.Release(); Object.DestroyImmediate(old); }",
        "        var desc = new RenderTextureDescriptor(w, h, format, depthBits);",
        "        desc.dimension = dimension;",
        "        desc.volumeDepth = depth;",
        "        desc.useMipMap = mips;",
        "        desc.autoGenerateMips = mips;",
        "        desc.sRGB = false;",
        "        var rt = new RenderTexture(desc) { name = \"fxlab \" + name, filterMode = filter, wrapMode = wrap };",
        "        rt.Create();",
        "        return rt;",
        "    }",
        "",
        "    static void Release(ref RenderTexture rt)",
        "    {",
        "        if (rt == null) return;",
        "        rt.Release();",
        "        Object.DestroyImmediate(rt);",
        "        rt = null;",
        "    }",
        "",
        "    static Mesh FullScreenQuad()",
        "    {",
        "        var mesh = new Mesh { name = \"fxlab full-screen quad\" };",
        "        mesh.vertices = new Vector3[] { new Vector3(-1f, -1f, 0f), new Vector3(1f, -1f, 0f),",
        "                                         new Vector3(1f, 1f, 0f), new Vector3(-1f, 1f, 0f) };",
        "        mesh.uv = new Vector2[] { new Vector2(0f, 0f), new Vector2(1f, 0f), new Vector2(1f, 1f),",
        "                                  new Vector2(0f, 1f) };",
        "        mesh.triangles = new int[] { 0, 2, 1, 0, 3, 2 };",
        "        return mesh;",
        "    }",
        "",
        "    /// <summary>Binds the colour targets and depth of a pass (a depth-only pass: the depth).</summary>",
        "    static void Targets(CommandBuffer cmd, RenderTexture[] colors, RenderTexture depth)",
        "    {",
        "        if (colors.Length == 0)",
        "            cmd.SetRenderTarget(depth);",
        "        else if (colors.Length == 1 && depth == null)",
        "            cmd.SetRenderTarget(colors[0]);",
        "        else if (colors.Length == 1)",
        "            cmd.SetRenderTarget(colors[0], depth);",
        "        else",
        "        {",
        "            var ids = new RenderTargetIdentifier[colors.Length];",
        "            for (int i = 0; i < colors.Length; i++) ids[i] = colors[i];",
        "            cmd.SetRenderTarget(ids, depth != null",
        "                ? new RenderTargetIdentifier(depth)",
        "                : new RenderTargetIdentifier(BuiltinRenderTextureType.None));",
        "        }",
        "    }",
        "",
        "    static Matrix4x4 FaceView(Vector3 origin, int face)",
        "    {",
        "        Vector3 f = FaceForward[face], u = FaceUp[face], s = Vector3.Cross(f, u);",
        "        var m = Matrix4x4.identity;",
        "        m.SetRow(0, new Vector4(s.x, s.y, s.z, -Vector3.Dot(s, origin)));",
        "        m.SetRow(1, new Vector4(u.x, u.y, u.z, -Vector3.Dot(u, origin)));",
        "        m.SetRow(2, new Vector4(-f.x, -f.y, -f.z, Vector3.Dot(f, origin)));",
        "        return m;",
        "    }",
        "",
        "    /// <summary>One pass: per cube face (or once) clear, matrices, then the quad or the renderers.</summary>",
        "    void RunPass(CommandBuffer cmd, Camera camera, Material mat, int pass, RenderTexture[] colors,",
        "                 RenderTexture depth, bool clearColor, Color color, bool clearDepth, float depthValue,",
        "                 int[] faces, Vector3 origin, float cubeNear, float cubeFar, int layer, Rect? viewport,",
        "                 Matrix4x4 cameraProjection, int repeat, Renderer[] renderers, int instances,",
        "                 bool meshIndex)",
        "    {",
        "        int count = faces.Length > 0 ? faces.Length : 1;",
        "        for (int i = 0; i < count; i++)",
        "        {",
        "            Matrix4x4 view = camera.worldToCameraMatrix;",
        "            Matrix4x4 proj = cameraProjection;",
        "            if (faces.Length > 0)",
        "            {",
        "                int face = faces[i];",
        "                if (depth != null && colors.Length > 0)",
        "                    cmd.SetRenderTarget(colors[0], depth, 0, (CubemapFace)face, 0);",
        "                else",
        "                    cmd.SetRenderTarget(colors.Length > 0 ? colors[0] : depth, 0, (CubemapFace)face, 0);",
        "                cmd.SetGlobalInt(\"u_face\", face);",
        "                view = FaceView(origin, face);",
        "                proj = Matrix4x4.Perspective(90f, 1f, cubeNear, cubeFar);",
        "            }",
        "            else if (layer >= 0 && depth != null && colors.Length > 0)",
        "                cmd.SetRenderTarget(colors[0], depth, 0, CubemapFace.Unknown, layer);",
        "            else if (layer >= 0)",
        "                cmd.SetRenderTarget(colors.Length > 0 ? colors[0] : depth, 0, CubemapFace.Unknown, layer);",
        "            if (viewport.HasValue) cmd.SetViewport(viewport.Value);",
        "            if (clearColor || clearDepth) cmd.ClearRenderTarget(clearDepth, clearColor, color, depthValue);",
        "            cmd.SetViewProjectionMatrices(view, proj);",
        "            for (int r = 0; r < repeat; r++)",
        "            {",
        "                if (renderers == null)",
        "                {",
        "                    var gpu = GL.GetGPUProjectionMatrix(proj, true) * view;",
        "                    cmd.DrawMesh(quad, gpu.inverse, mat, 0, pass);",
        "                }",
        "                else if (instances > 1)",
        "                    for (int m = 0; m < renderers.Length; m++)",
        "                    {",
        "                        var renderer = renderers[m];",
        "                        // one instanced draw per mesh: the Pass's vertex stage places copy",
        "                        // SV_InstanceID itself (fxlab's gl_InstanceID)",
        "                        var filter = renderer != null ? renderer.GetComponent<MeshFilter>() : null;",
        "                        if (filter == null || filter.sharedMesh == null) continue;",
        "                        mat.enableInstancing = true;",
        "                        var matrices = new Matrix4x4[instances];",
        "                        for (int k = 0; k < instances; k++) matrices[k] = renderer.localToWorldMatrix;",
        "                        if (meshIndex) cmd.SetGlobalInt(\"u_meshIndex\", m);",
        "                        cmd.DrawMeshInstanced(filter.sharedMesh, 0, mat, pass, matrices, instances);",
        "                    }",
        "                else",
        "                    for (int m = 0; m < renderers.Length; m++)",
        "                    {",
        "                        if (renderers[m] == null) continue;",
        "                        // fxlab's u_meshIndex: the mesh's place in draw.meshes (a missing one keeps its",
        "                        // place), set between the draws as the command buffer runs them",
        "                        if (meshIndex) cmd.SetGlobalInt(\"u_meshIndex\", m);",
        "                        cmd.DrawRenderer(renderers[m], mat, 0, pass);",
        "                    }",
        "            }",
        "        }",
        "    }",
        "",
        "    void OnEnable()",
        "    {",
        "        if (!builtInPipeline) return;",
        "        attached = GetComponent<Camera>();",
        f"        buffer = new CommandBuffer {{ name = \"fxlab {effect.name}\" }};",
        "        attached.AddCommandBuffer(CameraEvent.BeforeImageEffects, buffer);",
        "    }",
        "",
        "    void OnPreRender()",
        "    {",
        "        if (buffer == null) return;",
        "        buffer.Clear();",
        "        Record(buffer, attached, new RenderTargetIdentifier(BuiltinRenderTextureType.CameraTarget));",
        "    }",
        "",
        "    void OnDisable()",
        "    {",
        "        if (buffer != null && attached != null)",
        "            attached.RemoveCommandBuffer(CameraEvent.BeforeImageEffects, buffer);",
        "        buffer = null;",
        *release,
        "        width = height = 0;",
        "    }",
        "}",
        "}",
        "",
    ])  # fmt: skip
    feature = _urp_feature(effect.name, cls)
    return text, feature, notes


def _urp_feature(effect: str, cls: str) -> str:
    feature = feature_name(cls)
    return "\n".join([
        f"// Generated by fxlab export from effect '{effect}': a URP renderer feature that runs the graph",
        f"// of the {cls} component on the rendering camera (set its builtInPipeline off). Needs the",
        "// Universal Render Pipeline (Unity 2021.3-2022.3 Execute API); delete this file without URP.",
        "using UnityEngine;",
        "using UnityEngine.Rendering;",
        "using UnityEngine.Rendering.Universal;",
        "",
        "namespace Fxlab",
        "{",
        f"public sealed class {feature} : ScriptableRendererFeature",
        "{",
        "    public RenderPassEvent passEvent = RenderPassEvent.BeforeRenderingPostProcessing;",
        "    GraphPass pass;",
        "",
        "    sealed class GraphPass : ScriptableRenderPass",
        "    {",
        "        public override void Execute(ScriptableRenderContext context, ref RenderingData renderingData)",
        "        {",
        "            Camera camera = renderingData.cameraData.camera;",
        f"            var graph = camera.GetComponent<{cls}>();",
        "            if (graph == null || graph.builtInPipeline) return;",
        f"            CommandBuffer cmd = CommandBufferPool.Get(\"fxlab {effect}\");",
        "            graph.Record(cmd, camera, renderingData.cameraData.renderer.cameraColorTarget);",
        "            context.ExecuteCommandBuffer(cmd);",
        "            CommandBufferPool.Release(cmd);",
        "        }",
        "    }",
        "",
        "    public override void Create()",
        "    {",
        "        pass = new GraphPass { renderPassEvent = passEvent };",
        "    }",
        "",
        "    public override void AddRenderPasses(ScriptableRenderer renderer, ref RenderingData renderingData)",
        "    {",
        "        renderer.EnqueuePass(pass);",
        "    }",
        "}",
        "}",
        "",
    ])  # fmt: skip


__all__ = ["class_name", "feature_name", "graph_script", "ident", "reads_mesh_index"]
