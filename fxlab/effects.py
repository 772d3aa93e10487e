"""Finding and loading effects: effect.yaml + shaders -> spec, expanded sources, parameters.

Pure Python (no GL): the CLI's `params`, `check` and `graph`, the exporters and the
workbench all start here. GL work (compiling, introspection) happens in fxlab.runtime.
"""

from __future__ import annotations

import difflib
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

from fxlab.graph.errors import GraphDiagnostic, GraphError, did_you_mean
from fxlab.graph.plan import ShaderInterface
from fxlab.graph.spec import EffectSpec, PassSpec, load_effect_spec
from fxlab.params.build import DEFAULT_GROUP, build_params, merge_params
from fxlab.params.spec import ParamSpec, SourceLocation, Value
from fxlab.params.values import ParamValueError, coerce_value
from fxlab.peer.common import GeneratedPass, PeerFormatError
from fxlab.peer.detect import detect
from fxlab.peer.translate import translate
from fxlab.project import Project, current_project
from fxlab.shaders.source import ExpandedSource, ShaderSourceError, expand, expand_text, files_read_once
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
    if detect(p) is not None:  # an ISF, Shadertoy or glslViewer shader (docs/peer-formats.md)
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
    peer_format: str | None = None  # 'isf', 'shadertoy', 'glslviewer': translated from that file (docs/peer-formats.md)
    categories: tuple[str, ...] = ()  # ISF CATEGORIES
    credit: str = ""  # ISF CREDIT
    origin: Path | None = None  # the peer-format file or Shadertoy folder it was translated from

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def root(self) -> Path:
        return self.spec.root

    @property
    def ref(self) -> Path:
        """What opens this effect again: its folder, or the peer-format file (or tab folder) it came from."""
        return self.origin or self.spec.root

    def param(self, name: str) -> ParamSpec | None:
        return next((p for p in self.params if p.name == name), None)

    def defaults(self) -> dict[str, Value]:
        return {p.name: p.default for p in self.params}

    def dependencies(self) -> frozenset[Path]:
        deps: set[Path] = {self.spec.path.resolve()} | {sub.path.resolve() for sub in self.spec.subgraphs}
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


def _expand_generated(spec: EffectSpec, gen: GeneratedPass, p: PassSpec,
                      project_includes: Sequence[Path] = ()) -> PassSources:  # fmt: skip
    """A translated pass: generated root texts that include the user's file (from memory where edited)."""
    defines: dict[str, object] = dict(spec.defines)
    defines.update(dict(p.defines))
    paths = list(project_includes) + [BUILTIN_SHADERS.parent]
    readable = spec.readable_folders()  # the same folder rule as effect folders (fxlab.sandbox)
    folders = None if readable is None else [*readable, *(Path(f).resolve() for f in project_includes)]
    vertex = (expand_text(gen.vertex, gen.vertex_name, spec.root, paths, defines, allowed=folders,
                          virtual=gen.virtual)
              if gen.vertex is not None else expand(BUILTIN_SHADERS / "fullscreen.vert", paths, defines))  # fmt: skip
    fragment = expand_text(gen.fragment, gen.fragment_name, spec.root, paths, defines, allowed=folders,
                           virtual=gen.virtual)
    return PassSources(vertex=vertex, fragment=fragment)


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


def _check_state_params(spec: EffectSpec, params: list[ParamSpec]) -> list[str]:
    """`polygon_offset_params` must name float parameters and `seamless_param` a bool one."""
    types = {p.name: p.type for p in params}
    errors: list[str] = []
    for p in spec.passes:
        wanted = [(n, "float", "polygon_offset_params") for n in p.polygon_offset_params or ()]
        if p.seamless_param is not None:
            wanted.append((p.seamless_param, "bool", "seamless_param"))
        for name, kind, key in wanted:
            if types.get(name) != kind:
                known = [n for n, t in types.items() if t == kind]
                msg = (f"pass '{p.name}': {key} '{name}' is not a {kind} parameter of this effect"
                       f"{did_you_mean(name, known)}")  # fmt: skip
                errors.append(str(GraphDiagnostic(str(spec.path), p.line_of(key), msg)))
    return errors


def _check_plane_params(spec: EffectSpec, params: list[ParamSpec]) -> list[str]:
    """`camera_near`/`camera_far` naming a parameter needs a float one: the executor reads the plane from it."""
    floats = [p.name for p in params if p.type == "float"]
    origins = spec.origins()
    errors: list[str] = []
    for p in spec.passes:
        for key in ("camera_near", "camera_far"):
            name = getattr(p, key)
            if isinstance(name, str) and name not in floats:
                path, note = origins.get(p.name, (str(spec.path), ""))
                msg = (f"pass '{p.name}': {key} '{name}' is not a float parameter{did_you_mean(name, floats)}"
                       + (f" ({note})" if note else ""))  # fmt: skip
                errors.append(str(GraphDiagnostic(path, p.line_of(key), msg)))
    return errors


