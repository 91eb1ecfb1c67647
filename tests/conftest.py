"""Shared pytest configuration: Hypothesis profiles, campaign sizes, the equivalence backends.

``dev`` (the default, what ``make test`` and CI run) keeps the suite fast and is
derandomised: every run draws the same examples, so a run that passes here passes on a
fresh machine.  ``ci`` runs more examples, derandomised too.  ``explore`` draws fresh
random examples on every run, to look for new counterexamples.  Choose with the
environment variable ``HYPOTHESIS_PROFILE`` (``HYPOTHESIS_PROFILE=explore pytest``).
"""

from __future__ import annotations

import os
from collections.abc import Iterator

import pytest
from hypothesis import HealthCheck, settings

from robotschemas.equivalence import _accel

settings.register_profile(
    "dev",
    max_examples=60,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "explore",
    max_examples=200,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "ci",
    max_examples=250,
    deadline=None,
    derandomize=True,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "dev"))


def campaign_count(small: int) -> int:
    """How many cases a ``slow`` campaign runs: ``small`` (what ``make test`` and CI
    run) times the environment variable ``RS_CAMPAIGN_SCALE`` (default 1), so
    ``RS_CAMPAIGN_SCALE=50 pytest -m slow`` runs the full campaigns."""
    try:
        scale = float(os.environ.get("RS_CAMPAIGN_SCALE", "1"))
    except ValueError:
        scale = 1.0
    return max(1, int(small * scale))


#: the implementations of the equivalence package's hot loops that the tests run on
BACKENDS = ["native", "python"] if _accel.available() else ["python"]


@pytest.fixture(params=BACKENDS)
def backend(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> Iterator[str]:
    """Run a test on the native core (when built) and on the Python code it mirrors.

    The equivalence tests that exercise the core opt in with ``pytestmark =
    pytest.mark.usefixtures("backend")``.  The Python run also sets ``RS_NATIVE=0``, so
    commands started as subprocesses use the fallback too.
    """
    if request.param == "native":
        yield "native"
        return
    monkeypatch.setenv("RS_NATIVE", "0")
    with _accel.pure_python():
        yield "python"
