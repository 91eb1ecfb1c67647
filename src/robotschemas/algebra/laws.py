"""The paper's algebraic claims as data: the law tables of sections 5 and 7, the
defining equations (28), (32), (34), the examples (23) and (25), and the RAN example of
section 4.

A :class:`Law` relates two term *patterns* whose metavariables are the instance names
``A``, ``B``, ``C`` (instantiated by processes of a family, see :mod:`.family`).  A
metavariable written with results (``A<r>``) is a *producer* that binds ``r``; one
written with an argument (``B[r]``) is a *consumer* that uses it.  ``claim`` is what the
paper says: ``"equal"`` for an equation, ``"differ"`` for a "No" entry or an inequality
(the claim is then that some instance tells the two sides apart).

Examples
--------
>>> law = find_law("seq-assoc-:")
>>> law.lhs, law.rhs, law.claim
('A : (B : C)', '(A : B) : C', 'equal')
>>> len(LAWS) > 40
True
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["LAWS", "METAVARIABLES", "Law", "find_law"]

METAVARIABLES = ("A", "B", "C")


@dataclass(frozen=True)
class Law:
    name: str
    table: str  # where the paper states it
    property: str  # associative, commutative, idempotent, identity, ...
    lhs: str
    rhs: str
    claim: str  # "equal" | "differ"
    note: str = ""


def _l(name: str, table: str, prop: str, lhs: str, rhs: str, claim: str = "equal",
       note: str = "") -> Law:
    return Law(name, table, prop, lhs, rhs, claim, note)


_S5 = "section 5 (simple operators)"
_S5D = "section 5 (left-distribution)"
_S7 = "section 7 (non-atomic operators)"
_S7D = "section 7 (distribution)"
_EQ = "defining equations and examples"

LAWS: tuple[Law, ...] = (
    # ---------------------------------------------------------------- network
    _l("net-assoc", _S5, "associative", "(A, (B, C))", "((A, B), C)"),
    _l("net-comm", _S5, "commutative", "(A, B)", "(B, A)"),
    _l("net-idem", _S5, "idempotent", "(A, A)", "A"),
    _l("net-identity", _S5, "identity", "(A, NULL)", "A"),
    _l("net-transitive", _S5, "transitive", "((A, B), (B, C))", "(A, B, C)", "differ",
       "the paper's 'No' entry: (A,B),(B,C) is not claimed to be (A,B,C)"),
    _l("asm-assoc", _S5, "associative", "[A, [B, C]]", "[[A, B], C]",
       note="the paper calls the assemblage the commutative monoid"),
    _l("asm-comm", _S5, "commutative", "[A, B]", "[B, A]"),
    _l("asm-idem", _S5, "idempotent", "[A, A]", "[A]"),
    _l("asm-identity", _S5, "identity", "[A, NULL]", "[A]"),
    # ------------------------------------------------------ precondition / seq
    _l("seq-assoc-:", _S5, "associative", "A : (B : C)", "(A : B) : C"),
    _l("seq-assoc-;", _S5, "associative", "A ; (B ; C)", "(A ; B) ; C"),
    _l("seq-comm-:", _S5, "commutative", "A : B", "B : A", "differ"),
    _l("seq-comm-;", _S5, "commutative", "A ; B", "B ; A", "differ"),
    _l("seq-idem-:", _S5, "idempotent", "A : A", "A", "differ"),
    _l("seq-idem-;", _S5, "idempotent", "A ; A", "A", "differ"),
    _l("seq-identity-right-:", _S5, "identity", "A : NULL", "A"),
    _l("seq-identity-left-:", _S5, "identity", "NULL : A", "A"),
    _l("seq-identity-right-;", _S5, "identity", "A ; NULL", "A"),
    _l("seq-identity-left-;", _S5, "identity", "NULL ; A", "A"),
    _l("seq-transitive-:", _S5, "transitive", "(A : B, B : C)", "A : B : C", "differ"),
    # ------------------------------------------------------------ transcondition
    _l("trans-assoc", _S5, "associative", "A ## (B ## C)", "(A ## B) ## C"),
    _l("trans-comm", _S5, "commutative", "A ## B", "B ## A", "differ"),
    _l("trans-idem", _S5, "idempotent", "A ## A", "A"),
    _l("trans-identity-left", _S5, "identity", "INF ## A", "A"),
    _l("trans-identity-right", _S5, "identity", "A ## INF", "A"),
    _l("trans-transitive", _S5, "transitive", "(A ## B, B ## C)", "A ## B ## C"),
    # ---------------------------------------------- section 5 left-distribution
    _l("dist-:-over-asm", _S5D, "distributes", "A : [B, C]", "[A : B, A : C]"),
    _l("dist-;-over-asm", _S5D, "distributes", "A ; [B, C]", "[A ; B, A ; C]"),
    _l("dist-:-over-##", _S5D, "distributes", "A : (B ## C)", "(A : B) ## (A : C)"),
    _l("dist-;-over-##", _S5D, "distributes", "A ; (B ## C)", "(A ; B) ## (A ; C)"),
    _l("dist-##-over-asm", _S5D, "distributes", "A ## [B, C]", "[A ## B, A ## C]"),
    _l("dist-:-over-net", _S5D, "distributes", "A : (B, C)", "(A : B, A : C)",
       note="the assemblage column read as networks (no hiding), as (25) uses it"),
    _l("dist-;-over-net", _S5D, "distributes", "A ; (B, C)", "(A ; B, A ; C)",
       note="the assemblage column read as networks"),
    _l("dist-##-over-net", _S5D, "distributes", "A ## (B, C)", "(A ## B, A ## C)",
       note="the assemblage column read as networks"),
    _l("dist-asm-over-:", _S5D, "distributes", "[A, B : C]", "[A, B] : [A, C]", "differ"),
    _l("dist-asm-over-##", _S5D, "distributes", "[A, B ## C]", "[A, B] ## [A, C]",
       "differ"),
    _l("dist-##-over-:", _S5D, "distributes", "A ## (B : C)", "(A ## B) : (A ## C)",
       "differ"),
    # ------------------------------------------------ bidirectional transcondition
    _l("bi-assoc", _S7, "associative", "(A # B) # C", "A # (B # C)"),
    _l("bi-comm", _S7, "commutative", "A # B", "B # A"),
    _l("bi-idem", _S7, "idempotent", "A # A", "A"),
    _l("bi-identity", _S7, "identity", "A # INF", "A"),
    _l("bi-transitive", _S7, "transitive", "[A # B, B # C]", "A # B # C",
       note="as printed: an assemblage on the left hides the ports the right keeps"),
    _l("bi-transitive-net", _S7, "transitive", "(A # B, B # C)", "A # B # C",
       note="the same read with a network, as the section 5 transitivity of ## is"),
    # ------------------------------------------------------- recurring operators
    _l("async-assoc", _S7, "associative", "A :: (B :: C)", "(A :: B) :: C", "differ"),
    _l("sync-assoc", _S7, "associative", "A :; (B :; C)", "(A :; B) :; C", "differ"),
    _l("async-comm", _S7, "commutative", "A :: B", "B :: A", "differ"),
    _l("sync-comm", _S7, "commutative", "A :; B", "B :; A", "differ"),
    _l("async-idem", _S7, "idempotent", "A :: A", "A", "differ"),
    _l("sync-idem", _S7, "idempotent", "A :; A", "A", "differ"),
    _l("async-identity-NULL", _S7, "identity", "A :: NULL", "A", "differ",
       "no identity: NULL is not a right identity"),
    _l("async-identity-INF", _S7, "identity", "A :: INF", "A", "differ",
       "no identity: INF is not a right identity"),
    _l("sync-identity-NULL", _S7, "identity", "A :; NULL", "A", "differ",
       "no identity: NULL is not a right identity"),
    _l("sync-identity-INF", _S7, "identity", "A :; INF", "A", "differ",
       "no identity: INF is not a right identity"),
    _l("async-transitive", _S7, "transitive", "(A :: B, B :: C)", "A :: B :: C", "differ"),
    # --------------------------------------------------------- section 7 distribution
    _l("dist-::-over-net", _S7D, "distributes", "A :: (B, C)", "(A :: B, A :: C)"),
    _l("dist-:;-over-net", _S7D, "distributes", "A :; (B, C)", "(A :; B, A :; C)"),
    _l("dist-::-over-#", _S7D, "distributes", "A :: (B # C)", "(A :: B) # (A :: C)",
       "differ"),
    _l("dist-net-over-::", _S7D, "distributes", "(A, B :: C)", "(A, B) :: (A, C)", "differ"),
    _l("dist-net-over-#", _S7D, "distributes", "(A, B # C)", "(A, B) # (A, C)", "differ"),
    _l("dist-#-over-net", _S7D, "distributes", "A # (B, C)", "(A # B, A # C)", "differ"),
    _l("dist-#-over-::", _S7D, "distributes", "A # (B :: C)", "(A # B) :: (A # C)",
       "differ"),
    # ------------------------------------------------ equations and examples
    _l("eq23", _EQ, "example (23)", "A<r> : B[r] ; A<r> : C[r]", "A<r> : (B[r] ; C[r])",
       note="Robot<r> : DoY[r] ; Robot<r> : DoX[r] = Robot<r> : (DoY[r] ; DoX[r])"),
    _l("eq25", _EQ, "example (25)", "A<r> : (B[r] ## C[r])", "A<r> : B[r] ## A<r> : C[r]",
       note="Button<t> : (Delay[t] ## Light) = (Button<t> : Delay[t]) ## (Button<t> : Light)"),
    _l("eq28", _EQ, "definition (28)", "A # B", "A ## B ## A"),
    _l("eq32", _EQ, "definition (32)", "A :: B", "A : (B, A :: B)"),
    _l("eq34", _EQ, "definition (34)", "A :; B", "A : (B ; A :; B)"),
    _l("ran-sec4", _EQ, "section 4", "RAN : (A, B)", "(RAN : A, RAN : B)",
       note="equal by Definition 7 (the two RAN terms are one SI)"),
)


def find_law(name: str) -> Law:
    for law in LAWS:
        if law.name == name:
            return law
    raise KeyError(f"no law named {name!r}")