def _subgraph_params(spec: EffectSpec, params: list[ParamSpec],
                     uniforms: dict[str, list[UniformDecl]]) -> tuple[list[ParamSpec], list[str]]:  # fmt: skip
    """A used chain's parameters go to the use's panel group; one name declared both by the chain's own
    shaders and by shaders outside it is refused, naming both declarations (they would silently share a value)."""
    errors: list[str] = []
    out = list(params)
    for sub in spec.subgraphs:
        own = set(sub.own_passes)
        for i, p in enumerate(out):
            inside = [x for x in p.passes if x in own]
            outside = [x for x in p.passes if x not in own]
            if not inside:
                continue
            if outside:
                def at(pass_name: str, name: str = p.name) -> str:
                    decl = next((d for d in uniforms.get(pass_name, []) if d.name == name), None)
                    return f"{decl.location}" if decl is not None else f"pass '{pass_name}'"
                errors.append(f"{at(inside[0])}: error: parameter '{p.name}' of '{sub.prefix}' ({sub.path}, used at "
                              f"{sub.used_at}) is also declared at {at(outside[0])}; rename one of them")
                continue  # fmt: skip
            group = sub.group if p.group == DEFAULT_GROUP else f"{sub.group} / {p.group}"
            out[i] = replace(p, group=group)
            if p.name in sub.defaults:  # the host's own default for this chain parameter
                try:
                    out[i] = replace(out[i], default=coerce_value(p, sub.defaults[p.name]))
                except ParamValueError as exc:
                    errors.append(f"{sub.defaults_at[p.name]}: error: use '{sub.prefix}': values.{p.name}: "
                                  f"{exc.message} ({p.name} is {exc.expected})")  # fmt: skip
        names = {p.name for p in out if set(p.passes) & own}
        for name in sub.defaults:
            if name not in names:
                errors.append(f"{sub.defaults_at[name]}: error: use '{sub.prefix}': values.{name}: not a parameter "
                              f"of {sub.path}{did_you_mean(name, names)}")  # fmt: skip
    return out, errors


@files_read_once()  # its passes' stages share includes: each file is checked once per load
def load_effect(ref: str | Path, project: Project | None = None) -> Effect:
    """Load spec, expand every pass's shaders and build the merged parameter list.

    `ref` is resolved in `project` (default: the current one), whose include folders and
    preset folders the effect keeps. Collects every problem before failing, so one
    `fxlab check` run shows them all.
    """
    project = project or current_project()
    root = resolve_effect(ref, project)
    generated: dict[str, GeneratedPass] = {}
    peer = None
    if detect(root) is not None:
        try:
            peer = translate(root)
        except PeerFormatError as exc:
            raise EffectError(exc.messages) from None
        spec, generated = peer.spec, peer.passes
    else:
        try:
            spec = load_effect_spec(root)
        except GraphError as exc:
            raise EffectError([str(d) for d in exc.diagnostics]) from None
    errors: list[str] = []
    warnings: list[str] = list(peer.warnings) if peer is not None else []
    sources: dict[str, PassSources] = {}
    uniforms: dict[str, list[UniformDecl]] = {}
    per_pass: list[list[ParamSpec]] = []
    for p in spec.passes:
        try:
            gen = generated.get(p.name)
            ps = (_expand_generated(spec, gen, p, project.include_paths) if gen is not None
                  else _expand_pass(spec, p, project.include_paths))  # fmt: skip
        except (ShaderSourceError, OSError) as exc:
            errors.append(f"pass '{p.name}': {exc}")
            continue
        sources[p.name] = ps
        decls: list[UniformDecl] = []
        for src in ps.stages().values():
            found, parse_warnings = parse_uniforms(src.text, src.files)
            if peer is not None and peer.locations:  # an ISF input is reported at its line in the JSON header
                found = [replace(d, location=SourceLocation(str(peer.locations[d.name][0]), peer.locations[d.name][1]))
                         if d.name in peer.locations else d for d in found]  # fmt: skip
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
    params, sub_errors = _subgraph_params(spec, params, uniforms)
    origin_errors = (_check_origin_params(spec, params) + _check_state_params(spec, params)
                     + _check_plane_params(spec, params) + sub_errors)
    if origin_errors:
        raise EffectError(origin_errors)
    preset_roots = tuple(project.preset_roots(root))
    if peer is None:
        return Effect(spec, sources, uniforms, params, list(dict.fromkeys(warnings)), preset_roots)
    own = root.parent / "presets" if root.is_file() else root / "presets"  # presets/<stem>/ beside the file
    return Effect(spec, sources, uniforms, params, list(dict.fromkeys(warnings)), (*preset_roots, own),
                  peer.format, peer.categories, peer.credit, root)
