"""Compile an EffectSpec into a Plan: validate, build edges, cull, order, lifetimes, pool.

Pure and GL-free: it reads the spec and never changes it, and it reports every problem it
finds in one GraphError. Edges follow docs/effect-format.md: a reader of X depends on every
writer of X; writers of X run in declaration order (write after write); a read of a
persistent X declared before X's first writer sees the previous frame, creates no data
edge, and instead must run before that writer (write after read).
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from dataclasses import dataclass
from heapq import heappop, heappush
from types import MappingProxyType

from fxlab.graph.check import check_mesh_conditions, check_pass, check_readouts
from fxlab.graph.errors import Diagnostics, did_you_mean
from fxlab.graph.plan import Lifetime, Plan, PlannedPass, ShaderInterface
from fxlab.graph.spec import (
    COLOR_FORMATS,
    DEPTH_FORMATS,
    KINDS,
    MULTISAMPLE_KINDS,
    SAMPLE_COUNTS,
    ClearSpec,
    EffectSpec,
    ResourceSpec,
)

__all__ = ["compile_plan"]


@dataclass
class _Graph:
    """Pass indices and the edges between them; `why[(i, j)]` says why i runs before j."""

    data: list[set[int]]  # data[j]: passes whose results j uses
    order: list[set[int]]  # order[j]: passes that must run before j (data + write-after-read)
    why: dict[tuple[int, int], tuple[str, str]]  # (resource, explanation)
    previous: list[list[str]]  # persistent resources each pass reads from the previous frame
    writers: dict[str, list[int]]


def _build_graph(spec: EffectSpec, d: Diagnostics) -> _Graph:
    passes, res = spec.passes, spec.resources
    n = len(passes)
    g = _Graph([set() for _ in range(n)], [set() for _ in range(n)], {}, [[] for _ in range(n)], {})
    readers: dict[str, list[int]] = {}
    for i, p in enumerate(passes):
        for x in dict.fromkeys(p.writes):
            if x in res:
                g.writers.setdefault(x, []).append(i)
        for x in p.read_resources:
            if x in res:
                readers.setdefault(x, []).append(i)

    def edge(i: int, j: int, x: str, why: str, data: bool = True) -> None:
        if i != j:
            if data:
                g.data[j].add(i)
            g.order[j].add(i)
            g.why.setdefault((i, j), (x, why))

    def who(i: int) -> str:
        return f"'{passes[i].name}' (line {passes[i].line})"

    for x, ws in g.writers.items():
        for a, b in zip(ws, ws[1:], strict=False):
            edge(a, b, x, f"{who(b)} writes '{x}' after {who(a)}")
    for x, rs in readers.items():
        r, ws = res[x], g.writers.get(x, [])
        for j in rs:
            p = passes[j]
            line = next((p.line_of(f"reads.{u}") for u, v in p.reads if v == x), p.line)
            before = [w for w in ws if w < j] if j in ws else ws
            if r.persistent and (not ws or j < ws[0] or (j in ws and not before)):
                g.previous[j].append(x)
                if ws and ws[0] != j:
                    why = f"{who(j)} reads the previous frame of '{x}' before {who(ws[0])}"
                    edge(j, ws[0], x, why, data=False)
                continue
            if not before and not r.is_input:
                again = " before" if j in ws else ""
                d.error(line, f"pass '{p.name}': reads '{x}', which no pass writes{again} (it is neither an "
                              "input from a file or generator nor persistent)", (p.name,))  # fmt: skip
            for w in before:
                edge(w, j, x, f"{who(j)} reads '{x}' written by {who(w)}")
    return g


def _sccs(n: int, succ: list[set[int]]) -> list[list[int]]:
    """Strongly connected components (Kosaraju, iterative: effects may have many passes)."""
    seen, finish = [False] * n, []
    for s in range(n):
        if seen[s]:
            continue
        seen[s] = True
        stack = [(s, iter(sorted(succ[s])))]
        while stack:
            v, it = stack[-1]
            nxt = next((w for w in it if not seen[w]), None)
            if nxt is None:
                stack.pop()
                finish.append(v)
            else:
                seen[nxt] = True
                stack.append((nxt, iter(sorted(succ[nxt]))))
    pred: list[set[int]] = [set() for _ in range(n)]
    for v in range(n):
        for w in succ[v]:
            pred[w].add(v)
    comp, out = [-1] * n, list[list[int]]()
    for s in reversed(finish):
        if comp[s] >= 0:
            continue
        group, todo = [], [s]
        comp[s] = len(out)
        while todo:
            v = todo.pop()
            group.append(v)
            for w in pred[v]:
                if comp[w] < 0:
                    comp[w] = len(out)
                    todo.append(w)
        out.append(sorted(group))
    return out


def _report_cycles(spec: EffectSpec, g: _Graph, d: Diagnostics) -> bool:
    """Report each cycle as its path through the passes; True if there was any."""
    n = len(spec.passes)
    succ: list[set[int]] = [set() for _ in range(n)]
    for j in range(n):
        for i in g.order[j]:
            succ[i].add(j)
    found = False
    for group in _sccs(n, succ):
        if len(group) < 2:
            continue
        found = True
        members, start = set(group), group[0]
        parent: dict[int, int] = {start: start}
        queue, end = [start], start
        while queue:  # breadth first: the shortest way from start back to start
            v = queue.pop(0)
            if v != start and start in succ[v]:
                end = v
                break
            for w in sorted(succ[v] & members):
                if w not in parent:
                    parent[w] = v
                    queue.append(w)
        path = [end]
        while path[-1] != start:
            path.append(parent[path[-1]])
        path.reverse()
        names = [spec.passes[i].name for i in path] + [spec.passes[start].name]
        steps = [g.why[(a, b)][1] for a, b in zip(path, path[1:] + [start], strict=True)]
        message = f"cycle: {' -> '.join(names)} ({'; '.join(steps)})"
        d.error(spec.passes[start].line, message, tuple(names[:-1]))
    return found


def _cull(spec: EffectSpec, g: _Graph, seeds: set[int]) -> set[int]:
    """Passes that contribute to the seeds, including writers feeding a persistent read next frame."""
    needed, todo = set(), list(seeds)
    while todo:
        j = todo.pop()
        if j in needed:
            continue
        needed.add(j)
        todo.extend(g.data[j])
        for x in spec.passes[j].read_resources:
            if x in spec.resources and spec.resources[x].persistent:
                todo.extend(g.writers.get(x, []))
    return needed


def _order(g: _Graph, needed: set[int]) -> list[int]:
    """Kahn's algorithm over the needed passes; declaration order breaks ties."""
    indeg = {j: len(g.order[j] & needed) for j in needed}
    succ: dict[int, list[int]] = {j: [] for j in needed}
    for j in needed:
        for i in g.order[j] & needed:
            succ[i].append(j)
    ready = [j for j in needed if indeg[j] == 0]
    ready.sort()
    out: list[int] = []
    while ready:
        i = heappop(ready)
        out.append(i)
        for j in succ[i]:
            indeg[j] -= 1
            if indeg[j] == 0:
                heappush(ready, j)
    return out


