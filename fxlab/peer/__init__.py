"""Peer shader formats (ISF, Shadertoy, glslViewer) translated into in-memory effects.

Each translator turns a file (or a Shadertoy folder) into a `PeerEffect`: an EffectSpec and
the generated GLSL of every pass, the user's file served from memory with line-preserving
edits, so compile errors still name its own lines. `fxlab.effects.load_effect` finishes them
like any effect folder. Nothing is imported here, so `fxlab.project` can use `detect` cheaply.
"""
