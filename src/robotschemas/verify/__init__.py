"""Temporal properties of plans: LTL (with Dwyer's patterns and time bounds) and the
alternation-free modal mu-calculus, checked on the plan's LTS (docs/properties.md).

>>> from robotschemas.verify import Property, verify
>>> r = verify("port a, b\\nR = IN[a]<v> : OUT[b, v]", "R",
...            [Property("P", "R", "always (a?_ -> eventually @end)")], timed=False)
>>> r.verdicts[0].holds
True
"""

from .check import Property as Property
from .check import Report as Report
from .check import Verdict as Verdict
from .check import ZenoNote as ZenoNote
from .check import declared as declared
from .check import verify as verify
from .counterexample import Counterexample as Counterexample
from .counterexample import to_trace as to_trace
from .mu import evaluate as evaluate_mu
from .mu import holds_at_initial as mu_holds
from .parse import parse_ltl as parse_ltl
from .parse import parse_mu as parse_mu

__all__ = ["Counterexample", "Property", "Report", "Verdict", "ZenoNote", "declared",
           "evaluate_mu", "mu_holds", "parse_ltl", "parse_mu", "to_trace", "verify"]
