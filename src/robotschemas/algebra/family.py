"""The family of small, distinguishable processes that instantiate a law's variables.

Each metavariable gets its own ports (``A`` writes ``a`` and reads ``ai``, ``B`` uses ``b``
and ``bi``, ...), so the two sides of a law can only agree if they order, time, end and
kill the instantiated processes alike; as in the paper's tables, the variables do not
communicate with each other ("communication is omitted from network composition for
technical convenience", section 5).  The members cover ending ok and abort at once,
never ending, time (DELAY), nondeterminism (RAN), visible output and input, value
passing and nested compositions with kill.

Examples
--------
>>> [m for m in members("plain", "quick")][:3]
['NULL', 'ABORT', 'INF']
>>> instantiate_member("IN[{xi}]<v> : OUT[{x}, v]", "B")
'IN[bi]<v> : OUT[b, v]'
"""

from __future__ import annotations

__all__ = ["FAMILY_PROGRAM", "TIERS", "instantiate_member", "members"]

#: the ports the family uses; every domain is {0, 1}
FAMILY_PROGRAM = "port a, ai, b, bi, c, ci\n"

_PLAIN_QUICK = (
    "NULL",
    "ABORT",
    "INF",
    "DELAY[1]",
    "OUT[{x}, 1]",
    "OUT[{x}, 1] ; ABORT",
    "DELAY[1] ; OUT[{x}, 0]",
    "RAN ; OUT[{x}, 1]",
)
_PLAIN_MORE = (
    "RAN",
    "IN[{xi}]<w>",
    "IN[{xi}]<w> : OUT[{x}, w]",
    "DELAY[2] ## OUT[{x}, 0]",
    "(OUT[{x}, 0], IN[{xi}]<w>)",
    "OUT[{x}, 1] # DELAY[1]",
)
_PRODUCERS = (
    "IN[{xi}]<{r}>",
    "DELAY[1] ; IN[{xi}]<{r}>",
    "OUT[{x}, 1] ; IN[{xi}]<{r}>",
    "IN[{xi}]<{r}> : ABORT",
)
_CONSUMERS = (
    "OUT[{x}, {e}]",
    "DELAY[{e}] ; OUT[{x}, 1]",
    "OUT[{x}, {e}] ; ABORT",
    "DELAY[{e}]",
)

#: tier name -> the plain members it uses
TIERS = {"quick": _PLAIN_QUICK, "full": _PLAIN_QUICK + _PLAIN_MORE}


def members(kind: str, tier: str = "full") -> tuple[str, ...]:
    """Member templates: ``kind`` is ``plain``, ``producer`` (binds ``{r}``) or
    ``consumer`` (uses the expression ``{e}``)."""
    if kind == "plain":
        return TIERS[tier]
    if kind == "producer":
        return _PRODUCERS if tier == "full" else _PRODUCERS[:2]
    if kind == "consumer":
        return _CONSUMERS if tier == "full" else _CONSUMERS[:2]
    raise ValueError(f"unknown member kind {kind!r}")


def instantiate_member(template: str, var: str, result: str = "r", expr: str = "r") -> str:
    """The text of a member for metavariable ``var`` (its ports are named after it)."""
    x = var.lower()
    return template.format(x=x, xi=f"{x}i", r=result, e=expr)
