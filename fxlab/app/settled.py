"""Settled frames: an optimised second process redraws the window's still image.

Mesa's llvmpipe reads GALLIVM_PERF once per process, so the window (which asks for `nopt`
to keep the first frame after an edit fast) cannot also run optimised code. Once the
image's state has stayed the same for a settle delay, the window sends that state to one
background render process (spawned without `nopt`, headless EGL). It rebuilds its Renderer
only when the effect's generation changed, renders exactly that state, writes the output's
texels into a shared-memory block and answers with the state's key. While the key still
equals the window's current one, the window uploads those texels into its output texture
(the image it shows is then the optimised process's); any change falls back to the
window's own frame at once. The two images are the same bytes (docs/performance.md,
`--identical`).

The process must never take the window down: a crash, a failed build or a hang is one log
line and the window keeps its own frames; the process is started again lazily, a few
times at most.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import queue
import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from multiprocessing import get_context
from multiprocessing.connection import Connection
from multiprocessing.shared_memory import SharedMemory
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from multiprocessing.process import BaseProcess

    from fxlab.app.session import Session
    from fxlab.effects import Effect

ENV_DELAY = "FXLAB_SETTLE_S"
DEFAULT_DELAY_S = 1.0
HANG_S = 120.0  # a request unanswered this long (an optimised build of a big effect on a loaded machine) is a hang
MAX_STARTS = 3  # the process is started at most this many times per window
START_S = 60.0  # the new process must say hello (imports and a GL context) within this


class SettleError(ValueError):
    """A settle delay that is not a number of seconds, 0 or 'off'."""


def settle_delay(text: str | None) -> float | None:
    """The settle delay in seconds from the option's text; None when off ('0', 'off'); default when unset."""
    if text is None or not text.strip():
        return DEFAULT_DELAY_S
    t = text.strip().lower()
    if t in ("off", "no", "false"):
        return None
    try:
        value = float(t)
    except ValueError:
        raise SettleError(f"settle delay {text!r} is not a number of seconds (or 0 / off)") from None
    if value != value or value < 0 or value > 3600:
        raise SettleError(f"settle delay {text!r} must lie in 0..3600 seconds (0 switches it off)")
    return None if value == 0 else value


def resolve_delay(value: float | str | None) -> float | None:
    """The delay from a caller: "env" reads FXLAB_SETTLE_S, other text is parsed, a number is seconds (0: off)."""
    if value == "env":
        return settle_delay(os.environ.get(ENV_DELAY))
    if isinstance(value, str):
        return settle_delay(value)
    return None if value is None or value <= 0 else float(value)


def optimised_perf(value: str | None) -> str | None:
    """GALLIVM_PERF for the optimised process: the window's flags less `nopt` (None when nothing is left).

    Other flags (brilinear, no_filter_hacks, ...) change images, so they stay: both processes
    must draw the same bytes.
    """
    if not value:
        return None
    kept = [f for f in (x.strip() for x in value.split(",")) if f and f != "nopt"]
    return ",".join(kept) or None


def effect_fingerprint(effect: Effect) -> str:
    """What the effect's build depends on in text: its graph and every expanded shader stage.

    The process loads the effect from disk again; a file saved in between would give another
    build under the same generation, so a fingerprint that differs means "not this state".
    """
    h = hashlib.sha256(repr(effect.spec).encode())
    for name in sorted(effect.sources):
        for stage, src in sorted(effect.sources[name].stages().items()):
            h.update(f"\0{name}\0{stage}\0".encode())
            h.update(src.text.encode())
    return h.hexdigest()


def settle_blocker(session: Session, showing_output: bool) -> str | None:
    """Why the current image cannot be a settled frame (None when it can)."""
    r = session.renderer
    if r is None or session.broken:
        return "no good build"
    if session.animating:
        return "animating"  # every frame is a new state: the window draws them itself
    if not showing_output:
        return "showing a resource"
    if session.compare.mode != "off":
        return "compare view"
    if any(res.persistent for res in session.effect.spec.resources.values()):
        return "reads its previous frame"  # the image depends on the window's history, not only its state
    out = r.textures.get(r.plan.effect.output)
    if out is None or out.kind != "2d":
        return "output is not a 2d texture"
    return None


