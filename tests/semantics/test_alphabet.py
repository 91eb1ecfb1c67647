"""The alphabet read from a plan's text (``semantics/alphabet.py``) against the labels
the explorer finds: every label of the LTS must be in the alphabet (else ``rs analyze
--trace`` would refuse a trace that can happen), and the ports must be the same."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robotschemas.errors import RSError
from robotschemas.loader import explore_term, parse_text, resolve_target
from robotschemas.semantics.alphabet import alphabet, check_labels, visible_connections
from robotschemas.semantics.lts import TAU
from robotschemas.strategies import closed_terms
from robotschemas.syntax.printer import format_term

HEAD = "port a, b: 0..2, x, y\n"


@settings(max_examples=40)
@given(closed_terms(max_leaves=5), closed_terms(max_leaves=4),
       st.sampled_from(["(S, {t})", "S ; {t}", "[S, {t}]", "S ## {t}", "{t} # S",
                        "S : (S, {t})",
                        # components that S's outputs feed by name, and that feed S
                        "(S, OUT[a, 1], IN[x]<q> ; {t})", "{t} ; (S # OUT[a, 2])",
                        "[S, IN[x]<q>] ## (S, OUT[a, 2])"]),
       st.booleans())
def test_every_explored_label_is_in_the_alphabet(t1: object, t2: object, shape: str,
                                                 timed: bool) -> None:
    # S reads a first and writes x last, so the shapes above connect to it by name
    text = f"{HEAD}S = IN[a]<v> ; ({format_term(t1)}) ; OUT[x, 1]\n"  # type: ignore[arg-type]
    term = shape.format(t=f"({format_term(t2)})")  # type: ignore[arg-type]
    program = parse_text(text)
    try:
        model, target = resolve_target(program, None, term)
    except RSError:  # a composition the checker refuses (a port used both ways)
        return
    exp = explore_term(program, term, timed=timed, max_states=400, max_transitions=20_000)
    al = alphabet(model, target, timed=timed)
    assert set(al.ins) | set(al.outs) == set(exp.ports)
    check_labels([label for label in exp.lts.labels if label != TAU], al)


def test_connections_inside_definitions_count_and_assemblages_hide() -> None:
    program = parse_text("port p, q\nschema A()(p)\nschema B(p)(q)\n"
                         "N = (A, B) connect { A.p -> B.p }\nH = [A, B]\nT = N ; (H, OUT[z, 1], "
                         "IN[z]<v>)\n")
    model, term = resolve_target(program, "T", None)
    assert visible_connections(model, term) == ("A.p", "z")
    al = alphabet(model, term)
    assert (al.ins, al.outs) == ({}, ("q",))


def test_domain_values_are_those_the_environment_writes() -> None:
    program = parse_text('port c: {red, "dark blue"}, d: bool\nT = IN[c]<v> ; IN[d]<w>')
    al = alphabet(*resolve_target(program, "T", None))
    check_labels(["c?red", "c?dark blue", "d?true", "tick"], al)
    with pytest.raises(RSError, match=r"'d\?1' cannot occur: 1 is not in the domain of "
                                      r"input d \(false, true\)"):
        check_labels(["d?1"], al)
