"""Render-graph composition: `uses:` runs another effect or chain folder as a sub-graph.

Expansion happens between loading and compiling, so the compiler and the executor only ever
see one flat spec. A used folder's passes, resources and meshes come in under its prefix
(`dof.far`, a dot no declared name can contain); its declared `inputs` become the host
resources (or, for a `scene` input, the host pass whose shaders and draw list a chain pass
re-renders with its own targets and depth state) named in `bind`; its output becomes a host
resource. Parameters keep their GLSL names (a host preset stores them like its own); the
effect layer puts them in the use's panel group. Each expanded pass remembers its file, so
that every later diagnostic about it names the used file and line and where it is used.
"""

from __future__ import annotations

import os
from dataclasses import replace
from pathlib import Path
from types import MappingProxyType

from fxlab.graph.errors import Diagnostics, GraphError, did_you_mean
from fxlab.graph.load import read_effect_spec
from fxlab.graph.spec import EffectSpec, MeshSpec, PassSpec, ResourceSpec, SubgraphSpec, UseSpec

CHAIN_FILES = ("chain.yaml", "effect.yaml")  # a post-chain folder, or any effect folder
_BUILTIN_SHADERS = Path(__file__).resolve().parent.parent / "shaders" / "lib"
MAX_DEPTH = 16  # uses inside uses; deeper is surely a mistake (cycles are caught before this)


def chain_search_dirs() -> list[Path]:
    """Folders searched for a chain named without a path: $FXLAB_CHAINS_PATH, then the current project's
    chains/ and effect folders, then the shipped library's chains and effects."""
    from fxlab.project import current_project

    project = current_project()
    extra = [Path(p) for p in os.environ.get("FXLAB_CHAINS_PATH", "").split(os.pathsep) if p]
    dirs = [*extra, project.root / "chains", *project.effect_dirs]
    if project.library is not None:
        dirs += [project.library.chains, project.library.effects]
    return list(dict.fromkeys(d.resolve() for d in dirs))


def find_chain(ref: str, base: Path) -> Path | None:
    """The yaml file of a used folder: relative to the using file's folder first, then by name."""
    folders = [base / ref] + ([d / ref for d in chain_search_dirs()] if not Path(ref).is_absolute() else [])
    for folder in folders:
        for name in CHAIN_FILES:
            if (folder / name).is_file():
                return (folder / name).resolve()
    return None


class _Renamer:
    """Names of one chain as they appear in the host: inputs and output bound, the rest prefixed."""

    def __init__(self, prefix: str, bound: dict[str, str], chain: EffectSpec, host_root: Path) -> None:
        self.prefix, self.bound, self.chain, self.host_root = prefix, bound, chain, host_root.resolve()

    def res(self, name: str) -> str:
        return self.bound.get(name, f"{self.prefix}.{name}")

    def name(self, name: str) -> str:
        return f"{self.prefix}.{name}"

    def path(self, rel: str) -> str:
        """A chain-relative file as a host-relative one (built-in `fxlab/` shaders stay as they are)."""
        if rel.startswith("fxlab/") and (_BUILTIN_SHADERS / rel[6:]).is_file():
            return rel
        return os.path.relpath((self.chain.root / rel).resolve(), self.host_root)


def _own_pass(p: PassSpec, rn: _Renamer) -> PassSpec:
    draw = replace(p.draw, meshes=tuple(rn.name(m) for m in p.draw.meshes))
    return replace(
        p, name=rn.name(p.name), vertex=rn.path(p.vertex) if p.vertex else None,
        geometry=rn.path(p.geometry) if p.geometry else None, fragment=rn.path(p.fragment),
        defines=rn.chain.defines + p.defines, draw=draw, reads=tuple((u, rn.res(x)) for u, x in p.reads),
        color_writes=tuple(rn.res(x) for x in p.color_writes),
        depth_write=rn.res(p.depth_write) if p.depth_write is not None else None,
    )  # fmt: skip


def _scene_pass(p: PassSpec, host: PassSpec, rn: _Renamer) -> PassSpec:
    """A chain pass that re-renders `host`: the host's shaders, draw list and reads; the chain's targets and state.

    The host pass may itself be a template of an outer chain (`scene` set): the result stays one, and
    the outer expansion fills it in.
    """
    return replace(
        p, name=rn.name(p.name), vertex=host.vertex, geometry=host.geometry, fragment=host.fragment,
        defines=host.defines + p.defines, draw=host.draw,
        reads=host.reads + tuple((u, rn.res(x)) for u, x in p.reads),
        color_writes=tuple(rn.res(x) for x in p.color_writes),
        depth_write=rn.res(p.depth_write) if p.depth_write is not None else None,
        clear=p.clear if p.clear is not None else host.clear,
        cull=p.cull if "cull" in p.lines else host.cull,
        polygon_offset=p.polygon_offset if p.polygon_offset is not None else host.polygon_offset,
        enabled_by=p.enabled_by or host.enabled_by, scene=host.scene,
        camera_near=p.camera_near if p.camera_near is not None else host.camera_near,
        camera_far=p.camera_far if p.camera_far is not None else host.camera_far,
    )  # fmt: skip


