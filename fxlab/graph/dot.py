"""Graphviz dump of a Plan (`fxlab graph --dot`), to see an effect's data flow at a glance.

Passes are boxes in execution order, resources are ellipses (inputs as notes, the output
doubled); culled passes and resources only they touch are drawn grey and dashed.
"""

from __future__ import annotations

from fxlab.graph.plan import Plan
from fxlab.graph.spec import ResourceSpec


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
    for s in spec.passes:
        if s.name in culled:
            out.append(f"  {_q('pass:' + s.name)} [shape=box label={_q(s.name + ' (culled)')}{grey}];")
    touched = {x for s in spec.passes for x in (*s.writes, *s.read_resources) if x in spec.resources}
    for name, r in spec.resources.items():
        if name not in touched and name not in plan.resources:
            continue
        shape = "note" if r.is_input else "doubleoctagon" if name == spec.output else "ellipse"
        style = "" if name in plan.resources else grey
        slot = plan.pool_slots.get(name)
        label = _resource_label(r) + (f"\nslot {slot}" if slot is not None else "")
        out.append(f"  {_q('res:' + name)} [shape={shape} label={_q(label)}{style}];")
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
