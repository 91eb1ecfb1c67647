"""Compositional minimisation: a plan's LTS built bottom-up over its assemblages.

Each component of an assemblage (or network) is explored alone as an open system,
minimised, composed with its siblings and minimised again before the level above is
built (``docs/design.md``, "Compositional minimisation", argues which equivalence this
may use; ``rs lts --compositional`` and ``rs analyze --compositional`` use it).

Examples
--------
>>> from robotschemas.compose import compose_text
>>> r = compose_text("port a, b", "[IN[a]<v> : OUT[b, v]] expose { IN.a as a }",
...                  timed=False) # doctest: +SKIP
"""

from robotschemas.compose.open_lts import Action, NotCompositional, Open
from robotschemas.compose.plan import (
    CompositionalExploration,
    Step,
    compose_text,
    compositional,
)
from robotschemas.compose.product import Wiring, product
from robotschemas.compose.reduce import reduce_open

__all__ = ["Action", "CompositionalExploration", "NotCompositional", "Open", "Step",
           "Wiring", "compose_text", "compositional", "product", "reduce_open"]
