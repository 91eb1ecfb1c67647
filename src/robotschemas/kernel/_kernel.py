"""The kernel: one run of a lowered plan, stepped one step at a time and settled at once.

The kernel is three concerns mixed into one object, each in its own module: taking
steps (``_stepping``: the queue of poked watchers, slot operations, the run's
environment), the settle order (``_settle``: how the consequences of a step reach the
processes, as in the analyser), and recording (``_recording``: the flat event record).
This module runs the loop, owns the run's tasks and decides when and how the run ends;
``_stuck`` says what a stuck run waits for.

Structured clean-up: every Python schema instance and environment is an asyncio task
of the run; killing an instance cancels its task at once (it can take no further step),
and the run does not return before every task of the loop (the kernel's, and any that
a schema started) has finished.  A task that ignores its cancellation is given
:data:`CANCEL_GRACE` to finish once the run is over, and is then left behind and
reported by name (``RunResult.left_behind``), never waited for forever.
"""

from __future__ import annotations

import asyncio
import contextlib
import gc
import random
import traceback
import weakref
from collections import deque
from collections.abc import Coroutine, Sequence
from typing import Any

from .._limits import deep_recursion
from ..errors import RSError
from ..expressions import Value
from ._clock import Clock, make_loop
from ._core import STATUS_TEXT, Ctx, Proc, Slot, TickEffect, Watcher, XScope
from ._operators import spawn
from ._plan import Plan
from ._python import EnvironmentContext
from ._recording import Recording, event_limit_reason
from ._settle import Settling
from ._stepping import Feeder, OutputReader, Stepping
from ._stuck import collect_waits
from ._trace import STOP
from ._why import explain
from .api import SchemaSet

__all__ = ["CANCEL_GRACE", "Kernel"]

#: how long (loop time: units in virtual time, seconds in real time) a cancelled task
#: may take to finish once the run is over
CANCEL_GRACE = 1.0


