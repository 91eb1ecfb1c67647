"""Port automata (the paper's Definitions 1-6) and the paper's constructions on them.

The explicit, constructive face of RS semantics: automata as data, their full-state
steps and behaviours, the network automaton, hiding, ``;||``, ``:||`` and ``#||``, and a
builder that composes the automaton of a term from them.  It is the independent
cross-check of the on-the-fly semantics of :mod:`robotschemas.semantics`.
"""

from __future__ import annotations

from .build import abstract as abstract
from .build import automaton as automaton
from .build import from_automaton as from_automaton
from .build import primitive as primitive
from .compose import bitranscondition as bitranscondition
from .compose import hide as hide
from .compose import network as network
from .compose import precondition as precondition
from .compose import sequential as sequential
from .compose import transcondition as transcondition
from .from_term import Unsupported as Unsupported
from .from_term import term_automaton as term_automaton
from .pa import FullState as FullState
from .pa import PortAutomaton as PortAutomaton
from .pa import Transition as Transition
from .pa import env_reads as env_reads
from .pa import env_writes as env_writes
from .pa import initial_full_states as initial_full_states
from .pa import is_admissible as is_admissible
from .pa import is_behaviour as is_behaviour
from .pa import phi as phi
from .to_lts import pa_to_lts as pa_to_lts

__all__ = [
    "FullState",
    "PortAutomaton",
    "Transition",
    "Unsupported",
    "abstract",
    "automaton",
    "bitranscondition",
    "env_reads",
    "env_writes",
    "from_automaton",
    "hide",
    "initial_full_states",
    "is_admissible",
    "is_behaviour",
    "network",
    "pa_to_lts",
    "phi",
    "precondition",
    "primitive",
    "sequential",
    "term_automaton",
    "transcondition",
]