def _not_cleared_by_first_writer(planned: list[PlannedPass]) -> set[str]:
    """Targets whose first writer keeps old contents (`clear: false`): pooled, they would see another's pixels."""
    seen: set[str] = set()
    out: set[str] = set()
    for p in planned:
        for name in p.spec.writes:
            if name in seen:
                continue
            seen.add(name)
            is_depth = name == p.spec.depth_write
            value = p.clear.depth if is_depth else p.clear.color
            if name not in p.clear_targets or value is None:
                out.add(name)
    return out


def _pool_key(r: ResourceSpec) -> tuple[object, ...]:
    return (r.kind, r.format, r.size, r.layers, r.filter, r.wrap, r.mipmaps, r.compare, r.samples)


def _pool(resources: Mapping[str, ResourceSpec], lifetimes: Mapping[str, Lifetime],
          transient: list[str]) -> dict[str, int]:  # fmt: skip
    """Greedy interval colouring: a slot is reused by a compatible target whose life starts later."""
    slots: list[tuple[tuple[object, ...], int]] = []  # (key, last use)
    out: dict[str, int] = {}
    order = {name: k for k, name in enumerate(resources)}
    for name in sorted(transient, key=lambda x: (lifetimes[x].first, order[x])):
        key, life = _pool_key(resources[name]), lifetimes[name]
        slot = next((k for k, (sk, last) in enumerate(slots) if sk == key and last < life.first), None)
        if slot is None:
            slot = len(slots)
            slots.append((key, life.last))
        slots[slot] = (key, life.last)
        out[name] = slot
    return out