# -- the protocol (pickled over pipes) ------------------------------------------------------


@dataclass(frozen=True)
class Request:
    """Everything the process needs to draw one state, and the key the window compares."""

    ident: int
    key: tuple[Any, ...]
    generation: int
    ref: str
    project: Any  # fxlab.project.Project
    fingerprint: str
    meshes: dict[str, str]
    environments: dict[str, Any]  # resource -> fxlab.app.env_override.EnvOverride
    values: dict[str, Any]
    inputs: Any  # fxlab.runtime.frame.FrameInputs
    size: tuple[int, int]
    skip: frozenset[str]
    shm: str
    capacity: int


@dataclass(frozen=True)
class Reply:
    ident: int
    key: tuple[Any, ...]
    ok: bool
    nbytes: int = 0
    error: str = ""
    built: bool = False  # this request rebuilt the process's Renderer
    build_ms: float = 0.0
    render_ms: float = 0.0
    rss_kb: int = 0


@dataclass(frozen=True)
class Timing:
    """After a build, the same frame once more: its time without the first draw's JIT compile."""

    ident: int
    render_ms: float


@dataclass(frozen=True)
class Hello:
    pid: int
    perf: str | None  # GALLIVM_PERF as the process's driver read it
    renderer: str


def _rss_kb() -> int:
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    except (OSError, ValueError, IndexError):
        pass
    return 0


class _Child:
    """The process's side: one optimised Renderer, rebuilt when the window's generation changes."""

    def __init__(self) -> None:
        from fxlab.gl.context import create_headless_context

        self.ctx = create_headless_context()
        self.renderer: Any = None
        self.build: tuple[str, int, str] | None = None  # (ref, generation, fingerprint) of the Renderer
        self.size: tuple[int, int] | None = None
        self.block: SharedMemory | None = None

    def serve(self, req: Request) -> Reply:
        from fxlab.app.env_override import with_environments
        from fxlab.app.mesh_override import with_meshes
        from fxlab.effects import load_effect
        from fxlab.runtime.executor import Renderer

        t0 = time.perf_counter()
        built = False
        build = (req.ref, req.generation, req.fingerprint)
        if self.renderer is None or build != self.build:
            if self.renderer is not None:
                self.renderer.release()
                self.renderer, self.build = None, None
            effect = load_effect(req.ref, req.project)
            effect = with_environments(with_meshes(effect, req.meshes), req.environments)
            if effect_fingerprint(effect) != req.fingerprint:
                return Reply(req.ident, req.key, False, error="the effect's files changed since the window built it")
            self.renderer = Renderer(self.ctx, effect, req.size)
            self.build, self.size, built = build, req.size, True
        elif req.size != self.size:
            self.renderer.resize(req.size)
            self.size = req.size
        t1 = time.perf_counter()
        self.renderer.render(req.values, req.inputs, skip=req.skip)
        tex = self.renderer.textures[self.renderer.plan.effect.output]
        data = tex.read_raw()
        t2 = time.perf_counter()
        if len(data) > req.capacity:
            return Reply(req.ident, req.key, False, error=f"image of {len(data)} bytes exceeds the block")
        if self.block is None or self.block.name != req.shm:
            if self.block is not None:
                self.block.close()
            self.block = SharedMemory(name=req.shm)
        buf = self.block.buf
        assert buf is not None
        buf[: len(data)] = data
        return Reply(req.ident, req.key, True, nbytes=len(data), built=built, build_ms=(t1 - t0) * 1000.0,
                     render_ms=(t2 - t1) * 1000.0, rss_kb=_rss_kb())

    def again(self, req: Request) -> Timing:
        """Render the state just answered again (nothing written): the optimised frame's steady time."""
        t0 = time.perf_counter()
        self.renderer.render(req.values, req.inputs, skip=req.skip)
        self.renderer.textures[self.renderer.plan.effect.output].read_raw()
        return Timing(req.ident, (time.perf_counter() - t0) * 1000.0)

    def close(self) -> None:
        if self.renderer is not None:
            self.renderer.release()
        if self.block is not None:
            self.block.close()


