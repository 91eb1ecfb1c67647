"""Benchmark of the distributed kernel (``docs/distributed.md``), against raw Zenoh
between the same two processes, measured in the same run.

Two OS processes: this one (the coordinator, node ``main``) and one worker node
(``w``, started by :class:`~robotschemas.distributed.cluster.LocalCluster`).

* **relay**: ``Pipe = Sink[n] ## (Src[n], Relay)`` with ``Relay = IN[x]<v> :; OUT[y,
  v]`` on ``w`` and the rest on ``main``, in virtual time (then in real time): every
  value crosses to the node and back.  Values/s is ``(n2 - n1) / (t2 - t1)`` over two
  runs of ``n1`` and ``n2`` values (so the run's fixed costs, joining and finishing,
  cancel out); the *handoff latency* is the time per value, one trip ``main -> w -> main``.
* **raw Zenoh**, between the same processes (a schema ``Echo`` placed on ``w`` opens a
  session in the worker's process): a stream of ``--puts`` puts counted there (one-way
  messages/s), and ``--gets`` sequential get/reply round trips (median).
* **loss**: ``--kills`` times, a fresh worker runs ``Forever`` in ``T = DELAY[60] #
  Forever`` (real time), is SIGKILLed, and the time from the kill to its instance's
  abort in the coordinator's trace is taken (median and max).

Targets (issue 13): values/s >= 1/3 of raw Zenoh's put rate; handoff latency within 3x
Zenoh's round trip; loss detected under 1 s.  Run with ``python -m bench --only
distributed`` (``-- --quick`` for a short run).
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
SCHEMAS = str(HERE / "_dist_schemas.py")

RELAY = """\
port x, y: 0..9
schema Src[n]()(x)
schema Sink[n](y)()
Relay = IN[x]<v> :; OUT[y, v]
Pipe[n] = Sink[n] ## (Src[n], Relay)
"""

RAW = """\
schema Echo
schema Until
Raw = Echo # Until
"""

LOSS = """\
schema Forever
T = DELAY[60] # Forever
"""


def relay(cluster: Any, n1: int, n2: int, repeat: int, realtime: bool = False
          ) -> tuple[float, float]:
    """Values/s through the cross-node relay, and the time per value (s)."""
    rates = []
    for _ in range(repeat):
        times = []
        for n in (n1, n2):
            t = time.perf_counter()
            r = cluster.run(RELAY, term=f"Pipe[{n}]", place={"Relay": "w"},
                            realtime=realtime)
            times.append(time.perf_counter() - t)
            moved = sum(1 for e in r.trace.of_kind("transfer") if e["via"] == "y")
            assert r.status == "ok" and moved == n, (r.status, moved)
        rates.append((n2 - n1) / (times[1] - times[0]))
    rate = statistics.median(rates)
    return rate, 1.0 / rate


def raw(cluster: Any, puts: int, gets: int) -> tuple[float, float]:
    """Raw Zenoh between this process and the worker's: puts/s, median round trip."""
    import zenoh

    session = cluster.session
    ready, done = threading.Event(), threading.Event()
    subs = [session.declare_subscriber("bench/ready", lambda s: ready.set()),
            session.declare_subscriber("bench/done", lambda s: done.set())]
    out: dict[str, float] = {}
    flag = Path(os.environ["RS_BENCH_FLAG"])

    def measure() -> None:
        try:
            if not ready.wait(30):
                return
            pub = session.declare_publisher("bench/put",
                                            congestion_control=zenoh.CongestionControl.BLOCK)
            payload = b"x" * 64
            t = time.perf_counter()
            for _ in range(puts):
                pub.put(payload)
            if done.wait(60):
                out["puts"] = puts / (time.perf_counter() - t)
            trips = []
            for _ in range(gets):
                t = time.perf_counter()
                replies = list(session.get("bench/rt", payload=payload, timeout=5.0))
                trips.append(time.perf_counter() - t)
                assert replies
            out["rtt"] = statistics.median(trips)
        finally:
            flag.touch()

    th = threading.Thread(target=measure, daemon=True)
    th.start()
    cluster.run(RAW, "Raw", place={"Echo": "w"}, realtime=True)
    th.join(5)
    for s in subs:
        s.undeclare()
    flag.unlink(missing_ok=True)
    if "puts" not in out or "rtt" not in out:
        raise RuntimeError("the raw Zenoh measurement did not finish")
    return out["puts"], out["rtt"]


def _one_loss() -> float:
    """Kill a fresh worker mid-run; seconds from the kill to its instance's abort."""
    from robotschemas.distributed.cluster import KillAfter, LocalCluster

    with LocalCluster(["v"], schemas=[SCHEMAS]) as c:
        killer = KillAfter(c.pids()["v"], 0.3)
        r = c.run(LOSS, "T", place={"Forever": "v"}, realtime=True, observer=killer)
        [err] = r.errors
        assert "was lost" in err["message"], err
        at = next(e["t"] for e in r.trace.events() if e["kind"] == "error")
        return killer.seen_after(at)


def loss(kills: int) -> list[float]:
    """Seconds from a worker's SIGKILL to its instance's abort, ``kills`` times."""
    return [_one_loss() for _ in range(kills)]


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="bench_distributed")
    ap.add_argument("--quick", action="store_true", help="small counts (a smoke run)")
    ap.add_argument("--values", type=int, default=2000, help="values through the relay")
    ap.add_argument("--puts", type=int, default=20000)
    ap.add_argument("--gets", type=int, default=1000)
    ap.add_argument("--kills", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args(argv)
    if a.quick:
        a.values, a.puts, a.gets, a.kills, a.repeat = 300, 2000, 200, 3, 1
    from robotschemas.distributed.cluster import LocalCluster
    from robotschemas.distributed.transport import free_endpoint

    code = 0
    endpoint = free_endpoint()
    with tempfile.TemporaryDirectory() as tmp:
        # the worker inherits these (its Echo reads them)
        os.environ["RS_BENCH_FLAG"] = str(Path(tmp) / "done")
        os.environ["RS_BENCH_PUTS"] = str(a.puts)
        os.environ["RS_BENCH_ENDPOINT"] = endpoint
        with LocalCluster(["w"], schemas=[SCHEMAS], endpoint=endpoint) as c:
            rate, per_value = relay(c, a.values // 10, a.values, a.repeat)
            real_rate, real_per = relay(c, a.values // 10, a.values, a.repeat, True)
            puts, rtt = raw(c, a.puts, a.gets)
    print(f"relay over two processes: {rate:,.0f} values/s, {per_value * 1e3:.3f} ms per "
          f"value (main -> w -> main)")
    print(f"the same in real time: {real_rate:,.0f} values/s, {real_per * 1e3:.3f} ms per "
          "value")
    print(f"raw Zenoh, same processes: {puts:,.0f} puts/s, round trip {rtt * 1e3:.3f} ms "
          "(median)")
    print(f"ratio values/s / raw puts/s: {rate / puts:.3f} (target >= 0.333)")
    print(f"ratio handoff latency / raw round trip: {per_value / rtt:.2f} (target <= 3)")
    if a.kills:
        times = loss(a.kills)
        print(f"node loss to abort over {len(times)} kills: median "
              f"{statistics.median(times) * 1e3:.1f} ms, max {max(times) * 1e3:.1f} ms "
              "(target < 1000 ms)")
        if max(times) >= 1.0:
            code = 1
    return code
