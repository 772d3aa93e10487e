"""The compiled render graph: plain data the executor follows and `fxlab graph` prints.

A Plan is independent of the output size; sizes become pixels only in `describe`,
`memory` and `check_size`, which the executor calls before it allocates anything.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

from fxlab.graph.errors import GraphDiagnostic, GraphError
from fxlab.graph.spec import MAX_BYTES, MAX_SIDE, ClearSpec, EffectSpec, PassSpec, ResourceSpec, SizeSpec


@dataclass(frozen=True)
class ShaderInterface:
    """What a pass's linked shaders declare, as far as the graph cares."""

    samplers: Mapping[str, str]  # uniform name -> GLSL sampler type, every sampler of every stage
    file_bound: frozenset[str] = frozenset()  # bound by @texture or a parameter, not by the graph


@dataclass(frozen=True)
class PlannedPass:
    """A pass that runs, with the defaults the compiler resolved for it."""

    spec: PassSpec
    order: int  # execution index
    depends_on: tuple[str, ...]  # passes that must run before, in execution order
    pingpong: tuple[str, ...]  # resources read and written (repeat > 1): given a second texture
    clear: ClearSpec  # resolved: explicit `clear`, else colour 0 / depth 1 for first writers
    depth_test: bool
    target_kind: str  # "2d", "cube" (one draw per face), "array" or "3d" (a layer, or layered)
    first_writer_of: tuple[str, ...]  # targets no earlier pass of the frame writes
    clear_targets: tuple[str, ...] = ()  # which written resources `clear` applies to
    faces: tuple[int, ...] = ()  # cube faces drawn (cube targets only)
    target_size: SizeSpec | None = None  # the common size of the attachments
    previous_frame_reads: tuple[str, ...] = ()  # persistent resources read before this frame writes them
    samples: int = 1  # > 1: drawn into the targets' MSAA renderbuffers, resolved after the pass

    @property
    def name(self) -> str:
        return self.spec.name


@dataclass(frozen=True)
class Lifetime:
    """Execution indices of the first write and the last read of a resource in one frame.

    Output, kept and persistent resources live to the end of the frame (they are read after it).
    """

    first: int
    last: int

    def overlaps(self, other: Lifetime) -> bool:
        return self.first <= other.last and other.first <= self.last