def child_main(requests: Connection, replies: Connection, perf: str | None) -> None:
    """The optimised process: answer requests until the window closes its pipe."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl+C in the terminal is the window's to handle
    with contextlib.suppress(OSError):
        os.nice(10)  # an extra: when both want the CPU (an edit while it builds), the window's frame goes first
    if perf is None:
        os.environ.pop("GALLIVM_PERF", None)
    else:
        os.environ["GALLIVM_PERF"] = perf  # before the driver loads: Mesa reads it once
    from fxlab.gl.context import renderer_info

    child = _Child()
    replies.send(Hello(os.getpid(), os.environ.get("GALLIVM_PERF"), renderer_info(child.ctx).renderer))
    try:
        while True:
            try:
                req = requests.recv()
            except (EOFError, OSError):
                break
            if req is None:
                break
            try:
                reply = child.serve(req)
            except Exception as exc:  # noqa: BLE001 - a broken build is an answer, not the process's end
                messages = getattr(exc, "messages", None)
                text = "; ".join(messages) if messages else f"{type(exc).__name__}: {exc}"
                reply = Reply(req.ident, req.key, False, error=text.splitlines()[0] if text else "failed")
            replies.send(reply)
            if reply.ok and reply.built:
                with contextlib.suppress(Exception):  # only a figure for the tag; a failure here is not news
                    replies.send(child.again(req))
    finally:
        child.close()


# -- the window's side ------------------------------------------------------------------------


@dataclass
class Clock:
    """When the image's key last changed, and whether it has stood still for the delay (pure)."""

    delay: float
    key: tuple[Any, ...] | None = None
    since: float = 0.0

    def observe(self, key: tuple[Any, ...] | None, now: float) -> bool:
        """Note the current key; True when it changed."""
        if key != self.key:
            self.key, self.since = key, now
            return True
        return False

    def due(self, now: float) -> bool:
        return self.key is not None and now - self.since >= self.delay

    def remaining(self, now: float) -> float:
        return max(0.0, self.delay - (now - self.since))


@dataclass
class Pending:
    request: Request
    sent: float


@dataclass
class SettledStats:
    """What a test or benchmark asks: the last answered request and when its frame was shown."""

    requests: int = 0
    shown: int = 0  # frames uploaded from the process
    last_render_ms: float = 0.0
    steady: bool = False  # last_render_ms is a frame without the JIT compile (not the first after a build)
    last_build_ms: float = 0.0
    builds: int = 0  # answers for which the process built its Renderer anew
    last_upload_ms: float = 0.0  # copy out of the block and upload into the window's output texture
    settled_at: float | None = None  # when the shown state became due (monotonic)
    shown_at: float | None = None  # when its frame was uploaded
    rss_kb: int = 0
    digest: str | None = None  # sha256 of the bytes the process wrote for the shown frame
    starts: int = 0
    log: list[str] = field(default_factory=list)


