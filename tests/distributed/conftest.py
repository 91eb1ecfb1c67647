"""Fixtures of the distributed kernel's tests: a cluster of local worker processes
shared by the tests (started once, stopped at the end whatever happens), and a time
bound on every test (SIGALRM: a test that hangs fails, and its fixtures clean up)."""

from __future__ import annotations

import signal
from collections.abc import Iterator
from typing import Any

import pytest

from robotschemas.distributed.cluster import LocalCluster

from .helpers import SCHEMAS

#: no test here may take longer (seconds)
BOUND = 120


class Overtime(Exception):
    pass


@pytest.fixture(autouse=True)
def bounded() -> Iterator[None]:
    def alarm(signum: int, frame: Any) -> None:
        raise Overtime(f"the test took more than {BOUND} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(BOUND)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


@pytest.fixture(scope="session")
def cluster() -> Iterator[LocalCluster]:
    with LocalCluster(["w1", "w2", "w3"], schemas=[SCHEMAS]) as c:
        yield c