def _copy_resource(r: ResourceSpec, rn: _Renamer) -> ResourceSpec:
    file = tuple(rn.path(f) for f in r.file) if r.file is not None else None
    return replace(r, name=rn.res(r.name), file=file)


def _copy_mesh(m: MeshSpec, rn: _Renamer) -> MeshSpec:
    return replace(m, name=rn.name(m.name), file=rn.path(m.file) if m.file else None)


class _Expansion:
    """The flat spec being built for one host, one use at a time."""

    def __init__(self, spec: EffectSpec, stack: tuple[Path, ...]) -> None:
        self.spec, self.stack = spec, stack
        self.d = Diagnostics(str(spec.path))
        self.passes = list(spec.passes)
        self.resources = dict(spec.resources)
        self.meshes = dict(spec.meshes)
        self.includes = list(spec.include_paths)
        self.subgraphs = list(spec.subgraphs)
        self.warnings = list(spec.warnings)

    def load(self, use: UseSpec) -> EffectSpec | None:
        """The used folder, itself expanded; its problems name its own file and this use."""
        spec, where = self.spec, f"{self.spec.path}:{use.line}"
        path = find_chain(use.chain, spec.root)
        if path is None:
            looked = ", ".join(str(p) for p in [spec.root, *chain_search_dirs()])
            self.d.error(use.line_of("chain"), f"use '{use.prefix}': no chain or effect folder '{use.chain}' "
                                               f"(a folder with {' or '.join(CHAIN_FILES)}; looked in {looked})")
            return None  # fmt: skip
        if path in self.stack:
            cycle = " -> ".join(str(p) for p in (*self.stack[self.stack.index(path):], path))
            self.d.error(use.line_of("chain"), f"use '{use.prefix}': cycle of uses through '{use.chain}' "
                                               f"({path}): {cycle}")  # fmt: skip
            return None
        if len(self.stack) >= MAX_DEPTH:
            self.d.error(use.line, f"use '{use.prefix}': uses nested deeper than {MAX_DEPTH}")
            return None
        try:
            return _expand(read_effect_spec(path), (*self.stack, path))
        except GraphError as exc:
            for diag in exc.diagnostics:
                note = f"used as '{use.prefix}' at {where}"
                self.d.items.append(replace(diag, message=f"{diag.message} ({note})"))
            return None

    def bindings(self, use: UseSpec, chain: EffectSpec) -> tuple[dict[str, str], dict[str, PassSpec]] | None:
        """Chain input -> host resource, chain input -> host pass (scene inputs); None after errors."""
        d, host, who = self.d, self.spec, f"use '{use.prefix}'"
        before = len(d.errors)
        resources: dict[str, str] = {}
        scenes: dict[str, PassSpec] = {}
        for name in use.bind:
            if name not in chain.inputs:
                listing = ", ".join(chain.inputs) or "none"
                d.error(use.lines.get(f"bind.{name}", use.line), f"{who}: '{name}' is not an input of "
                        f"{chain.path}{did_you_mean(name, chain.inputs)} (inputs: {listing})")  # fmt: skip
        for name, inp in chain.inputs.items():
            line = use.lines.get(f"bind.{name}", use.line)
            target = use.bind.get(name)
            if target is None:
                d.error(use.line, f"{who}: input '{name}' ({chain.path}:{inp.line}, kind {inp.kind}) is not bound; "
                                  f"add bind: {{{name}: ...}}")  # fmt: skip
            elif inp.kind == "scene":
                host_pass = next((p for p in self.passes if p.name == target), None)
                if host_pass is None:
                    d.error(line, f"{who}: input '{name}' ({chain.path}:{inp.line}) needs a pass of this effect "
                                  f"drawing the scene; no pass '{target}'"
                                  f"{did_you_mean(target, [p.name for p in self.passes])}")  # fmt: skip
                elif host_pass.draw.kind != "meshes":
                    d.error(line, f"{who}: input '{name}' ({chain.path}:{inp.line}) is re-rendered by the chain, "
                                  f"but pass '{target}' ({host.path}:{host_pass.line}) draws no meshes")  # fmt: skip
                else:
                    scenes[name] = host_pass
            elif (outer := host.inputs.get(target)) is not None and outer.kind == inp.kind:
                resources[name] = target  # a chain's own input, passed on to a chain it uses
            else:
                r = self.resources.get(target)
                if r is None:
                    d.error(line, f"{who}: input '{name}' ({chain.path}:{inp.line}) is bound to unknown resource "
                                  f"'{target}'{did_you_mean(target, self.resources)}")  # fmt: skip
                elif r.kind != inp.kind:
                    d.error(line, f"{who}: input '{name}' ({chain.path}:{inp.line}) wants a {inp.kind} resource, "
                                  f"but '{target}' ({host.path}:{r.line}) is {r.kind}")  # fmt: skip
                else:
                    resources[name] = target
        out = use.output or host.output
        if out not in self.resources:
            d.error(use.lines.get("output", use.line), f"{who}: output '{out}' is not a resource of this effect"
                                                       f"{did_you_mean(out, self.resources)}")  # fmt: skip
        resources[chain.output] = out
        return (resources, scenes) if len(d.errors) == before else None

    def splice(self, use: UseSpec, chain: EffectSpec, bound: dict[str, str], scenes: dict[str, PassSpec]) -> None:
        rn = _Renamer(use.prefix, bound, chain, self.spec.root)
        inner = {x for sub in chain.subgraphs for x in sub.passes}
        added: list[str] = []
        own: list[str] = []  # run the chain's own shaders (not a re-render of the host's scene pass)
        for p in chain.passes:
            if p.scene is not None and p.scene in scenes:
                self.passes.append(_scene_pass(p, scenes[p.scene], rn))
            else:
                self.passes.append(_own_pass(p, rn))
                if p.name not in inner:
                    own.append(rn.name(p.name))
            added.append(rn.name(p.name))
        copied = [r for n, r in chain.resources.items() if n not in bound and not r.implicit]
        for r in copied:
            self.resources[rn.res(r.name)] = _copy_resource(r, rn)
        for m in chain.meshes.values():
            self.meshes[rn.name(m.name)] = _copy_mesh(m, rn)
        self.includes += [p for p in chain.include_paths if p not in self.includes]
        where = f"{self.spec.path}:{use.line}"
        for sub in chain.subgraphs:  # a chain's own uses, one prefix deeper
            self.subgraphs.append(replace(
                sub, prefix=rn.name(sub.prefix), passes=tuple(rn.name(x) for x in sub.passes),
                own_passes=tuple(rn.name(x) for x in sub.own_passes),
                resources=tuple(rn.res(x) for x in sub.resources),
                bindings=MappingProxyType({k: rn.res(v) for k, v in sub.bindings.items()})))  # fmt: skip
        binding_names = {**bound, **{k: v.name for k, v in scenes.items()}}
        self.subgraphs.insert(len(self.subgraphs) - len(chain.subgraphs), SubgraphSpec(
            prefix=use.prefix, name=chain.name, path=chain.path, used_at=where, group=use.group or chain.name,
            passes=tuple(added), own_passes=tuple(own),
            resources=tuple(rn.res(r.name) for r in copied), bindings=MappingProxyType(binding_names),
            defaults=use.values, defaults_at=MappingProxyType(
                {k: f"{self.spec.path}:{use.line_of(f'values.{k}')}" for k in use.values})))  # fmt: skip
        self.warnings += [replace(w, message=f"{w.message} (used as '{use.prefix}' at {where})")
                          for w in chain.warnings]  # fmt: skip

    def result(self) -> EffectSpec:
        self.d.raise_if_errors()
        return replace(
            self.spec, passes=tuple(self.passes), resources=MappingProxyType(self.resources),
            meshes=MappingProxyType(self.meshes), include_paths=tuple(self.includes),
            subgraphs=tuple(self.subgraphs), warnings=tuple(self.warnings),
        )  # fmt: skip


def _expand(spec: EffectSpec, stack: tuple[Path, ...]) -> EffectSpec:
    if not spec.uses:
        return spec
    ex = _Expansion(spec, stack)
    for use in spec.uses:
        chain = ex.load(use)
        if chain is None:
            continue
        bound = ex.bindings(use, chain)
        if bound is not None:
            ex.splice(use, chain, *bound)
    return ex.result()


def expand_uses(spec: EffectSpec) -> EffectSpec:
    """The spec with every `uses` entry expanded (recursively); raises GraphError naming each file and line.

    An effect opened on its own cannot have unbound `inputs`: those belong to chains, which only
    run inside a host.
    """
    d = Diagnostics(str(spec.path))
    for name, inp in spec.inputs.items():
        d.error(inp.line, f"input '{name}' ({inp.kind}): this folder is a chain; use it from an effect's "
                          f"'uses:' (it cannot run on its own)")  # fmt: skip
    d.raise_if_errors()
    return _expand(spec, (spec.path.resolve(),))
