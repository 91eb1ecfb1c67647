"""Messages between nodes over Zenoh: inboxes, calls with deadlines, liveliness.

Every node of a run has an *inbox*, the key ``rs/<run>/<node>``, and a liveliness token
``rs/<run>/alive/<node>``.  A message is a JSON array ``[kind, call id, sender, body,
events]``: ``body`` is a JSON object, ``events`` the trace events the sender recorded
since its last message (section 4 of ``docs/distributed.md``).  Zenoh delivers the
messages of one sender to one receiver in order.

Zenoh hands samples to callbacks on its own threads; they only decode the message, put
it in :attr:`Transport.inbox` (a thread-safe queue) and wake the node's event loop
through a pipe.  Everything else happens on the loop's thread.

A *call* (:meth:`Transport.call`) sends a message and waits for the ``reply`` with the
same call id.  While it waits it serves every other message that comes (a call from a
third node is answered at once: the one thread of control of a virtual-time run passes
through calls), so two nodes calling each other never deadlock.  Every wait has a
deadline, and a wait on a node whose liveliness token has gone ends at once.

Examples
--------
>>> decode(encode(["lend", 0, "arm", {"sid": [0, 3], "v": 2.5}, []]))
['lend', 0, 'arm', {'sid': [0, 3], 'v': 2.5}, []]
"""

from __future__ import annotations

import contextlib
import itertools
import json
import os
import queue
import socket
import time
from collections.abc import Callable, Iterable
from typing import Any

from ..errors import RSError

__all__ = [
    "DEFAULT_LEASE_MS",
    "Message",
    "PeerLost",
    "Transport",
    "alive_key",
    "decode",
    "encode",
    "free_endpoint",
    "inbox_key",
    "zenoh_config",
]

#: the Zenoh link lease: a peer whose link stays silent this long is lost (a killed
#: process closes its links at once; a cut network is seen after the lease)
DEFAULT_LEASE_MS = 600
#: keep-alive messages per lease
KEEP_ALIVES = 4

Message = list[Any]


class PeerLost(RSError):
    """A node was lost (its liveliness token went) or did not answer in time."""

    def __init__(self, node: str, why: str) -> None:
        super().__init__(f"node '{node}' {why}")
        self.node = node
        self.why = why


def inbox_key(run: str, node: str) -> str:
    return f"rs/{run}/{node}"


def alive_key(run: str, node: str) -> str:
    return f"rs/{run}/alive/{node}"


def encode(msg: Message) -> bytes:
    return json.dumps(msg, separators=(",", ":"), allow_nan=False).encode()


def decode(data: bytes) -> Message:
    msg = json.loads(data)
    if not isinstance(msg, list) or len(msg) != 5:
        raise ValueError("not a message")
    return msg


