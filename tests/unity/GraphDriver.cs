// Runs one generated fxlab graph component against the Unity declarations of UnityStubs.cs and
// prints what it recorded, one call a line. Usage: mono driver.exe CLASS WIDTH HEIGHT [NAME=VALUE...]
// (VALUE: a float the material holds, e.g. a [Toggle] for enabled_by).
using System;
using System.Globalization;
using System.Reflection;
using UnityEngine;
using UnityEngine.Rendering;

public static class GraphDriver
{
    public static int Main(string[] args)
    {
        CultureInfo.DefaultThreadCurrentCulture = CultureInfo.InvariantCulture;
        CultureInfo.CurrentCulture = CultureInfo.InvariantCulture;
        Type type = Type.GetType(args[0], true);
        object graph = Activator.CreateInstance(type);
        var material = new Material((Shader)null) { name = "material" };
        for (int i = 3; i < args.Length; i++)
        {
            string[] kv = args[i].Split('=');
            material.SetFloat(kv[0], float.Parse(kv[1], CultureInfo.InvariantCulture));
        }
        foreach (FieldInfo f in type.GetFields(BindingFlags.Public | BindingFlags.Instance))
        {
            if (f.FieldType == typeof(Material)) f.SetValue(graph, material);
            else if (f.FieldType == typeof(Renderer)) f.SetValue(graph, new Renderer { name = f.Name });
            else if (f.FieldType == typeof(Texture)) f.SetValue(graph, new Texture { name = f.Name });
        }
        var camera = new Camera { pixelWidth = int.Parse(args[1]), pixelHeight = int.Parse(args[2]),
                                  fieldOfView = 45f, aspect = 2f, nearClipPlane = 0.1f, farClipPlane = 100f };
        var record = type.GetMethod("Record");
        record.Invoke(graph, new object[] { new CommandBuffer(), camera,
                                            new RenderTargetIdentifier(BuiltinRenderTextureType.CameraTarget) });
        foreach (string line in UnityStub.Log) Console.WriteLine(line);
        return 0;
    }
}
