"""Finding and loading effects: effect.yaml + shaders -> spec, expanded sources, parameters.

Pure Python (no GL): the CLI's `params`, `check` and `graph`, the exporters and the
workbench all start here. GL work (compiling, introspection) happens in fxlab.runtime.
"""

from __future__ import annotations

import difflib
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from fxlab.graph.errors import GraphDiagnostic, GraphError, did_you_mean
from fxlab.graph.plan import ShaderInterface
from fxlab.graph.spec import EffectSpec, PassSpec, load_effect_spec
from fxlab.params.build import build_params, merge_params
from fxlab.params.spec import ParamSpec, Value
from fxlab.project import Project, current_project
from fxlab.shaders.source import ExpandedSource, ShaderSourceError, expand
from fxlab.shaders.uniforms import ParseWarning, UniformDecl, parse_uniforms

PACKAGE_DIR = Path(__file__).resolve().parent
BUILTIN_SHADERS = PACKAGE_DIR / "shaders" / "lib"
FULLSCREEN_VERTEX = "fxlab/fullscreen.vert"


class EffectError(Exception):
    """An effect that cannot be loaded; every message names file:line where known."""

    def __init__(self, messages: list[str]) -> None:
        self.messages = messages
        super().__init__("\n".join(messages))


def list_effects(project: Project | None = None) -> dict[str, Path]:
    """Effect name -> folder: the project's own, then the shipped library's it does not shadow."""
    return (project or current_project()).effects()


def resolve_effect(ref: str | Path, project: Project | None = None) -> Path:
    """A name of an effect in the project (or the library) or a path to an effect folder (or its effect.yaml)."""
    p = Path(ref)
    if p.name == "effect.yaml" and p.is_file():
        return p.parent.resolve()
    if (p / "effect.yaml").is_file():
        return p.resolve()
    effects = list_effects(project)
    if str(ref) in effects:
        return effects[str(ref)]
    names = sorted(effects)
    close = difflib.get_close_matches(str(ref), names, n=1)
    hint = f" Did you mean '{close[0]}'?" if close else ""
    listing = ", ".join(names) if names else "(none found)"
    raise EffectError([f"unknown effect '{ref}'.{hint} Available effects: {listing}"])


def resolve_shader_path(spec: EffectSpec, name: str) -> Path:
    """A pass's shader file: relative to the effect folder, or fxlab's built-in library."""
    local = spec.root / name
    if local.is_file():
        return local
    if name.startswith("fxlab/"):
        builtin = BUILTIN_SHADERS / name.removeprefix("fxlab/")
        if builtin.is_file():
            return builtin
    return local


@dataclass(frozen=True)
class PassSources:
    vertex: ExpandedSource
    fragment: ExpandedSource
    geometry: ExpandedSource | None = None

    def stages(self) -> dict[str, ExpandedSource]:
        out = {"vertex": self.vertex, "fragment": self.fragment}
        if self.geometry is not None:
            out["geometry"] = self.geometry
        return out


@dataclass
class Effect:
    spec: EffectSpec
    sources: dict[str, PassSources]
    uniforms: dict[str, list[UniformDecl]]  # pass name -> declarations
    params: list[ParamSpec]
    warnings: list[str] = field(default_factory=list)
    preset_roots: tuple[Path, ...] = ()  # folders holding <effect>/<name>.yaml, from the project it was loaded in

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def root(self) -> Path:
        return self.spec.root

    def param(self, name: str) -> ParamSpec | None:
        return next((p for p in self.params if p.name == name), None)

    def defaults(self) -> dict[str, Value]:
        return {p.name: p.default for p in self.params}

    def dependencies(self) -> frozenset[Path]:
        deps: set[Path] = {self.spec.path.resolve()}
        for ps in self.sources.values():
            for src in ps.stages().values():
                deps |= set(src.dependencies)
        return frozenset(deps)

    def shader_interfaces(self) -> dict[str, ShaderInterface]:
        """Per pass: every sampler its shaders declare, and those bound by @texture instead of the graph."""
        out: dict[str, ShaderInterface] = {}
        for name, decls in self.uniforms.items():
            samplers = {
                d.name: d.type for d in decls if d.type.startswith(("sampler", "isampler", "usampler"))
            }
            textured = frozenset(d.name for d in decls if any(a.name == "texture" for a in d.annotations))
            out[name] = ShaderInterface(samplers=samplers, file_bound=textured)
        return out

    def bool_params(self) -> frozenset[str]:
        return frozenset(p.name for p in self.params if p.type == "bool")


