"""Graphviz dump of a Plan (`fxlab graph --dot`), to see an effect's data flow at a glance.

Passes are boxes in execution order, resources are ellipses (inputs as notes, the output
doubled); culled passes and resources only they touch are drawn grey and dashed. A used
sub-graph (`uses:`) is a cluster holding its passes and resources, nested as the uses are.
"""

from __future__ import annotations

from fxlab.graph.plan import Plan
from fxlab.graph.spec import EffectSpec, ResourceSpec


def _q(text: str) -> str:
    """A DOT double-quoted string."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _resource_label(r: ResourceSpec) -> str:
    if r.is_input:
        where = f"file {r.file[0]}" if r.file else f"generator {r.generator}"
        return f"{r.name}\n{r.kind} {where}"
    extra = " persistent" if r.persistent else ""
    return f"{r.name}\n{r.kind} {r.format} {r.size}{extra}"


def plan_to_dot(plan: Plan) -> str:
    """The plan as a DOT digraph: pass -> resource for writes, resource -> pass for reads."""
    spec = plan.effect
    culled = set(plan.culled)
    out = [f"digraph {_q(spec.name)} {{", "  rankdir=LR;", '  node [fontname="Helvetica", fontsize=10];',
           '  edge [fontname="Helvetica", fontsize=9];']  # fmt: skip
    grey = ' color=grey60 fontcolor=grey60 style=dashed'
    for p in plan.passes:
        s = p.spec
        label = f"{p.order}. {s.name}" + (f" x{s.repeat}" if s.repeat > 1 else "")
        if p.target_kind == "cube":
            label += f"\ncube faces {','.join(map(str, p.faces))}"
        if s.enabled_by:
            label += f"\nif {s.enabled_by}"
        out.append(f"  {_q('pass:' + s.name)} [shape=box style=rounded label={_q(label)}];")
    nodes = out[4:]
    del out[4:]
    for s in spec.passes:
        if s.name in culled:
            nodes.append(f"  {_q('pass:' + s.name)} [shape=box label={_q(s.name + ' (culled)')}{grey}];")
    touched = {x for s in spec.passes for x in (*s.writes, *s.read_resources) if x in spec.resources}
    for name, r in spec.resources.items():
        if name not in touched and name not in plan.resources:
            continue
        shape = "note" if r.is_input else "doubleoctagon" if name == spec.output else "ellipse"
        style = "" if name in plan.resources else grey
        slot = plan.pool_slots.get(name)
        label = _resource_label(r) + (f"\nslot {slot}" if slot is not None else "")
        nodes.append(f"  {_q('res:' + name)} [shape={shape} label={_q(label)}{style}];")
    out += _clustered(spec, nodes)
    for s in spec.passes:
        style = grey if s.name in culled else ""
        planned = plan.planned(s.name)
        previous = set(planned.previous_frame_reads) if planned else set()
        for uniform, x in s.reads:
            if x in spec.resources:
                prev = " style=dashed" if x in previous and not style else ""
                label = uniform + (" (previous frame)" if prev else "")
                out.append(f"  {_q('res:' + x)} -> {_q('pass:' + s.name)} [label={_q(label)}{prev}{style}];")
        for x in s.writes:
            if x in spec.resources:
                label = "depth" if x == s.depth_write else ""
                out.append(f"  {_q('pass:' + s.name)} -> {_q('res:' + x)} [label={_q(label)}{style}];")
    out.append("}")
    return "\n".join(out) + "\n"


def _clustered(spec: EffectSpec, nodes: list[str]) -> list[str]:
    """Node lines with each sub-graph's nodes inside `subgraph cluster_N`, nested by prefix."""
    owner: dict[str, str] = {}  # node id -> deepest sub-graph prefix holding it
    for sub in sorted(spec.subgraphs, key=lambda x: x.prefix.count(".")):
        for name in sub.passes:
            owner[_q("pass:" + name)] = sub.prefix
        for name in sub.resources:
            owner[_q("res:" + name)] = sub.prefix
    by_prefix: dict[str, list[str]] = {}
    for line in nodes:
        node_id = line.strip().split(" [", 1)[0]
        by_prefix.setdefault(owner.get(node_id, ""), []).append(line)

    def block(prefix: str, depth: int) -> list[str]:
        pad = "  " * depth
        lines = [pad + line.strip() for line in by_prefix.get(prefix, [])]
        for k, sub in enumerate(spec.subgraphs):
            parent = sub.prefix.rpartition(".")[0]
            if parent != prefix:
                continue
            used = "/".join(sub.used_at.split("/")[-2:])
            label = f"{sub.prefix}: {sub.name}\n{'/'.join(sub.path.parts[-2:])} (used at {used})"
            lines.append(f"{pad}subgraph {_q(f'cluster_{k}')} {{")
            lines.append(f"{pad}  label={_q(label)}; style=rounded; color=steelblue; fontcolor=steelblue;")
            lines += block(sub.prefix, depth + 1)
            lines.append(f"{pad}}}")
        return lines

    return block("", 1)
