# Test graph: an environment cube made from an HDRI file (generator: equirect), looked up at
# given directions and a given mip level, so the uploaded prefiltered chain can be read back.
#   dirs: rgba32f directions, one per output pixel (written by the test as dirs.npy)
name: envprobe
description: "test: HDRI environment cube and its mip levels"
resources:
  dirs:   {format: rgba32f, file: dirs.npy, filter: nearest}
  env:    {kind: cube, format: rgba16f, generator: equirect, mipmaps: true, args: {file: sky.exr, size: 32}}
  output: {format: rgba32f, size: [192, 32]}
passes:
  - name: probe
    fragment: probe.frag
    reads: {u_dirs: dirs, u_env: env}
    writes: [output]
