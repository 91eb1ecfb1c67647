"""Schemas of ``bench_distributed`` (loaded by the coordinator and its worker node)."""

from __future__ import annotations

import asyncio
import os

from robotschemas.kernel import schema


@schema("Src[n]()(x)")
async def src(ctx, n):
    """Writes 0, 1, ..., n-1 on x as fast as they are taken."""
    for i in range(n):
        await ctx.write("x", i % 10)


@schema("Sink[n](y)()")
async def sink(ctx, n):
    """Reads n values on y, then ends."""
    for _ in range(n):
        await ctx.read("y")


@schema("Echo")
async def echo(ctx):
    """Raw Zenoh in the worker's process, for the peer figures: a session of its own
    (connected to ``RS_BENCH_ENDPOINT``) that answers gets on ``bench/rt`` and counts
    puts on ``bench/put`` (``bench/done`` after ``RS_BENCH_PUTS`` of them)."""
    import zenoh

    conf = zenoh.Config()
    conf.insert_json5("mode", '"peer"')
    conf.insert_json5("scouting/multicast/enabled", "false")
    conf.insert_json5("connect/endpoints", f'["{os.environ["RS_BENCH_ENDPOINT"]}"]')
    conf.insert_json5("listen/endpoints", '["tcp/127.0.0.1:0"]')
    session = zenoh.open(conf)
    want = int(os.environ["RS_BENCH_PUTS"])
    seen = [0]
    done = session.declare_publisher("bench/done")

    def on_put(sample: object) -> None:
        seen[0] += 1
        if seen[0] == want:
            done.put(b"done")

    def on_get(query: object) -> None:
        query.reply("bench/rt", query.payload.to_bytes() if query.payload else b"")  # type: ignore[attr-defined]

    sub = session.declare_subscriber("bench/put", on_put)
    qbl = session.declare_queryable("bench/rt", on_get)
    ready = session.declare_publisher("bench/ready")
    try:
        while True:
            ready.put(b"ready")
            await ctx.sleep(0.2)
    finally:
        sub.undeclare()
        qbl.undeclare()
        session.close()


@schema("Forever")
async def forever(ctx):
    """Runs until it is killed (or its node is lost)."""
    await asyncio.Event().wait()


@schema("Until")
async def until(ctx):
    """Ends when the file ``RS_BENCH_FLAG`` exists (the raw measurement is over)."""
    flag = os.environ["RS_BENCH_FLAG"]
    while not os.path.exists(flag):
        await ctx.sleep(0.05)