class SettledFrames:
    """The window's half: settle detection, one request in flight, upload of matching answers."""

    def __init__(self, delay: float | None, log: Callable[[str, str], Any],
                 wake: Callable[[], None] | None = None, *, hang_s: float = HANG_S) -> None:
        self._delay = delay
        self.clock = Clock(delay or 0.0)
        self._log = log
        self._wake = wake
        self.hang_s = hang_s
        self.stats = SettledStats()
        self.proc: BaseProcess | None = None
        self.hello: Hello | None = None
        self._send: Connection | None = None
        self._replies: queue.Queue[Hello | Reply | Timing | None] = queue.Queue()
        self._reader: threading.Thread | None = None
        self._started_at = 0.0
        self._hello_at = 0.0
        self.block: SharedMemory | None = None
        self.pending: Pending | None = None
        self._ident = 0
        self._epoch = 0  # counts effect switches (forget)
        self._asked: tuple[Any, ...] | None = None  # the key last sent (not asked again)
        self._failed: set[tuple[int, str]] = set()  # (generation, fingerprint) the process could not build
        self._ready: tuple[tuple[Any, ...], int] | None = None  # (key, nbytes) the block holds
        self._shown: tuple[tuple[Any, ...], int] | None = None  # (key, session.rendered_frames) on screen
        self._fp: tuple[tuple[int, int], str] | None = None  # ((generation, id(effect)), fingerprint)
        self.given_up = False

    # -- status -----------------------------------------------------------------------------

    @property
    def delay(self) -> float | None:
        """Seconds the image must stand still before it is sent (None: off)."""
        return self._delay

    @delay.setter
    def delay(self, value: float | None) -> None:
        self._delay = value
        self.clock.delay = value or 0.0
        if value is None:
            self._shown = None

    @property
    def enabled(self) -> bool:
        return self.delay is not None and not self.given_up

    def showing(self, session: Session) -> bool:
        """The frame on screen is the optimised process's render of the current state."""
        return self._shown is not None and self._shown == (self.key(session), session.rendered_frames)

    def status(self, session: Session) -> str:
        if self.delay is None:
            return "off"
        if self.given_up:
            return "unavailable"
        if self.showing(session):
            return "optimised"
        if self.pending is not None:
            return "rendering"
        return "window"

    def report(self, session: Session) -> dict[str, Any]:
        s = self.stats
        return {"status": self.status(session), "delay": self.delay, "pid": self.hello.pid if self.hello else None,
                "perf": self.hello.perf if self.hello else None,
                "window_perf": os.environ.get("GALLIVM_PERF"), "alive": self.alive(),
                "shown_key": None if self._shown is None else repr(self._shown[0]),
                "key": repr(self.key(session)), "requests": s.requests, "shown": s.shown,
                "render_ms": s.last_render_ms, "steady": s.steady, "build_ms": s.last_build_ms, "builds": s.builds,
                "rss_kb": s.rss_kb,
                "digest": s.digest, "starts": s.starts, "settled_at": s.settled_at, "shown_at": s.shown_at,
                "log": list(s.log)}

    def key(self, session: Session) -> tuple[Any, ...]:
        """The session's image key, and which session: after an effect switch an equal key is another image."""
        return (self._epoch, str(session.effect.ref), *session.image_key())

    def tag(self, session: Session) -> str:
        """What the viewport shows after the frame time: 'optimised' and the process's frame time once known."""
        if not self.showing(session):
            return ""
        return f"optimised {self.stats.last_render_ms:.0f} ms" if self.stats.steady else "optimised"

    def alive(self) -> bool:
        return self.proc is not None and self.proc.is_alive()

    def wait_hint(self, now: float) -> float | None:
        """Seconds until the settle delay runs out (the window's idle wait should wake then)."""
        if not self.enabled or self.clock.key is None or self.pending is not None or self.clock.key == self._asked:
            return None
        return self.clock.remaining(now)

    # -- the process ----------------------------------------------------------------------------

    def start(self) -> bool:
        """Start the process (in the background: its hello arrives later); False when it may not."""
        if not self.enabled or self.proc is not None:
            return self.proc is not None
        if self.stats.starts >= MAX_STARTS:
            self._note("warning", f"optimised frames: the render process failed {MAX_STARTS} times; "
                                  "the window draws every frame itself")
            self.given_up = True
            return False
        mp = get_context("spawn")
        req_read, req_write = mp.Pipe(duplex=False)
        rep_read, rep_write = mp.Pipe(duplex=False)
        perf = optimised_perf(os.environ.get("GALLIVM_PERF"))
        proc = mp.Process(target=child_main, args=(req_read, rep_write, perf), name="fxlab-settled", daemon=True)
        try:
            proc.start()
        except Exception as exc:  # noqa: BLE001 - no process: the window carries on alone
            self.stats.starts += 1
            self._note("warning", f"optimised frames: cannot start the render process ({exc})")
            return False
        req_read.close()
        rep_write.close()
        self.stats.starts += 1
        self.proc, self._send, self.hello = proc, req_write, None
        self._started_at = time.monotonic()
        self._replies = queue.Queue()
        self._reader = threading.Thread(target=self._read, args=(rep_read, self._replies), daemon=True,
                                        name="fxlab-settled-reader")
        self._reader.start()
        return True

    def wait_started(self, timeout: float) -> bool:
        """Block until the process has said hello (benchmarks; the window never waits for it)."""
        deadline = time.monotonic() + timeout
        while self.hello is None and self.proc is not None and time.monotonic() < deadline:
            try:
                item = self._replies.get(timeout=0.05)
            except queue.Empty:
                continue
            if isinstance(item, Hello):
                self.hello, self._hello_at = item, time.monotonic()
            elif item is None:
                self._stop("the render process exited while starting")
        return self.hello is not None

    def _read(self, conn: Connection, into: queue.Queue[Hello | Reply | Timing | None]) -> None:
        """The reader thread: the only reader of the reply pipe; wakes the window on each answer."""
        while True:
            try:
                item = conn.recv()
            except (EOFError, OSError):
                into.put(None)
                break
            except Exception:  # noqa: BLE001 - an unreadable answer ends this process's use
                into.put(None)
                break
            into.put(item)
            if self._wake is not None:
                self._wake()
        conn.close()
        if self._wake is not None:
            self._wake()

    def _stop(self, why: str | None) -> None:
        """End the process (it died, hung or the window closes); `why` is logged once."""
        proc, self.proc = self.proc, None
        if self._send is not None:
            with contextlib.suppress(OSError, ValueError):
                self._send.send(None)
            self._send.close()
            self._send = None
        if proc is not None:
            proc.join(timeout=2.0 if why is None else 0.1)
            if proc.is_alive():
                proc.kill()
                proc.join(timeout=5.0)
        if self._reader is not None:
            self._reader.join(timeout=2.0)
            self._reader = None
        self.pending = None
        self.hello = None
        if why:
            self._note("warning", f"optimised frames: {why}; the window draws its own frames")

    def _note(self, level: str, text: str) -> None:
        self.stats.log.append(text)
        with contextlib.suppress(Exception):  # logging must not fail the frame
            self._log(level, text)

    def _block_for(self, nbytes: int) -> SharedMemory:
        if self.block is None or self.block.size < nbytes:
            if self.block is not None:
                self.block.close()
                self.block.unlink()
            self.block = SharedMemory(create=True, size=max(nbytes, 1))
            self._ready = None
        return self.block

    # -- each frame --------------------------------------------------------------------------------

    def step(self, session: Session, showing_output: bool = True, now: float | None = None) -> bool:
        """After the window's render: take answers, upload a matching one, send a due state.

        True when an optimised frame was uploaded this call.
        """
        if not self.enabled:
            return False
        now = time.monotonic() if now is None else now
        try:
            return self._step(session, showing_output, now)
        except Exception as exc:  # noqa: BLE001 - the optimised frames are an extra; the window goes on
            self._stop(f"stopped after an error ({type(exc).__name__}: {exc})")
            return False

    def _step(self, session: Session, showing_output: bool, now: float) -> bool:
        uploaded = self._answers(session, now)
        blocker = settle_blocker(session, showing_output)
        key = None if blocker is not None else self.key(session)
        self.clock.observe(key, now)
        if key is None:
            return uploaded
        if self._shown is not None and self._shown[0] == key:
            if self._shown[1] != session.rendered_frames and self._ready is not None and self._ready[0] == key:
                uploaded = self._upload(session, key, self._ready[1], now) or uploaded  # the window drew over it
            return uploaded
        if self._ready is not None and self._ready[0] == key and self.pending is None:
            return self._upload(session, key, self._ready[1], now) or uploaded
        waited = now - max(self.pending.sent, self._hello_at) if self.pending is not None else 0.0
        if self.pending is not None and self.hello is not None and waited > self.hang_s:
            self._stop(f"the render process did not answer within {self.hang_s:.0f} s (stopped)")
            return uploaded
        if self.proc is not None and self.hello is None and now - self._started_at > START_S:
            self._stop(f"the render process did not start within {START_S:.0f} s")
            return uploaded
        if self.pending is None and self.clock.due(now) and key != self._asked:
            self._request(session, key, now)
        return uploaded

    def _answers(self, session: Session, now: float) -> bool:
        uploaded = False
        while True:
            try:
                item = self._replies.get_nowait()
            except queue.Empty:
                break
            if item is None:
                if self.proc is not None:
                    code = self.proc.exitcode
                    self.proc.join(timeout=0.5)
                    code = self.proc.exitcode if code is None else code
                    self._stop(f"the render process exited (code {code})")
                break
            if isinstance(item, Hello):
                self.hello, self._hello_at = item, now
                continue
            if isinstance(item, Timing):
                if item.ident == self._ident:
                    self.stats.last_render_ms, self.stats.steady = item.render_ms, True
                continue
            pending = self.pending
            if pending is None or item.ident != pending.request.ident:
                continue  # the answer to a request of the effect before a switch
            self.pending = None
            self.stats.rss_kb = item.rss_kb or self.stats.rss_kb
            if not item.ok:
                req = pending.request
                self._failed.add((req.generation, req.fingerprint))
                self._note("warning", f"optimised frames: the render process could not draw this build "
                                      f"({item.error}); the window draws its own frames")
                continue
            self.stats.last_render_ms, self.stats.last_build_ms = item.render_ms, item.build_ms
            self.stats.steady = not item.built
            self.stats.builds += int(item.built)
            self._ready = (item.key, item.nbytes)
            if item.key == self.key(session) and settle_blocker(session, True) is None:
                uploaded = self._upload(session, item.key, item.nbytes, now) or uploaded
        return uploaded

    def _request(self, session: Session, key: tuple[Any, ...], now: float) -> None:
        from fxlab.runtime.supersample import supersampled_size

        r = session.renderer
        assert r is not None
        fingerprint = self._fingerprint(session)
        if (session.generation, fingerprint) in self._failed:
            self._asked = key
            return
        if self.proc is None and not self.start():
            return
        out = r.textures[r.plan.effect.output]
        nbytes = out.raw_size()
        block = self._block_for(nbytes)
        self._ident += 1
        req = Request(self._ident, key, session.generation, str(session.effect.ref), session.project, fingerprint,
                      dict(session.mesh_overrides), dict(session.env_overrides), dict(session.model.frame_values()),
                      session.inputs(), supersampled_size(session.size, session.ss), frozenset(session.disabled),
                      block.name, block.size)
        assert self._send is not None
        try:
            self._send.send(req)
        except (OSError, ValueError) as exc:
            self._stop(f"cannot reach the render process ({exc})")
            return
        self._asked = key
        self._ready = None  # the block is the process's until it answers
        self.pending = Pending(req, now)
        self.stats.requests += 1
        self.stats.settled_at = self.clock.since + self.clock.delay

    def _fingerprint(self, session: Session) -> str:
        cached = self._fp
        if cached is not None and cached[0] == (session.generation, id(session.effect)):
            return cached[1]
        fp = effect_fingerprint(session.effect)
        self._fp = ((session.generation, id(session.effect)), fp)
        return fp

    def _upload(self, session: Session, key: tuple[Any, ...], nbytes: int, now: float) -> bool:
        r = session.renderer
        if r is None or self.block is None:
            return False
        out = r.textures[r.plan.effect.output]
        if out.raw_size() != nbytes:
            return False
        t0 = time.perf_counter()
        buf = self.block.buf
        assert buf is not None
        data = bytes(buf[:nbytes])
        out.write_raw(data)
        self.stats.last_upload_ms = (time.perf_counter() - t0) * 1000.0
        self._shown = (key, session.rendered_frames)
        self.stats.shown += 1
        self.stats.shown_at = now
        self.stats.digest = hashlib.sha256(data).hexdigest()
        return True

    def forget(self) -> None:
        """The window switched effects: nothing shown or asked belongs to the new one."""
        self._shown = self._ready = self._asked = None
        self.pending = None  # its answer belongs to the effect before (a later one waits behind it in the pipe)
        self._epoch += 1
        self.clock = Clock(self.delay or 0.0)

    def close(self) -> None:
        """Stop the process and unlink the block (the window closes)."""
        self._stop(None)
        if self.block is not None:
            self.block.close()
            with contextlib.suppress(FileNotFoundError):
                self.block.unlink()
            self.block = None