class Kernel(Settling, Recording, Stepping):
    """One run of a compiled plan (use :func:`robotschemas.kernel.run`)."""

    depth = 0  # the root's parent

    def __init__(self, plan: Plan, schemas: SchemaSet, *, seed: int = 0,
                 until: float | None = None, realtime: bool = False,
                 time_scale: float = 1.0, inputs: Sequence[tuple[str, Value, float]] = (),
                 ran_mean: float = 1.0, max_instant_steps: int = 5_000_000,
                 max_events: int | None = None, record: bool = True) -> None:
        self.plan = plan
        self.schemas = schemas
        self.base_env = plan.base_env
        self.seed = seed
        self.rng = random.Random(seed)
        self.world_rng = random.Random(f"world:{seed}")
        self.until = until
        self.realtime = realtime
        self.time_scale = time_scale
        self.inputs = sorted(inputs, key=lambda x: x[2])
        self.ran_p = 1.0 / (1.0 + max(0.0, ran_mean))
        self.max_instant_steps = max_instant_steps
        self.max_events = max_events
        self.jobs: deque[Watcher] = deque()
        self.pending: list[Proc] = []
        self.dirty: list[Any] = []  # Definition 7 scopes to normalise
        self.touched: list[Any] = []  # scopes whose holder counts the step changed
        self.deferred: list[Any] = []  # scopes whose ending waits for their normalisation
        #: the events, flat: each is its kind then its fields (see ``_trace.WIDTH``); all
        #: of them, or (``record`` off) only input, output, error, note and stop
        self.trace: list[Any] = []
        self.full = record
        self._counted = (0, 0)  # (events, position) counted so far in ``trace``
        self.outputs: list[tuple[str, Value, float]] = []
        self.errors: list[tuple[int, str]] = []
        self.said: list[tuple[str, float, int, str, dict[str, Any] | None]] = []
        self._whos: dict[int, dict[str, Any]] = {}
        self.steps = 0
        self.steps_mark = 0
        self.zdepth = 0
        self.next_id = 0
        self.drain_pending = False
        self.finished = False
        self.status = "running"
        self.reason = ""
        self.end_time = 0.0
        self.final_binds: dict[str, Value] = {}
        self.waiting: list[dict[str, Any]] = []
        self.envs: list[EnvironmentContext] = []
        self.live_tasks: set[asyncio.Task[Any]] = set()
        self._labels: dict[asyncio.Task[Any], str] = {}  # task -> what a user calls it
        #: task -> the task that started it (weakly: finished tasks are not kept)
        self._starters: weakref.WeakKeyDictionary[asyncio.Task[Any], asyncio.Task[Any]] = \
            weakref.WeakKeyDictionary()
        self._abandoned: set[asyncio.Task[Any]] = set()
        self.tasks_created = 0
        self.task_ends: dict[str, float] = {}  # task name -> when it finished
        #: tasks still running after the run and its grace period (their names)
        self.left_behind: list[str] = []
        #: tasks started by schemas, not by the kernel, that outlived the run
        self.stray_tasks: list[str] = []
        self.world: Any = None
        self.top: dict[str, Slot] = {}
        self.root: Proc | None = None
        #: the process whose own end ended the run (None: stopped, stuck, interrupted),
        #: and the chain of ends that decided its status (``_why.explain``)
        self.decider: Proc | None = None
        self.cause: dict[str, Any] | None = None
        self._victims: list[list[int]] = []
        self._timers: list[asyncio.TimerHandle] = []
        self.feeders: dict[str, Feeder] = {}
        self._readers: list[OutputReader] = []
        self._crash: BaseException | None = None

    # ------------------------------------------------------------------ run
    def run(self) -> None:
        """Run to the end (ok, abort), to ``until``, until stuck, or until interrupted
        (Ctrl-C: status ``interrupted``, with everything recorded so far)."""
        loop, selector = make_loop(not self.realtime)
        self.loop = loop
        loop.set_task_factory(self._new_task)
        self.clock = Clock(loop, selector, not self.realtime, self.time_scale, self.until)
        # virtual time is exact at every event (ticks are processed as time jumps)
        self.now = loop.time if not self.realtime else self.clock.now  # type: ignore[method-assign]
        self.clock.jumped = self._time_moved
        self.done: asyncio.Future[None] = loop.create_future()
        loop.set_exception_handler(self._loop_error)
        thresholds = gc.get_threshold()
        gc.set_threshold(max(thresholds[0], 20_000), *thresholds[1:])  # few, long-lived
        try:
            with deep_recursion():
                main = loop.create_task(self._main())
                try:
                    loop.run_until_complete(main)
                except KeyboardInterrupt:
                    self._interrupted(main)
        finally:
            gc.set_threshold(*thresholds)
            try:
                loop.run_until_complete(loop.shutdown_asyncgens())
            except KeyboardInterrupt:
                pass
            finally:
                self.clock.host = None
                loop.close()
        if self._crash is not None:
            raise self._crash

    def start_world(self, where: str = "") -> None:
        """Make the run's world with the schemas' world factory, if they have one (an
        error in it stops the run; ``where`` says on which node)."""
        factory = self.schemas.world
        if factory is not None:
            try:
                self.world = factory.fn(self.world_rng)
            except Exception as e:
                raise RSError(f"the world ({factory.where}) failed{where}: "
                              f"{type(e).__name__}: {e}") from None

    async def _main(self) -> None:
        loop = self.loop
        self.clock.t0 = loop.time()
        self.start_world()
        plan = self.plan
        self.top = {p: Slot(p) for p in (*plan.ins, *plan.outs)}
        self._readers = [OutputReader(self, self.top[q], q) for q in plan.outs]
        for p in plan.ins:
            self.feeders[p] = Feeder(self, self.top[p], p)
        self.clock.host = self
        if self.realtime and self.until is not None:
            self._timers.append(loop.call_at(self.clock.to_loop(self.until), self.on_until))
        cx = Ctx(self, False, XScope(self), {}, None)
        self.root = spawn(plan.root, self, self.top, dict(self.base_env), cx)
        self.settle()
        if self.root.status:
            self.child_ended(self.root)
        if not self.finished:
            for port, value, t in self.inputs:
                if t <= 0:
                    self.input_due(port, value)
                else:
                    self._timers.append(loop.call_at(self.clock.to_loop(t), self.input_due,
                                                     port, value))
            for impl in self.schemas.environments:
                env = EnvironmentContext(self, impl.name)
                self.envs.append(env)
                self.spawn_task(self._env_main(impl.fn, env), f"environment {impl.name}")
        await self.done
        await self._end_tasks()
        self.drain()  # outputs written at the very end are still read

    async def _env_main(self, fn: Any, env: EnvironmentContext) -> None:
        try:
            await fn(env)
        except (asyncio.CancelledError, KeyboardInterrupt):
            raise
        except BaseException as e:
            if not self.finished:
                self.record_error(None, f"environment {env.name}: {type(e).__name__}: {e}",
                                  traceback.format_exc())

    def spawn_task(self, coro: Coroutine[Any, Any, None], name: str,
                   label: str | None = None) -> asyncio.Task[None]:
        """Start a task of the run; ``label`` is how reports name it."""
        task = self.loop.create_task(coro, name=name)
        self._labels[task] = label or name
        self.tasks_created += 1
        self.live_tasks.add(task)
        task.add_done_callback(self._task_done)
        return task

    def _new_task(self, loop: asyncio.AbstractEventLoop, coro: Any, **kw: Any
                  ) -> asyncio.Task[Any]:
        """The loop's task factory: it remembers which task started each task, so that a
        task a schema leaves running is reported with the schema's name."""
        task = asyncio.Task(coro, loop=loop, **kw)
        starter = asyncio.current_task(loop)
        if starter is not None:
            self._starters[task] = starter
        return task

    def _task_label(self, task: asyncio.Task[Any]) -> str:
        """How reports name a task: the kernel's name for its own, else the task, what
        it runs and which task started it."""
        label = self._labels.get(task)
        if label is not None:
            return label
        coro = task.get_coro()
        what = getattr(coro, "__name__", None) or type(coro).__name__
        text = f"task {task.get_name()} (running {what}())"
        starter = self._starters.get(task)
        if starter is not None:
            text += f", started by {self._labels.get(starter, starter.get_name())}"
        return text

    def _task_done(self, task: asyncio.Task[Any]) -> None:
        self.live_tasks.discard(task)
        self.task_ends[task.get_name()] = self.loop.time() if not self.realtime \
            else self.clock.now()
        if not task.cancelled():
            exc = task.exception()
            if isinstance(exc, KeyboardInterrupt):  # Ctrl-C inside a task: ``_interrupted``
                pass
            elif exc is not None and self._crash is None:
                self._crash = exc  # a kernel bug inside a task: reported after the run
                self._finish_run("running", "internal error")

    async def _end_tasks(self) -> None:
        """The run is over: cancel every task still running (the kernel's and those a
        schema started), give them :data:`CANCEL_GRACE` to finish, and name those that
        do not."""
        self.clock.host = None  # no more ticks or idle checks: only the grace period
        me = asyncio.current_task()
        ours = set(self.live_tasks)
        tasks = {t for t in asyncio.all_tasks(self.loop) if t is not me and not t.done()}
        self.stray_tasks = sorted(self._task_label(t) for t in tasks - ours)
        for t in tasks:
            t.cancel()
        if not tasks:
            return
        _, left = await asyncio.wait(tasks, timeout=CANCEL_GRACE)
        for t in left:
            t.cancel()  # once more, and then it is left behind
        self._abandoned = set(left)
        self.left_behind = sorted(self._task_label(t) for t in left)

    def _loop_error(self, loop: asyncio.AbstractEventLoop, context: dict[str, Any]) -> None:
        """The loop's exception handler: a task left behind that is destroyed when the
        loop closes is known (``left_behind``); anything else goes to the default."""
        if context.get("task") in self._abandoned:
            return
        loop.default_exception_handler(context)

    def _interrupted(self, main: asyncio.Task[None]) -> None:
        """Ctrl-C: the run ends ``interrupted``, with what happened so far recorded;
        its tasks are cancelled and given their grace period (by ``main``, the run's
        own task, once it sees the run finished; or here, if Ctrl-C ended ``main``)."""
        if not self.finished:
            self._finish_run("interrupted", "interrupted by the user (Ctrl-C)")
        with contextlib.suppress(KeyboardInterrupt):  # a second Ctrl-C: leave them behind
            if main.done():
                self.loop.run_until_complete(self._end_tasks())
            else:
                self.loop.run_until_complete(main)

    # --------------------------------------------------------------- ending
    def children_ended(self, children: list[Proc]) -> None:
        """The root ended by itself: the run is over."""
        self.child_ended(children[0])

    def child_ended(self, child: Proc) -> None:
        if not self.finished:
            self.decider = child  # where ``_why`` starts to say why the run ended
        self._finish_run(STATUS_TEXT[child.status])

    def replace_child(self, old: Proc, new: Proc) -> None:
        """The root handed its place over (a tail handover)."""
        if self.root is old:
            self.root = new

    def _finish_run(self, status: str, reason: str = "") -> None:
        if self.finished:
            return
        self.end_time = self.now()
        if self.decider is not None and not reason:
            reason, self.cause = explain(self.decider, self.errors, self.last_error)
        self.status = status
        self.reason = reason
        root = self.root
        if status == "stuck":
            self.waiting = collect_waits(root, self.feeders)
        if root is not None and not root.status:
            self.final_binds = root.current_binds()
            root.kill("stopped")
        elif root is not None:
            self.final_binds = dict(root.binds)
        self.finished = True
        for r in self._readers:  # outputs written in the last step are read before the stop
            r.step()
        if self.max_events is not None and self.cut_to_bound():
            # never more than max_events events, the stop included
            self.status, self.waiting, self.cause = "running", [], None
            self.reason = event_limit_reason(self.max_events)
        self.trace.extend((STOP, self.end_time, self.status, self.reason))
        for h in self._timers:
            h.cancel()
        if not self.done.done():
            self.done.set_result(None)

    def on_idle(self) -> None:
        """Nothing can run and no timer is set: the run is stuck, unless it only idles
        by design (``INF``: waiting on nothing but time) and a stop time is set, to
        which time then passes."""
        if self.until is not None and self.clock.virtual and all(
                w["waits_for"].startswith("nothing") for w in
                collect_waits(self.root, self.feeders)):
            self.clock.advance_to(self.until)
            self._finish_run("running", "until")
            return
        self._finish_run("stuck")

    def on_until(self) -> None:
        self._finish_run("running", "until")

    def _time_moved(self) -> None:
        self.steps_mark = self.steps

    def run_tick(self, k: int, effects: list[TickEffect]) -> None:
        if self.finished:
            return
        self.steps_mark = self.steps
        for e in effects:
            e.on_tick(k)
        if self.pending or self.dirty:
            self.settle()
        if len(self.trace) > self.flush_at:
            self.flush_trace()

    # ------------------------------------------------------------ randomness
    def choose(self, options: list[Any]) -> Any:
        return options[self.rng.randrange(len(options))]

    def ran_ticks(self) -> int:
        """A geometric number of ticks (mean ``ran_mean``) for RAN."""
        n = 0
        rnd = self.rng.random
        p = self.ran_p
        while rnd() >= p:
            n += 1
        return n
