#!/usr/bin/env bash
# Prepares a fresh machine for fxlab: system GL/Xvfb packages and the Khronos shader tools
# (glslang-tools, spirv-cross) when root and missing,
# a virtual environment in .venv, and fxlab installed into it with its dev extra.
# Safe to run again: each step is skipped when already done.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

need_debs=()
have_lib() { ldconfig -p 2>/dev/null | grep -q "$1"; }
have_lib 'libEGL.so.1' || need_debs+=(libegl1)
have_lib 'libEGL_mesa.so.0' || need_debs+=(libegl-mesa0)
have_lib 'libGL.so.1' || need_debs+=(libgl1)
[ -e /usr/lib/x86_64-linux-gnu/dri/swrast_dri.so ] || [ -e /usr/lib/aarch64-linux-gnu/dri/swrast_dri.so ] \
  || ls /usr/lib/*/dri/swrast_dri.so >/dev/null 2>&1 || need_debs+=(libgl1-mesa-dri)
command -v Xvfb >/dev/null 2>&1 || need_debs+=(xvfb)
command -v xdotool >/dev/null 2>&1 || need_debs+=(xdotool)
python3 -c 'import ensurepip' >/dev/null 2>&1 || need_debs+=(python3-venv)
# the Khronos tools that cross-compile shaders for `fxlab export --to unity|godot` (docs/export.md)
command -v glslangValidator >/dev/null 2>&1 || need_debs+=(glslang-tools)
command -v spirv-cross >/dev/null 2>&1 || need_debs+=(spirv-cross)
# Mono's C# compiler: the tests compile the generated Unity render-pass scripts (docs/export.md)
command -v mcs >/dev/null 2>&1 || need_debs+=(mono-mcs)
# ... and Mono's runtime, which runs them against the Unity API declarations to record their passes
command -v mono >/dev/null 2>&1 || need_debs+=(mono-runtime)
# node and npm: the tests run the Khronos glTF validator (npm gltf-validator) on glTF exports
command -v node >/dev/null 2>&1 || need_debs+=(nodejs)
command -v npm >/dev/null 2>&1 || need_debs+=(npm)

if [ "${#need_debs[@]}" -gt 0 ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "fxlab setup: installing Debian packages: ${need_debs[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >/dev/null
    apt-get install -y -qq --no-install-recommends "${need_debs[@]}" >/dev/null
  else
    echo "fxlab setup: missing system packages (install them with your package manager): ${need_debs[*]}" >&2
  fi
fi

if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
stamp=.venv/.fxlab-installed
want="$(cat pyproject.toml | sha256sum | cut -c1-16)"
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
  .venv/bin/python -m pip install -q --upgrade pip >/dev/null 2>&1 || true
  echo "fxlab setup: installing fxlab and its dependencies into .venv"
  if ! .venv/bin/python -m pip install -q -e ".[dev]" > .venv/pip.log 2>&1; then
    cat .venv/pip.log >&2
    echo "fxlab setup: pip install failed (log above, also in .venv/pip.log)" >&2
    exit 1
  fi
  echo "$want" > "$stamp"
fi

# the Khronos glTF validator, for the glTF export tests (tests/unit/test_export_gltf.py)
validator=.venv/node/node_modules/gltf-validator/package.json
if [ ! -f "$validator" ] && command -v npm >/dev/null 2>&1; then
  echo "fxlab setup: installing the glTF validator (npm gltf-validator) into .venv/node"
  npm install --prefix .venv/node --no-audit --no-fund --silent gltf-validator@2.0.0-dev.3.10 >/dev/null \
    || echo "fxlab setup: npm could not install gltf-validator" >&2
fi
