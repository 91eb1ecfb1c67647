"""Equivalences of LTSs: minimisation, comparison with witnesses, ``.aut`` files.

Three equivalences, all respecting state status (running / ok / abort) unless
``ignore_status`` identifies ok with abort:

* ``"strong"`` bisimulation (``tau`` and ``tick`` are ordinary labels);
* ``"branching"`` bisimulation (van Glabbeek–Weijland, ``tau`` invisible,
  divergence-blind);
* ``"trace"`` equivalence (weak traces; end status as a final pseudo-action).

Main entry points: :func:`minimize`, :func:`partition`, :func:`quotient`,
:func:`compare` (with a replayed :class:`Witness`), :func:`read_aut`/:func:`write_aut`.
The algorithms are also available one by one (see ``docs/equivalence.md``).

Examples
--------
>>> from robotschemas.semantics.lts import LTS
>>> tau_a = LTS.from_edges(3, [(0, "tau", 1), (1, "a", 2)])
>>> a = LTS.from_edges(2, [(0, "a", 1)])
>>> compare(tau_a, a, "branching").equal
True
>>> w = compare(tau_a, a, "strong").witness
>>> w.formula, w.holds_in
('<tau>true', 0)
"""

from robotschemas.equivalence._common import EQUIVALENCES, canonical, disjoint_union
from robotschemas.equivalence.aut import AutFormatError, read_aut, write_aut
from robotschemas.equivalence.branching import branching_signature, collapse_tau_cycles
from robotschemas.equivalence.compare import Comparison, compare
from robotschemas.equivalence.formula import FormulaSyntaxError, parse_formula, satisfied
from robotschemas.equivalence.groote_wijs import groote_wijs, groote_wijs_with_work
from robotschemas.equivalence.hopcroft import strong_hopcroft, strong_hopcroft_stats
from robotschemas.equivalence.hybrid import branching_hybrid
from robotschemas.equivalence.minimize import (
    METHODS,
    check_method,
    minimize,
    minimize_with_blocks,
    partition,
    quotient,
)
from robotschemas.equivalence.naive import naive_branching, naive_strong, naive_traces
from robotschemas.equivalence.partition import paige_tarjan
from robotschemas.equivalence.signature import strong_signature
from robotschemas.equivalence.splitting import groote_vaandrager, kanellakis_smolka
from robotschemas.equivalence.traces import (
    determinize,
    has_trace,
    trace_difference,
    trace_partition,
)
from robotschemas.equivalence.witness import Witness, replay

__all__ = [
    "EQUIVALENCES",
    "METHODS",
    "AutFormatError",
    "Comparison",
    "FormulaSyntaxError",
    "Witness",
    "branching_hybrid",
    "branching_signature",
    "canonical",
    "check_method",
    "collapse_tau_cycles",
    "compare",
    "determinize",
    "disjoint_union",
    "groote_vaandrager",
    "groote_wijs",
    "groote_wijs_with_work",
    "has_trace",
    "kanellakis_smolka",
    "minimize",
    "minimize_with_blocks",
    "naive_branching",
    "naive_strong",
    "naive_traces",
    "paige_tarjan",
    "parse_formula",
    "partition",
    "quotient",
    "read_aut",
    "replay",
    "satisfied",
    "strong_hopcroft",
    "strong_hopcroft_stats",
    "strong_signature",
    "trace_difference",
    "trace_partition",
    "write_aut",
]
