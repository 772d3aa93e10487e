// Declarations of the Unity API that fxlab's generated C# calls, with the signatures of Unity's
// scripting reference (2021.3 LTS; URP 12): the tests compile the generated scripts against them
// with Mono's C# compiler. They hold no rendering: CommandBuffer, Material and RenderTexture write
// each call to UnityStub.Log, so a test can run a generated graph and read what it would draw.
using System;
using System.Collections.Generic;

public static class UnityStub
{
    public static readonly List<string> Log = new List<string>();
}

namespace UnityEngine
{
    public class Object
    {
        public string name { get; set; }
        public static void DestroyImmediate(Object obj) { UnityStub.Log.Add("destroy " + obj.name); }
    }
    public class ScriptableObject : Object { }
    public class Component : Object
    {
        public virtual T GetComponent<T>() where T : Component { return default(T); }
    }
    public class Behaviour : Component { public bool enabled { get; set; } }
    public class MonoBehaviour : Behaviour { }
    public sealed class Camera : Behaviour
    {
        public int pixelWidth { get; set; }
        public int pixelHeight { get; set; }
        public float fieldOfView { get; set; }
        public float aspect { get; set; }
        public float nearClipPlane { get; set; }
        public float farClipPlane { get; set; }
        public Matrix4x4 worldToCameraMatrix { get; set; }
        public Matrix4x4 projectionMatrix { get; set; }
        public void AddCommandBuffer(Rendering.CameraEvent evt, Rendering.CommandBuffer buffer) { }
        public void RemoveCommandBuffer(Rendering.CameraEvent evt, Rendering.CommandBuffer buffer) { }
    }
    public class Renderer : Component
    {
        public Matrix4x4 localToWorldMatrix { get { return Matrix4x4.identity; } }
        // a renderer of the tests stands on a GameObject with a MeshFilter whose mesh has its name
        public override T GetComponent<T>()
        {
            if (typeof(T) == typeof(MeshFilter)) return new MeshFilter { sharedMesh = new Mesh { name = name } } as T;
            return default(T);
        }
    }
    public sealed class MeshFilter : Component
    {
        public Mesh sharedMesh { get; set; }
    }
    public class Texture : Object
    {
        public FilterMode filterMode { get; set; }
        public TextureWrapMode wrapMode { get; set; }
    }
    public class RenderTexture : Texture
    {
        readonly RenderTextureDescriptor desc;
        public RenderTexture(RenderTextureDescriptor desc) { this.desc = desc; }
        public bool Create()
        {
            UnityStub.Log.Add(string.Format("alloc {0} {1}x{2} {3} depth={4} {5} volume={6} mips={7} {8} {9}", name,
                desc.width, desc.height, desc.colorFormat, desc.depthBufferBits, desc.dimension, desc.volumeDepth,
                desc.useMipMap ? 1 : 0, filterMode, wrapMode));
            return true;
        }
        public void Release() { }
    }
    public struct RenderTextureDescriptor
    {
        public RenderTextureDescriptor(int width, int height, RenderTextureFormat colorFormat, int depthBufferBits)
            : this()
        {
            this.width = width; this.height = height; this.colorFormat = colorFormat;
            this.depthBufferBits = depthBufferBits; volumeDepth = 1; msaaSamples = 1;
        }
        public int width { get; set; }
        public int height { get; set; }
        public int msaaSamples { get; set; }
        public int volumeDepth { get; set; }
        public RenderTextureFormat colorFormat { get; set; }
        public int depthBufferBits { get; set; }
        public Rendering.TextureDimension dimension { get; set; }
        public bool useMipMap { get; set; }
        public bool autoGenerateMips { get; set; }
        public bool sRGB { get; set; }
    }
    public enum RenderTextureFormat { ARGB32 = 0, Depth = 1, ARGBHalf = 2, ARGBFloat = 11, RFloat = 14, RGFloat = 12,
                                      RGHalf = 13, RHalf = 15, R8 = 16, RG16 = 25 }
    public enum FilterMode { Point = 0, Bilinear = 1, Trilinear = 2 }
    public enum TextureWrapMode { Repeat = 0, Clamp = 1, Mirror = 2, MirrorOnce = 3 }
    public enum CubemapFace { Unknown = -1, PositiveX = 0, NegativeX = 1, PositiveY = 2, NegativeY = 3,
                              PositiveZ = 4, NegativeZ = 5 }
    public class Material : Object
    {
        readonly Dictionary<string, float> floats = new Dictionary<string, float>();
        readonly Dictionary<string, Vector4> vectors = new Dictionary<string, Vector4>();
        public Material(Material source)
        {
            name = source.name;
            CopyPropertiesFromMaterial(source);
        }
        public Material(Shader shader) { }
        public bool enableInstancing { get; set; }
        public void CopyPropertiesFromMaterial(Material mat)
        {
            foreach (var kv in mat.floats) floats[kv.Key] = kv.Value;
            foreach (var kv in mat.vectors) vectors[kv.Key] = kv.Value;
        }
        public void SetTexture(string name, Texture value)
        {
            UnityStub.Log.Add("bind " + this.name + " " + name + " " + (value == null ? "null" : value.name));
        }
        public void SetFloat(string name, float value) { floats[name] = value; }
        public float GetFloat(string name) { float v; return floats.TryGetValue(name, out v) ? v : 0f; }
        public void SetVector(string name, Vector4 value) { vectors[name] = value; }
        public Vector4 GetVector(string name) { Vector4 v; return vectors.TryGetValue(name, out v) ? v : Vector4.zero; }
    }
    public class Shader : Object { }
    public sealed class MaterialPropertyBlock { }
    public sealed class Mesh : Object
    {
        public Vector3[] vertices { get; set; }
        public Vector2[] uv { get; set; }
        public int[] triangles { get; set; }
    }
    public struct Color
    {
        public float r, g, b, a;
        public Color(float r, float g, float b, float a) { this.r = r; this.g = g; this.b = b; this.a = a; }
        public override string ToString() { return string.Format("({0}, {1}, {2}, {3})", r, g, b, a); }
    }
    public struct Vector2
    {
        public float x, y;
        public Vector2(float x, float y) { this.x = x; this.y = y; }
    }
    public struct Vector3
    {
        public float x, y, z;
        public Vector3(float x, float y, float z) { this.x = x; this.y = y; this.z = z; }
        public static Vector3 zero { get { return new Vector3(0f, 0f, 0f); } }
        public static Vector3 Cross(Vector3 a, Vector3 b)
        {
            return new Vector3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
        }
        public static float Dot(Vector3 a, Vector3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
        public static implicit operator Vector3(Vector4 v) { return new Vector3(v.x, v.y, v.z); }
        public override string ToString() { return string.Format("({0}, {1}, {2})", x, y, z); }
    }
    public struct Vector4
    {
        public float x, y, z, w;
        public Vector4(float x, float y, float z, float w) { this.x = x; this.y = y; this.z = z; this.w = w; }
        public static Vector4 zero { get { return new Vector4(0f, 0f, 0f, 0f); } }
    }
    public struct Matrix4x4
    {
        public float[] rows;
        public static Matrix4x4 identity { get { return new Matrix4x4 { rows = new float[16] }; } }
        public Matrix4x4 inverse { get { return this; } }
        public void SetRow(int index, Vector4 row)
        {
            if (rows == null) rows = new float[16];
            rows[index * 4] = row.x; rows[index * 4 + 1] = row.y; rows[index * 4 + 2] = row.z; rows[index * 4 + 3] = row.w;
        }
        public static Matrix4x4 Perspective(float fov, float aspect, float zNear, float zFar)
        {
            UnityStub.Log.Add(string.Format("perspective {0} {1} {2} {3}", fov, aspect, zNear, zFar));
            return identity;
        }
        public static Matrix4x4 operator *(Matrix4x4 a, Matrix4x4 b) { return a; }
        public override string ToString()
        {
            return rows == null ? "matrix" : string.Join(",", Array.ConvertAll(rows, r => r.ToString("0.###")));
        }
    }
    public struct Rect
    {
        public float x, y, width, height;
        public Rect(float x, float y, float width, float height)
        {
            this.x = x; this.y = y; this.width = width; this.height = height;
        }
    }
    public static class Mathf
    {
        public static int Max(int a, int b) { return a > b ? a : b; }
        public static int RoundToInt(float f) { return (int)Math.Round(f); }
    }
    public static class GL
    {
        public static Matrix4x4 GetGPUProjectionMatrix(Matrix4x4 proj, bool renderIntoTexture) { return proj; }
    }
    public static class Debug
    {
        public static void LogWarning(object message) { UnityStub.Log.Add("warning " + message); }
    }
    [AttributeUsage(AttributeTargets.Field)]
    public class TooltipAttribute : Attribute { public TooltipAttribute(string tooltip) { } }
    [AttributeUsage(AttributeTargets.Class)]
    public sealed class ExecuteAlways : Attribute { }
    [AttributeUsage(AttributeTargets.Class, AllowMultiple = true)]
    public sealed class RequireComponent : Attribute { public RequireComponent(Type requiredComponent) { } }
}

namespace UnityEngine.Rendering
{
    public enum BuiltinRenderTextureType { None = 0, CurrentActive = 1, CameraTarget = 2 }
    public enum CameraEvent { BeforeImageEffects = 18 }
    public enum TextureDimension { Unknown = -1, None = 0, Any = 1, Tex2D = 2, Tex3D = 3, Cube = 4, Tex2DArray = 5,
                                   CubeArray = 6 }
    public struct RenderTargetIdentifier
    {
        readonly string id;
        public RenderTargetIdentifier(BuiltinRenderTextureType type) { id = type.ToString(); }
        public RenderTargetIdentifier(Texture tex) { id = tex == null ? "null" : tex.name; }
        public static implicit operator RenderTargetIdentifier(Texture tex) { return new RenderTargetIdentifier(tex); }
        public static implicit operator RenderTargetIdentifier(BuiltinRenderTextureType type)
        {
            return new RenderTargetIdentifier(type);
        }
        public override string ToString() { return id; }
    }
    public class CommandBuffer
    {
        public string name { get; set; }
        static void Add(string entry) { UnityStub.Log.Add(entry); }
        public void Clear() { }
        public void SetRenderTarget(RenderTargetIdentifier rt) { Add("target " + rt + " | -"); }
        public void SetRenderTarget(RenderTargetIdentifier color, RenderTargetIdentifier depth)
        {
            Add("target " + color + " | " + depth);
        }
        public void SetRenderTarget(RenderTargetIdentifier[] colors, RenderTargetIdentifier depth)
        {
            Add("target " + string.Join(",", Array.ConvertAll(colors, c => c.ToString())) + " | " + depth);
        }
        public void SetRenderTarget(RenderTargetIdentifier rt, int mipLevel, CubemapFace cubemapFace, int depthSlice)
        {
            Add(string.Format("target {0} | - face={1} slice={2}", rt, (int)cubemapFace, depthSlice));
        }
        public void SetRenderTarget(RenderTargetIdentifier color, RenderTargetIdentifier depth, int mipLevel,
                                    CubemapFace cubemapFace, int depthSlice)
        {
            Add(string.Format("target {0} | {1} face={2} slice={3}", color, depth, (int)cubemapFace, depthSlice));
        }
        public void ClearRenderTarget(bool clearDepth, bool clearColor, Color backgroundColor, float depth = 1f)
        {
            Add(string.Format("clear depth={0} color={1} {2} {3}", clearDepth ? 1 : 0, clearColor ? 1 : 0,
                backgroundColor, depth));
        }
        public void SetViewProjectionMatrices(Matrix4x4 view, Matrix4x4 proj) { Add("matrices " + view); }
        public void SetViewport(Rect pixelRect)
        {
            Add(string.Format("viewport {0} {1} {2} {3}", pixelRect.x, pixelRect.y, pixelRect.width, pixelRect.height));
        }
        public void SetGlobalInt(string name, int value) { Add("global " + name + " " + value); }
        public void DrawMesh(Mesh mesh, Matrix4x4 matrix, Material material, int submeshIndex, int shaderPass)
        {
            Add("draw quad " + material.name + " pass=" + shaderPass);
        }
        // Unity: with Material.enableInstancing false the command logs an error and draws nothing
        public void DrawMeshInstanced(Mesh mesh, int submeshIndex, Material material, int shaderPass,
                                      Matrix4x4[] matrices, int count, MaterialPropertyBlock properties)
        {
            if (!material.enableInstancing) { Add("error " + material.name + ": enableInstancing is false"); return; }
            Add(string.Format("draw {0} {1} pass={2} instances={3}", mesh.name, material.name, shaderPass, count));
        }
        public void DrawMeshInstanced(Mesh mesh, int submeshIndex, Material material, int shaderPass,
                                      Matrix4x4[] matrices, int count)
        {
            DrawMeshInstanced(mesh, submeshIndex, material, shaderPass, matrices, count, null);
        }
        public void DrawMeshInstanced(Mesh mesh, int submeshIndex, Material material, int shaderPass,
                                      Matrix4x4[] matrices)
        {
            DrawMeshInstanced(mesh, submeshIndex, material, shaderPass, matrices, matrices.Length, null);
        }
        public void DrawRenderer(Renderer renderer, Material material, int submeshIndex, int shaderPass)
        {
            Add("draw " + renderer.name + " " + material.name + " pass=" + shaderPass);
        }
        public void Blit(Texture source, RenderTargetIdentifier dest) { Add("blit " + source.name + " " + dest); }
    }
    public struct ScriptableRenderContext
    {
        public void ExecuteCommandBuffer(CommandBuffer commandBuffer) { }
    }
    public static class CommandBufferPool
    {
        public static CommandBuffer Get(string name) { return new CommandBuffer { name = name }; }
        public static void Release(CommandBuffer buffer) { }
    }
}

namespace UnityEngine.Rendering.Universal
{
    public enum RenderPassEvent { BeforeRenderingPostProcessing = 550, AfterRenderingPostProcessing = 600 }
    public abstract class ScriptableRenderPass
    {
        public RenderPassEvent renderPassEvent { get; set; }
        public abstract void Execute(ScriptableRenderContext context, ref RenderingData renderingData);
    }
    public abstract class ScriptableRenderer
    {
        public RenderTargetIdentifier cameraColorTarget { get { return new RenderTargetIdentifier(BuiltinRenderTextureType.CameraTarget); } }
        public void EnqueuePass(ScriptableRenderPass pass) { }
    }
    public struct CameraData
    {
        public Camera camera;
        public ScriptableRenderer renderer;
    }
    public struct RenderingData
    {
        public CameraData cameraData;
    }
    public abstract class ScriptableRendererFeature : ScriptableObject
    {
        public abstract void Create();
        public abstract void AddRenderPasses(ScriptableRenderer renderer, ref RenderingData renderingData);
    }
}