def compile_plan(spec: EffectSpec, shaders: Mapping[str, ShaderInterface] | None = None,
                 bool_params: Collection[str] | None = None, keep: Collection[str] = (),
                 output_size: tuple[int, int] | None = None) -> Plan:  # fmt: skip
    """Validate and plan `spec`; `keep` names passes or resources that must survive culling.

    `shaders` (per pass name) enables the sampler checks, `bool_params` the enabled_by check,
    `output_size` the size limits for targets sized relative to the output.
    """
    d = Diagnostics(str(spec.path), spec.origins())
    d.items.extend(spec.warnings)
    passes, res = spec.passes, spec.resources
    first_of: dict[str, int] = {}
    for i, p in enumerate(passes):
        if p.name in first_of:
            d.error(p.line, f"duplicate pass name '{p.name}' (first at line {passes[first_of[p.name]].line})",
                    (p.name,))  # fmt: skip
        first_of.setdefault(p.name, i)
    targets = [check_pass(d, spec, p, None if shaders is None else shaders.get(p.name), bool_params)
               for p in passes]  # fmt: skip
    check_mesh_conditions(d, spec, bool_params)
    check_readouts(d, spec, bool_params)
    # a counted resource must still hold its texels after the frame: kept, like `--pass`
    counted = [ro.resource for ro in spec.readouts if ro.resource is not None and ro.resource in res]
    keep = tuple(dict.fromkeys([*keep, *counted]))
    g = _build_graph(spec, d)
    out = res.get(spec.output)
    if out is None:
        d.error(None, f"output '{spec.output}' is not a resource{did_you_mean(spec.output, res)}")
    elif out.kind != "2d" or out.is_input:
        d.error(out.line, f"output '{spec.output}' must be a 2d colour render target, not {out.kind}"
                          + (" input" if out.is_input else ""))  # fmt: skip
    elif not g.writers.get(spec.output):
        d.error(out.line, f"no pass writes the output '{spec.output}'")
    seeds = set(g.writers.get(spec.output, []))
    for name in keep:
        if name in first_of:
            seeds.add(first_of[name])
        elif name in res:
            seeds.update(g.writers.get(name, []))
        else:
            d.error(None, f"--pass/keep: '{name}' is neither a pass nor a resource"
                          f"{did_you_mean(name, [*first_of, *res])}")  # fmt: skip
    for name, r in res.items():  # the loader checks these too; hand-built specs are checked here
        formats = DEPTH_FORMATS if r.is_depth else COLOR_FORMATS
        if r.kind not in KINDS or r.format not in formats:
            d.error(r.line, f"resource '{name}': format '{r.format}' does not fit kind '{r.kind}'")
        if r.samples not in SAMPLE_COUNTS or (r.multisampled and (r.kind not in MULTISAMPLE_KINDS or r.is_input
                                                                   or r.persistent or r.format == "depth32f")):
            d.error(r.line_of("samples"), f"resource '{name}': samples {r.samples} is not possible for a "
                                          f"{'persistent ' if r.persistent else ''}{r.kind} {r.format} "
                                          f"{'input' if r.is_input else 'target'}")  # fmt: skip
    used_names = {r for p in passes for r in (*p.writes, *p.read_resources)} | {spec.output, *keep}
    for name, r in res.items():
        if name not in used_names and not r.implicit:
            d.warning(r.line, f"resource '{name}' is never used")
    _report_cycles(spec, g, d)
    d.raise_if_errors()

    needed = _cull(spec, g, seeds)
    order = _order(g, needed)
    at = {i: k for k, i in enumerate(order)}
    writers = {x: sorted((w for w in ws if w in at), key=at.__getitem__) for x, ws in g.writers.items()}
    planned: list[PlannedPass] = []
    for k, i in enumerate(order):
        p, t = passes[i], targets[i]
        first = tuple(x for x in dict.fromkeys(p.writes) if writers.get(x, [None])[0] == i)
        if p.clear is not None:
            clear = p.clear
            cleared = tuple(x for x in p.color_writes if clear.color is not None) + tuple(
                x for x in (p.depth_write,) if x is not None and clear.depth is not None)  # fmt: skip
        else:  # the default rule: first writers clear; persistent contents are never cleared by it
            cleared = tuple(x for x in first if x in res and not res[x].persistent)
            color = any(x in p.color_writes for x in cleared)
            depth = 1.0 if p.depth_write in cleared else None
            clear = ClearSpec((0.0, 0.0, 0.0, 0.0) if color else None, depth)
        deps = sorted(g.order[i] & needed, key=at.__getitem__)
        planned.append(PlannedPass(
            spec=p, order=k, depends_on=tuple(passes[j].name for j in deps),
            pingpong=tuple(x for x in p.writes if x in p.read_resources) if p.repeat > 1 else (),
            clear=clear, depth_test=p.depth.test if p.depth.test is not None else p.depth_write is not None,
            target_kind=t.kind, first_writer_of=first, clear_targets=cleared, faces=t.faces,
            target_size=t.size, previous_frame_reads=tuple(g.previous[i]), samples=t.samples,
        ))  # fmt: skip
    keep_res = {k for k in keep if k in res}
    touches = {i: {*passes[i].writes, *passes[i].read_resources} for i in order}
    used = {x for i in order for x in touches[i]} | {spec.output} | keep_res
    resources = {name: r for name, r in res.items() if name in used}
    last = max(len(order) - 1, 0)
    lifetimes: dict[str, Lifetime] = {}
    for name, r in resources.items():
        uses = [k for k, i in enumerate(order) if name in touches[i]]
        lo, hi = (min(uses), max(uses)) if uses else (0, last)
        if r.persistent:
            lo, hi = 0, last
        elif name == spec.output or name in keep_res:
            hi = last
        lifetimes[name] = Lifetime(lo, hi)
    pingpong = {x for p in planned for x in p.pingpong}
    gated = {x for i in order if passes[i].enabled_by for x in passes[i].writes}
    uncleared = _not_cleared_by_first_writer(planned)
    transient = [name for name, r in resources.items()
                 if not (r.persistent or r.is_input or name == spec.output or name in pingpong
                         or name in keep_res or name in gated or name in uncleared)]  # fmt: skip
    plan = Plan(
        effect=spec, passes=tuple(planned),
        culled=tuple(p.name for i, p in enumerate(passes) if i not in needed),
        resources=MappingProxyType(resources), lifetimes=MappingProxyType(lifetimes),
        pool_slots=MappingProxyType(_pool(resources, lifetimes, transient)), warnings=d.warnings,
        edges=tuple((passes[i].name, passes[j].name, g.why[(i, j)][0]) for j in order
                    for i in sorted(g.order[j] & needed, key=at.__getitem__)),
        writers=MappingProxyType({x: tuple(passes[w].name for w in ws) for x, ws in writers.items() if ws}),
        keep=tuple(keep),
    )  # fmt: skip
    plan.check_size(output_size or (1, 1), relative=output_size is not None)  # (1, 1): absolute sizes only
    return plan
