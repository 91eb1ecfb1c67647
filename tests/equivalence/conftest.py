"""The equivalence tests that exercise the native core run twice: once on the native
core (when it is built) and once on the Python and numpy code it mirrors.

A module opts in with ``pytestmark = pytest.mark.usefixtures("backend")``.  The Python
run also sets ``RS_NATIVE=0``, so commands started as subprocesses use the fallback too.
"""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from robotschemas.equivalence import _accel

BACKENDS = ["native", "python"] if _accel.available() else ["python"]


@pytest.fixture(params=BACKENDS)
def backend(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> Iterator[str]:
    """Which implementation the test runs on: ``"native"`` or ``"python"``."""
    if request.param == "native":
        yield "native"
        return
    monkeypatch.setenv("RS_NATIVE", "0")
    with _accel.pure_python():
        yield "python"
