"""The workbench window (glfw + Dear ImGui): the only package that imports glfw and imgui_bundle.

`fxlab open` (fxlab.commands.workbench) and `fxlab start` call fxlab.ui.app.run_workbench. The GL side of
presenting (UI geometry, resource previews, screenshots) lives in fxlab.gl.present.
"""