def free_endpoint() -> str:
    """A TCP endpoint on 127.0.0.1 with a port that was free a moment ago."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    return f"tcp/127.0.0.1:{port}"


def zenoh_config(*, listen: Iterable[str] = (), connect: Iterable[str] = (),
                 config_file: str | None = None, lease_ms: int = DEFAULT_LEASE_MS) -> Any:
    """A Zenoh configuration for a node: peer mode, multicast scouting off, the given
    endpoints, a short link lease (fast loss detection); ``config_file`` (JSON5, Zenoh's
    own format) is read first."""
    import zenoh

    if config_file is not None:
        try:
            conf = zenoh.Config.from_file(config_file)
        except Exception as e:  # zenoh raises its own error types
            raise RSError(f"cannot read the Zenoh configuration {config_file}: {e}") \
                from None
    else:
        conf = zenoh.Config()
    conf.insert_json5("mode", '"peer"')
    conf.insert_json5("scouting/multicast/enabled", "false")
    conf.insert_json5("listen/endpoints", json.dumps(list(listen)))
    conf.insert_json5("connect/endpoints", json.dumps(list(connect)))
    conf.insert_json5("transport/link/tx/lease", str(lease_ms))
    conf.insert_json5("transport/link/tx/keep_alive", str(KEEP_ALIVES))
    return conf


def open_session(conf: Any, what: str) -> Any:
    import zenoh

    try:
        return zenoh.open(conf)
    except Exception as e:
        raise RSError(f"cannot open a Zenoh session for {what}: {e}") from None


class Transport:
    """The messages of one node of one run (see the module doc).

    ``serve`` is called on the loop's thread for every message that is not the reply a
    :meth:`call` waits for; ``lost`` names the nodes whose liveliness token has gone.
    """

    def __init__(self, session: Any, run: str, name: str, timeout: float) -> None:
        import zenoh

        self.session = session
        self.run = run
        self.name = name
        self.timeout = timeout
        self.inbox: queue.SimpleQueue[Message] = queue.SimpleQueue()
        self.rfd, self.wfd = os.pipe()
        os.set_blocking(self.rfd, False)
        os.set_blocking(self.wfd, False)
        self.serve: Callable[[Message], None] = lambda m: None
        self.lost: set[str] = set()
        self.alive: set[str] = set()
        self._pubs: dict[str, Any] = {}
        self._ids = itertools.count(1)
        self._stash: dict[int, Message] = {}  # replies for calls of outer frames
        self._waiting: list[int] = []
        self.sent = 0
        self.closed = False
        self._kind_put = zenoh.SampleKind.PUT
        self._block = zenoh.CongestionControl.BLOCK
        self._sub = session.declare_subscriber(inbox_key(run, name), self._on_sample)
        self._live_sub = session.liveliness().declare_subscriber(
            f"rs/{run}/alive/*", self._on_live, history=True)
        self._token = session.liveliness().declare_token(alive_key(run, name))

    # --------------------------------------------------------- zenoh threads
    def _on_sample(self, sample: Any) -> None:
        try:
            msg = decode(sample.payload.to_bytes())
        except ValueError:
            return  # not ours: ignored
        self._push(msg)

    def _on_live(self, sample: Any) -> None:
        node = str(sample.key_expr).rsplit("/", 1)[-1]
        if sample.kind == self._kind_put:
            self._push(["alive", 0, node, {}, []])
        else:
            self._push(["lost", 0, node, {}, []])

    def _push(self, msg: Message) -> None:
        self.inbox.put(msg)
        with contextlib.suppress(OSError):  # the pipe is full: the loop is awake anyway
            os.write(self.wfd, b"x")

    # ------------------------------------------------------------ loop thread
    def note_liveliness(self, msg: Message) -> None:
        """Keep the sets of live and lost nodes up to date from an ``alive``/``lost``
        message."""
        if msg[0] == "alive":
            self.alive.add(msg[2])
            self.lost.discard(msg[2])
        elif msg[0] == "lost":
            self.alive.discard(msg[2])
            self.lost.add(msg[2])

    def drain_pipe(self) -> None:
        with contextlib.suppress(OSError):
            while os.read(self.rfd, 4096):
                pass

    def send(self, dest: str, kind: str, body: dict[str, Any], cid: int = 0,
             events: list[Any] | None = None) -> None:
        """Send a message to ``dest``'s inbox (never waits)."""
        if self.closed:
            return
        pub = self._pubs.get(dest)
        if pub is None:
            # BLOCK: a message of the protocol is never dropped when a queue is full
            pub = self._pubs[dest] = self.session.declare_publisher(
                inbox_key(self.run, dest), congestion_control=self._block)
        self.sent += 1
        pub.put(encode([kind, cid, self.name, body, events or []]))

    def call(self, dest: str, kind: str, body: dict[str, Any],
             events: list[Any] | None = None, timeout: float | None = None) -> Message:
        """Send a call and wait for its reply (serving other messages meanwhile).

        Raises :class:`PeerLost` when ``dest`` is lost, or does not answer within the
        deadline."""
        if dest in self.lost:
            raise PeerLost(dest, "was lost")
        cid = next(self._ids)
        self.send(dest, kind, body, cid, events)
        self._waiting.append(cid)
        try:
            return self.wait_reply(dest, cid, timeout if timeout is not None else self.timeout)
        finally:
            self._waiting.pop()

    def wait_reply(self, dest: str, cid: int, timeout: float) -> Message:
        deadline = time.monotonic() + timeout
        while True:
            found = self._stash.pop(cid, None)
            if found is not None:
                return found
            if dest in self.lost:
                raise PeerLost(dest, "was lost")
            left = deadline - time.monotonic()
            if left <= 0:
                raise PeerLost(dest, f"did not answer within {timeout:g} s")
            try:
                msg = self.inbox.get(timeout=min(left, 0.25))
            except queue.Empty:
                continue
            if msg[0] == "reply":
                if msg[1] == cid:
                    return msg
                if msg[1] in self._waiting:
                    self._stash[msg[1]] = msg
                    continue
            self.note_liveliness(msg)
            self.serve(msg)

    def reply(self, msg: Message, body: dict[str, Any], events: list[Any] | None = None
              ) -> None:
        """Answer the call ``msg``."""
        self.send(msg[2], "reply", body, msg[1], events)

    def close(self) -> None:
        if self.closed:
            return
        self.closed = True
        for thing in (self._token, self._live_sub, self._sub, *self._pubs.values()):
            with contextlib.suppress(Exception):
                thing.undeclare()
        for fd in (self.rfd, self.wfd):
            with contextlib.suppress(OSError):
                os.close(fd)
