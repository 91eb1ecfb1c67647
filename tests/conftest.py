"""Shared pytest configuration: Hypothesis profiles.

``dev`` (the default) keeps the suite fast; ``ci`` runs more examples, derandomised so a
CI run is reproducible.  Choose with the environment variable ``HYPOTHESIS_PROFILE``
(``HYPOTHESIS_PROFILE=ci pytest``).
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

settings.register_profile(
    "dev",
    max_examples=60,
    deadline=None,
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
