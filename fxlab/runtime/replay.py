"""A frame recorded once and replayed: every pass's GL calls without deriving them again.

At small sizes a frame is almost only Python: for each pass the executor decides anew which
targets the first-writer rule clears, which texture of a ping-pong pair it draws into, which
framebuffer, state and textures to bind, although none of it changes while the effect, its size
and its switches stay as they are. So a frame the executor runs is recorded as it runs
(`Recorder`): each call that reaches GL is kept, bound to its arguments, in order. The next
frames with the same structure call that list again (`Recording.play`). Uniforms are the one
part derived again, and only where an input changed since the previous frame (`Changes`):
a parameter's value, time, frame, mouse, the camera. A program another Renderer wrote in the
meantime (one lent by a ProgramPool) has all its uniforms written again (`Program.writes`).

A recording holds for one key (`Keys.key`): the build it belongs to (it is kept in the
executor's build, so a rebuild, resize or reload drops it), the passes skipped, the parameter
values that pick passes, meshes, textures or fixed-function state, and the texture each
ping-pong resource holds when the frame starts (an odd number of swaps per frame alternates
between two recordings). Calls that read state when they run (the spare copy of a ping-pong
pair, the swap, MSAA resolves, write-mask checks) are kept as calls, not as what they did, so
the replay does what the executor would; the pooled-texture owners a frame notes are noted
once at its end (nothing reads them before).
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Collection, Mapping, Sequence
from dataclasses import dataclass
from functools import partial
from typing import TYPE_CHECKING, Any

from fxlab.gl.program import Program
from fxlab.params.spec import Value
from fxlab.runtime.frame import DrawContext, FrameInputs

if TYPE_CHECKING:
    from fxlab.runtime.passes import FrameEnv, PassRunner
    from fxlab.runtime.resources import ResourceSet

CAMERA = "fxlab:camera"  # in `changes`: the camera moved (every draw context is derived again)
TIME_BUILTINS = frozenset(("u_time", "u_timeDelta", "u_frame", "u_mouse"))  # follow FrameInputs
_ALWAYS = "u_date"  # the clock: written on every frame that uses it
_PLAIN = (bool, int, float, str, tuple, type(None))  # values compared by ==; anything else counts as changed
_PLAIN_TYPES = frozenset(_PLAIN)
MAX_RECORDINGS = 8  # per build: switch settings and ping-pong parities seen; more start over


@dataclass
class Frame:
    """What a replay's uniform writes read: this frame's values and inputs, and what changed since the last frame."""

    values: Mapping[str, Value]
    inputs: FrameInputs
    changed: Collection[str]  # parameter names, time built-ins and CAMERA
    env: Callable[[], FrameEnv]  # the executor's FrameEnv, made only when a draw context is derived again


_Inputs = tuple[float, float, int, tuple[float, ...]]


class Changes:
    """What differs from the previous frame of one Renderer, whichever way that frame was rendered."""

    def __init__(self) -> None:
        self._last: tuple[dict[str, Value], _Inputs, tuple[Any, ...]] | None = None

    def update(self, values: dict[str, Value], inputs: FrameInputs, camera: tuple[Any, ...]) -> set[str]:
        """The changed names (all parameters on the first frame); remembers this frame for the next.

        Run before every frame, replayed or not, so it is kept to a few comparisons: at small sizes
        its Python is a visible part of the frame.
        """
        mouse: tuple[float, ...] = inputs.mouse
        if type(mouse) is not tuple:  # a list could change in place under the copy kept for the next frame
            mouse = tuple(mouse)
        now = (inputs.time, inputs.time_delta, inputs.frame, mouse)
        last, self._last = self._last, (values, now, camera)
        if last is None:
            return {*values, *TIME_BUILTINS, CAMERA}
        before, then, seen = last
        changed: set[str] = set()
        try:
            if values != before:
                changed = {k for k, v in values.items() if type(v) not in _PLAIN or k not in before or before[k] != v}
            elif not _PLAIN_TYPES.issuperset(map(type, values.values())):  # a list or array may have changed in place
                changed = {k for k, v in values.items() if type(v) not in _PLAIN}
        except ValueError:  # arrays: == is ambiguous
            changed = set(values)
        if now != then:
            if now[0] != then[0]:
                changed.add("u_time")
            if now[1] != then[1]:
                changed.add("u_timeDelta")
            if now[2] != then[2]:
                changed.add("u_frame")
            if now[3] != then[3]:
                changed.add("u_mouse")
        if camera != seen:
            changed.add(CAMERA)
        return changed


class Keys:
    """The structure key of a frame: what, when it differs, needs another recording."""

    def __init__(self, params: Sequence[str], pingpong: Sequence[str], resources: ResourceSet) -> None:
        """`params`: parameters whose values pick passes, meshes, textures or state; `pingpong`: their resources."""
        self._get = operator.itemgetter(*params) if params else None
        self._pingpong = tuple(pingpong)
        self._textures = resources.textures
        self._fixed = (None, None, None) if not params and not pingpong else None  # the one key of such a build

    def key(self, values: Mapping[str, Value], skip: Collection[str]) -> tuple[Any, ...] | None:
        """None when a value cannot be a key (a list where a bool belongs): that frame is not replayed."""
        if self._fixed is not None and not skip:
            return self._fixed
        textures = self._textures
        key = (
            self._get(values) if self._get is not None else None,
            frozenset(skip) if skip else None,
            tuple(id(textures[n]) for n in self._pingpong) if self._pingpong else None,
        )
        try:
            hash(key)
        except TypeError:
            return None
        return key


class RecordedPass:
    """A pass of a recording: its parameter and sampler uniforms, and which built-ins are due this frame."""

    def __init__(self, recording: Recording, runner: PassRunner) -> None:
        self.recording = recording
        self.program: Program = runner.program
        self.defaults = tuple(runner.param_defaults)
        self.params = frozenset(name for name, _ in self.defaults)
        self.constants: tuple[tuple[str, int], ...] = ()  # sampler units: the same in every frame of a build
        builtins = runner.pass_builtins
        self.builtin_deps = builtins & TIME_BUILTINS
        self.always = _ALWAYS in builtins
        self.context_deps = frozenset((CAMERA, *runner.context_params))
        # when none of these changed (and no one else wrote the program), begin has nothing to write
        self.quiet = self.params | self.builtin_deps | self.context_deps
        self.generation = -1  # program.writes after the last replay; any other count: someone else wrote
        self.builtins_due = self.remake = True
        self.slots: dict[bool, list[BuiltinWrites]] = {False: [], True: []}  # by "per mesh"
        self.single: list[BuiltinWrites] = []  # slots alone of their kind: written by begin, not as ops
        self.op = self.begin  # the first op of the pass in the recording

    @property
    def empty(self) -> bool:
        """No uniforms: its first op has nothing to do."""
        return not (self.defaults or self.constants or self.slots[False] or self.slots[True])

    def begin(self) -> None:
        """First op of the pass: write the parameters that changed and decide which built-ins are due.

        A count of uploads other than the one this replay left means another Renderer lent the
        same program wrote it: then everything is written again.
        """
        frame, program = self.recording.frame, self.program
        changed = frame.changed
        foreign = program.writes != self.generation
        if not (foreign or self.always) and self.quiet.isdisjoint(changed):  # the common frame: nothing to write
            self.remake = self.builtins_due = False
            return
        if foreign or not self.params.isdisjoint(changed):
            values = frame.values
            for name, default in self.defaults:
                program.set(name, values.get(name, default))
        if foreign:
            for name, unit in self.constants:
                program.set(name, unit)
        self.remake = not self.context_deps.isdisjoint(changed)
        self.builtins_due = foreign or self.remake or self.always or not self.builtin_deps.isdisjoint(changed)
        if self.builtins_due:
            for slot in self.single:
                slot()


class BuiltinWrites:
    """The built-ins of one draw: written when an input they follow changed, or at every draw when
    several draws of the pass write them with different values (cube faces, meshes, iterations)."""

    def __init__(self, owner: RecordedPass, names: frozenset[str], dc: DrawContext,
                 remake: Callable[[FrameEnv], DrawContext], mouse_xy: bool) -> None:  # fmt: skip
        self.owner = owner
        self.names = names
        self.dc = dc
        self.remake = remake
        self.mouse_xy = mouse_xy
        self.alternating = False  # set by Recorder.finish

    def __call__(self) -> None:
        owner = self.owner
        if owner.remake:
            self.dc = self.remake(owner.recording.frame.env())
        if owner.builtins_due or self.alternating:
            program = owner.program
            for name, value in self.dc.values(owner.recording.frame.inputs, self.names).items():
                program.set(name, value[:2] if name == "u_mouse" and self.mouse_xy else value)


def _no_env() -> FrameEnv:
    raise RuntimeError("a recording reads its frame only while it plays")


_IDLE = Frame({}, FrameInputs(), frozenset(), _no_env)


class Recording:
    """One recorded frame: its calls in order, the passes it skipped."""

    def __init__(self) -> None:
        self.ops: list[Callable[[], object]] = []
        self.passes: list[RecordedPass] = []
        self.skipped: list[str] = []
        self.frame = _IDLE  # the frame being played, read by the uniform writes

    def play(self, frame: Frame) -> None:
        """Run the frame again: the same GL calls, the uniforms whose inputs changed."""
        self.frame = frame
        try:
            for op in self.ops:
                op()
            for p in self.passes:
                p.generation = p.program.writes
        finally:
            self.frame = _IDLE


class Recorder:
    """Collects the calls of the frame the executor is running (PassRunner reports them)."""

    def __init__(self) -> None:
        self.recording = Recording()
        self._pass: RecordedPass | None = None
        self._written: list[str] = []  # pooled resources written, in order
        self._resources: ResourceSet | None = None

    def call(self, fn: Callable[..., object], *args: Any, **kwargs: Any) -> None:
        """A call that reaches GL, to make again in the same order."""
        self.recording.ops.append(partial(fn, *args, **kwargs) if args or kwargs else fn)

    def begin_pass(self, runner: PassRunner) -> RecordedPass:
        p = self._pass = RecordedPass(self.recording, runner)
        self.recording.passes.append(p)
        self.recording.ops.append(p.op)
        return p

    def written(self, resources: ResourceSet, name: str) -> None:
        """A pooled resource was written: noted for all of them at once at the end of the replay."""
        self._resources = resources
        self._written.append(name)

    def constants(self, pairs: Sequence[tuple[str, int]]) -> None:
        """The sampler units of the pass (the same at every iteration)."""
        self._current().constants = tuple(pairs)

    def builtins(self, names: frozenset[str], dc: DrawContext, remake: Callable[[FrameEnv], DrawContext],
                 mouse_xy: bool, per_mesh: bool) -> None:  # fmt: skip
        owner = self._current()
        slot = BuiltinWrites(owner, names, dc, remake, mouse_xy)
        owner.slots[per_mesh].append(slot)
        self.recording.ops.append(slot)

    def _current(self) -> RecordedPass:
        assert self._pass is not None, "uniforms are recorded inside a pass"
        return self._pass

    def finish(self, skipped: Sequence[str]) -> Recording:
        """The recording, once the frame ran without an error."""
        rec = self.recording
        for p in rec.passes:
            for slots in p.slots.values():
                for slot in slots:
                    slot.alternating = len(slots) > 1
                if len(slots) == 1:  # the same values at every draw of the pass: set once, at its start
                    p.single += slots
        moved = {id(p.op) for p in rec.passes if p.empty} | {id(s) for p in rec.passes for s in p.single}
        rec.ops = [op for op in rec.ops if id(op) not in moved]
        if self._resources is not None:
            rec.ops.append(self._resources.owners_noter(self._resources.owners(self._written)))
        rec.passes = [p for p in rec.passes if not p.empty]
        rec.skipped = list(skipped)
        return rec