def _expand_pass(spec: EffectSpec, p: PassSpec, project_includes: Sequence[Path] = ()) -> PassSources:
    defines: dict[str, object] = dict(spec.defines)
    defines.update(dict(p.defines))
    paths = list(spec.include_paths) + list(project_includes) + [BUILTIN_SHADERS.parent]
    readable = spec.readable_folders()  # the project's include folders are readable too
    folders = None if readable is None else [*readable, *(Path(f).resolve() for f in project_includes)]

    def one(name: str) -> ExpandedSource:
        return expand(resolve_shader_path(spec, name), paths, defines, allowed=folders)

    return PassSources(
        vertex=one(p.vertex or FULLSCREEN_VERTEX),
        fragment=one(p.fragment),
        geometry=one(p.geometry) if p.geometry else None,
    )


def _check_origin_params(spec: EffectSpec, params: list[ParamSpec]) -> list[str]:
    """A pass's `cube_origin_param` must name a vec3 parameter: the executor reads the origin from it."""
    vec3s = [p.name for p in params if p.type == "vec3"]
    errors: list[str] = []
    for p in spec.passes:
        name = p.cube_origin_param
        if name is not None and name not in vec3s:
            listing = ", ".join(vec3s) or "none"
            msg = (f"pass '{p.name}': cube_origin_param '{name}' is not a vec3 parameter of this effect"
                   f"{did_you_mean(name, vec3s)} (vec3 parameters: {listing})")  # fmt: skip
            errors.append(str(GraphDiagnostic(str(spec.path), p.line_of("cube_origin_param"), msg)))
    return errors


def load_effect(ref: str | Path, project: Project | None = None) -> Effect:
    """Load spec, expand every pass's shaders and build the merged parameter list.

    `ref` is resolved in `project` (default: the current one), whose include folders and
    preset folders the effect keeps. Collects every problem before failing, so one
    `fxlab check` run shows them all.
    """
    project = project or current_project()
    root = resolve_effect(ref, project)
    try:
        spec = load_effect_spec(root)
    except GraphError as exc:
        raise EffectError([str(d) for d in exc.diagnostics]) from None
    errors: list[str] = []
    warnings: list[str] = []
    sources: dict[str, PassSources] = {}
    uniforms: dict[str, list[UniformDecl]] = {}
    per_pass: list[list[ParamSpec]] = []
    for p in spec.passes:
        try:
            ps = _expand_pass(spec, p, project.include_paths)
        except (ShaderSourceError, OSError) as exc:
            errors.append(f"pass '{p.name}': {exc}")
            continue
        sources[p.name] = ps
        decls: list[UniformDecl] = []
        for src in ps.stages().values():
            found, parse_warnings = parse_uniforms(src.text, src.files)
            decls += found
            warnings += [str(w) for w in parse_warnings]
        uniforms[p.name] = decls
        collected: list[ParseWarning] = []
        per_pass.append(build_params(decls, collected, pass_name=p.name))
        warnings += [str(w) for w in collected]
    if errors:
        raise EffectError(errors)
    merge_warnings: list[ParseWarning] = []
    params = merge_params(per_pass, merge_warnings)
    warnings += [str(w) for w in merge_warnings]
    origin_errors = _check_origin_params(spec, params)
    if origin_errors:
        raise EffectError(origin_errors)
    return Effect(spec, sources, uniforms, params, list(dict.fromkeys(warnings)), tuple(project.preset_roots(root)))