@dataclass(frozen=True)
class Plan:
    """The compiled graph: passes in execution order, used resources, lifetimes and pool slots."""

    effect: EffectSpec
    passes: tuple[PlannedPass, ...]
    culled: tuple[str, ...]
    resources: Mapping[str, ResourceSpec]
    lifetimes: Mapping[str, Lifetime]
    pool_slots: Mapping[str, int]
    warnings: tuple[GraphDiagnostic, ...] = ()
    edges: tuple[tuple[str, str, str], ...] = ()  # (before, after, resource) between planned passes
    writers: Mapping[str, tuple[str, ...]] = field(default_factory=lambda: MappingProxyType({}))
    keep: tuple[str, ...] = ()

    @property
    def output(self) -> str:
        return self.effect.output

    @property
    def pingpong(self) -> frozenset[str]:
        return frozenset(r for p in self.passes for r in p.pingpong)

    def planned(self, name: str) -> PlannedPass | None:
        return next((p for p in self.passes if p.name == name), None)

    def memory(self, output: tuple[int, int]) -> tuple[int, int]:
        """(bytes without pooling, bytes with pooling) of all render targets; inputs excluded."""
        pp = self.pingpong
        naive = pooled = 0
        slots: dict[int, int] = {}
        for name, res in self.resources.items():
            if res.is_input:
                continue
            size = res.byte_size(output) * (2 if name in pp else 1)
            naive += size
            slot = self.pool_slots.get(name)
            if slot is None:
                pooled += size
            else:
                slots[slot] = max(slots.get(slot, 0), size)
        return naive, pooled + sum(slots.values())

    def size_problems(self, output: tuple[int, int], relative: bool = True) -> list[GraphDiagnostic]:
        """Targets too large to allocate for this output size (checked before any allocation).

        `relative=False` checks only what does not depend on the output size (no size known yet).
        """
        path = str(self.effect.path)
        out: list[GraphDiagnostic] = []
        if not all(1 <= v <= MAX_SIDE for v in output):
            out.append(GraphDiagnostic(path, None, f"output size {output[0]}x{output[1]} is outside "
                                                   f"1..{MAX_SIDE} pixels per side"))  # fmt: skip
            return out
        for name, res in self.resources.items():
            dims = res.size.resolve(output)
            if not res.is_input and max(res.dims(output)) > MAX_SIDE:
                out.append(GraphDiagnostic(path, res.line or None, f"resource '{name}' would be "
                           f"{'x'.join(map(str, dims))}, over {MAX_SIDE} pixels per side"))  # fmt: skip
        out += self._viewport_problems(output, relative)
        total = self.memory(output)[1]
        if total > MAX_BYTES:
            at = f"{output[0]}x{output[1]}"
            out.append(GraphDiagnostic(path, None, f"render targets need {_size(total)} at {at}, "
                                                   f"over the {_size(MAX_BYTES)} limit"))  # fmt: skip
        return out

    def _viewport_problems(self, output: tuple[int, int], relative: bool) -> list[GraphDiagnostic]:
        """A viewport must fit its target at this output size (GL would clip it silently)."""
        out: list[GraphDiagnostic] = []
        for p in self.passes:
            vp, spec = p.spec.viewport, p.spec
            target = (spec.color_writes or (spec.depth_write,))[0] if vp is not None else None
            res = self.resources.get(target) if target else None
            if vp is None or res is None or (res.size.absolute is None and not relative):
                continue
            w, h = res.size.resolve(output)[:2]
            if vp[0] + vp[2] > w or vp[1] + vp[3] > h:
                out.append(GraphDiagnostic(str(self.effect.path), spec.line_of("viewport"),
                           f"pass '{spec.name}': viewport {list(vp)} does not fit target '{target}' ({w}x{h} "
                           f"at output {output[0]}x{output[1]}); shrink the viewport or enlarge the target",
                           (spec.name,)))  # fmt: skip
        return out

    def check_size(self, output: tuple[int, int], relative: bool = True) -> None:
        """Raise GraphError if `size_problems` finds anything."""
        problems = self.size_problems(output, relative)
        if problems:
            raise GraphError(problems)

    def describe(self, output: tuple[int, int]) -> str:
        """The text `fxlab graph` prints: passes in order, culled passes, resources and totals."""
        e = self.effect
        lines = [f"effect '{e.name}'" + (f": {e.description}" if e.description else ""),
                 f"file: {e.path}", f"output: '{e.output}' at {output[0]}x{output[1]}", "",
                 "passes, in execution order:"]  # fmt: skip
        origins = e.origins()
        for p in self.passes:
            lines += _describe_pass(p, origins.get(p.spec.name, ("", ""))[0])
        lines.append(f"culled: {', '.join(self.culled) if self.culled else '-'}")
        for sub in e.subgraphs:  # the clusters of `uses:`
            binds = ", ".join(f"{k} = {v}" for k, v in sub.bindings.items())  # chain name = host name
            lines += ["", f"sub-graph '{sub.prefix}': {sub.name} from {sub.path} (used at {sub.used_at})",
                      f"  group   {sub.group}", f"  binds   {binds or '-'}",
                      f"  passes  {', '.join(sub.passes)}"]  # fmt: skip
        lines += ["", "resources:"]
        rows = [("name", "kind", "format", "size", "bytes", "lifetime", "slot")]
        pp = self.pingpong
        for name, r in self.resources.items():
            if r.is_input:
                src = "file" if r.file is not None else f"generator {r.generator}"
                rows.append((name, r.kind, r.format, src, "-", "input", "-"))
                continue
            dims = "x".join(str(v) for v in r.size.resolve(output))
            if r.kind in ("3d", "2d_array") and len(r.size.resolve(output)) == 2:
                dims += f"x{r.layers}"
            size = r.byte_size(output) * (2 if name in pp else 1)
            life = self.lifetimes.get(name)
            slot = self.pool_slots.get(name)
            note = ("persistent" if r.persistent else "ping-pong" if name in pp else
                    "output" if name == e.output else "kept" if name in self.keep else "-")  # fmt: skip
            span = f"{life.first}..{life.last}" if life else "-"
            where = str(slot) if slot is not None else note
            fmt = f"{r.format} x{r.samples}" if r.multisampled else r.format
            rows.append((name, r.kind, fmt, dims, _size(size), span, where))
        widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
        for row in rows:
            lines.append("  " + "  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip())
        naive, pooled = self.memory(output)
        nslots = len(set(self.pool_slots.values()))
        lines.append(f"total: {_size(naive)} of targets without pooling, {_size(pooled)} with pooling "
                     f"({len(self.pool_slots)} transient targets in {nslots} slots)")  # fmt: skip
        for w in self.warnings:
            lines.append(str(w))
        return "\n".join(lines) + "\n"


def _describe_pass(p: PlannedPass, source: str = "") -> list[str]:
    s = p.spec
    head = f"  {p.order}. {s.name}" + (f" x{s.repeat}" if s.repeat > 1 else "")
    if s.line:  # a pass of a used chain: its own file's line
        head += f" ({'/'.join(Path(source).parts[-2:])}:{s.line})" if source else f" (line {s.line})"
    draws = "fullscreen" if s.draw.kind == "fullscreen" else "meshes " + ", ".join(s.draw.meshes)
    if s.draw.instances > 1:
        draws += f" x{s.draw.instances} instances"
    if p.target_kind == "cube":
        draws += f", cube faces {', '.join(map(str, p.faces))}"
    elif s.layer is not None:
        draws += f", layer {s.layer}"
    reads = ", ".join(f"{u} <- {r}" for u, r in s.reads) or "-"
    writes = ", ".join(s.color_writes) + (f"; depth {s.depth_write}" if s.depth_write else "")
    state = []
    if p.clear_targets:
        parts = [n for n, v in (("colour", p.clear.color), ("depth", p.clear.depth)) if v is not None]
        state.append(f"clear {'+'.join(parts)} ({', '.join(p.clear_targets)})")
    if p.depth_test:
        state.append(f"depth test {s.depth.func}" + ("" if s.depth.write else ", no depth write"))
    if p.samples > 1:
        state.append(f"{p.samples}x MSAA, resolved after the pass")
    if s.alpha_to_coverage:
        state.append("alpha to coverage")
    if s.blend is not None:
        b = s.blend
        state.append(f"blend {b.src}*src {b.op} {b.dst}*dst")
    if s.cull != "none":
        state.append(f"cull {s.cull}")
    if s.enabled_by:
        state.append(f"enabled by {s.enabled_by}")
    if s.seamless_param:
        state.append(f"seamless cube filtering from {s.seamless_param}")
    elif not s.seamless:
        state.append("seamless cube filtering off")
    if s.polygon_offset_params:
        state.append(f"polygon offset from {', '.join(s.polygon_offset_params)}")
    out = [head, f"       draws   {draws}", f"       reads   {reads}", f"       writes  {writes}"]
    if p.pingpong:
        out.append(f"       ping-pong {', '.join(p.pingpong)}")
    if p.previous_frame_reads:
        out.append(f"       previous frame of {', '.join(p.previous_frame_reads)}")
    if state:
        out.append(f"       state   {'; '.join(state)}")
    if p.depends_on:
        out.append(f"       after   {', '.join(p.depends_on)}")
    return out


def _size(n: int) -> str:
    """Bytes as a short human-readable string (binary units)."""
    value = float(n)
    for unit in ("B", "KiB", "MiB", "GiB"):
        if value < 1024 or unit == "GiB":
            return f"{value:.0f} {unit}" if unit == "B" else f"{value:.1f} {unit}"
        value /= 1024
    return f"{n} B"
