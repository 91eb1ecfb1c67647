"""Every diagnostic of the static checker, with its message, line and column."""

from __future__ import annotations

from pathlib import Path

import pytest

from robotschemas.syntax.check import check_program
from robotschemas.syntax.parser import parse_program

from .helpers import at, diagnostics

ROOT = Path(__file__).resolve().parents[2]


def expect(src: str, *expected: tuple[str, str] | tuple[str, str, int]) -> None:
    """``src`` gives exactly these errors: (message, needle[, nth]) placed at the needle."""
    want = []
    for e in expected:
        message, needle = e[0], e[1]
        nth = e[2] if len(e) > 2 else 0  # type: ignore[misc]
        want.append((*at(src, needle, nth), message))
    assert diagnostics(src) == sorted(want)


def test_the_paper_is_clean() -> None:
    src = (ROOT / "examples" / "paper.rs").read_text(encoding="utf-8")
    result = check_program(parse_program(src, "paper.rs"))
    assert result.diagnostics == []
    assert result.ok


# ----------------------------------------------------------------- undefined names

def test_undefined_schema_with_a_suggestion() -> None:
    expect("schema Grasp\nX = Grsp ; Grasp",
           ("undefined schema or definition 'Grsp'; did you mean 'Grasp'?", "Grsp"))


def test_undefined_schema_without_a_suggestion() -> None:
    expect("X = Nothing", ("undefined schema or definition 'Nothing'", "Nothing"))


def test_definitions_may_be_used_before_they_are_defined() -> None:
    assert diagnostics("schema A\nX = Y ; A\nY = A") == []


def test_arguments_of_an_undefined_schema_are_still_checked() -> None:
    expect("X = Q[z]", ("undefined schema or definition 'Q'", "Q"),
           ("'z' is not bound here (not a parameter, nor bound by '<...>' before ':')", "z"))


# --------------------------------------------------------------- wrong counts

@pytest.mark.parametrize(("src", "message", "needle"), [
    ("schema A\nX = A[1]", "'A' takes 0 parameters, given 1", "A[1]"),
    ("schema A[x, y]\nX = A[1, 2, 3]", "'A' takes 2 parameters, given 3", "A[1"),
    ("schema A[x, y]\nX = A[1]", "'A' takes 2 parameters (x, y); missing y", "A[1]"),
    ("schema A[x, y]\nX = A", "'A' takes 2 parameters (x, y); missing x, y", "A\n" if False
     else "A", ),
    ("schema A(a)(b)\nX = A(a, c)(b)", "'A' has 1 input port, 2 given", "A(a,"),
    ("schema A(a)(b)\nX = A(a)()", "'A' has 1 output port, 0 given", "A(a)()"),
    ("schema A <v>\nX = A<a, b>", "'A' has 1 result, 2 bound", "A<a"),
    ("schema A <v, w>\nX = A<a, a>", "a result name is bound twice in one instance", "A<a"),
])
def test_wrong_numbers_of_parameters_ports_results(src: str, message: str,
                                                   needle: str) -> None:
    nth = 1 if needle == "A" else 0
    expect(src, (message, needle, nth))


def test_named_parameters() -> None:
    expect("schema A[x]\nX = A[y = 3]",
           ("'A' takes 1 parameter (x); missing x", "A[y"),
           ("'A' has no parameter 'y'", "y = 3"))
    expect("schema A[x]\nX = A[3, x = 4]", ("parameter 'x' of 'A' is given twice", "x = 4"))
    assert diagnostics("schema A[x, y]\nX = A[y = 1, x = 2]") == []
    assert diagnostics("schema A[x, y]\nX = A[1, y = 2]") == []


# ----------------------------------------------------------------- primitives

@pytest.mark.parametrize(("src", "message", "needle"), [
    ("X = IN[p, q]<v>", "IN takes 1 argument, given 2", "IN"),
    ("X = OUT[p]", "OUT takes 2 arguments, given 1", "OUT"),
    ("X = DELAY", "DELAY takes 1 argument, given 0", "DELAY"),
    ("X = ABORT[1]", "ABORT takes no arguments, given 1", "ABORT"),
    ("X = NULL[]<v>", "NULL binds 0 results, given 1", "NULL"),
    ("X = IN[p]<a, b>", "IN binds 1 result, given 2", "IN"),
    ("X = IN[3]<v>", "the first argument of IN must be a port name", "3"),
    ("X = OUT[p + 1, 2]", "the first argument of OUT must be a port name", "p + 1"),
    ("X = EXISTS[3]<s>", "the argument of EXISTS must be a schema name", "3"),
    ("X = LOCATE[Cup]<i>",
     "LOCATE[Cup]: 'Cup' is neither a schema nor a bound name", "Cup"),
])
def test_primitives_with_wrong_arguments(src: str, message: str, needle: str) -> None:
    expect(src, (message, needle))


def test_primitive_arguments_that_are_fine() -> None:
    assert diagnostics("schema Cup\nX = EXISTS[Cup]<s> ; LOCATE[Cup]<i> ; STOP ; RAN") == []
    assert diagnostics("X[m] = LOCATE[m]<i>") == []  # a bound name may name the schema
    assert diagnostics("X = IN[p] ; DELAY[2.5] ; OUT[q, pi * e]") == []


def test_a_port_named_like_a_parameter_is_a_warning() -> None:
    src = "X[p] = IN[p]<v>"
    assert diagnostics(src) == []
    assert diagnostics(src, "warning") == [
        (*at(src, "p]<"), "'p' names a port here, not the parameter 'p' "
                          "(port names are static)")]


# --------------------------------------------------------------------- binding

def test_names_that_nothing_binds() -> None:
    expect("schema A[x]\nX = A[y]",
           ("'y' is not bound here (not a parameter, nor bound by '<...>' before ':')", "y"))
    expect("X = DELAY[t]",
           ("'t' is not bound here (not a parameter, nor bound by '<...>' before ':')", "t]"))


def test_sequential_composition_passes_no_bindings() -> None:
    expect("schema A <v>\nschema B[x]\nX = A<v> ; B[v]",
           ("'v' is not bound here (not a parameter, nor bound by '<...>' before ':')",
            "v]"))


@pytest.mark.parametrize("op", [":", "::", ":;"])
def test_preconditions_pass_bindings(op: str) -> None:
    assert diagnostics(f"schema A <v>\nschema B[x]\nX = A<v> {op} B[v]") == []


def test_bindings_made_anywhere_in_the_left_operand_pass() -> None:
    src = "schema T <t>\nschema R <r>\nschema Asm[t, r]\nX = (T<t>, R<r>) :: Asm[t, r]"
    assert diagnostics(src) == []


def test_parameters_constants_and_enum_names_are_bound() -> None:
    assert diagnostics("port c: {red, green}\nschema A[x]\nX[n] = A[n * pi + e] ; "
                       "A[red] ; OUT[c, green]") == []


def test_results_of_a_definition_must_be_bound() -> None:
    expect("schema A\nX<v> = A", ("result 'v' of 'X' is never bound in its body", "X<v>"))
    assert diagnostics("schema A <w>\nX<w> = A<w>") == []


# ---------------------------------------------------------- declarations

def test_duplicate_definitions() -> None:
    expect("schema A\nX = A\nX = A ; A",
           ("duplicate definition of 'X' (first defined at line 2)", "X", 1))
    expect("schema A\nschema A", ("duplicate definition of 'A' (first defined at line 1)",
                                  "A", 1))


@pytest.mark.parametrize("name", ["NULL", "ABORT", "INF", "STOP", "RAN", "IN", "OUT",
                                  "DELAY", "EXISTS", "LOCATE"])
def test_reserved_primitive_names_cannot_be_redefined(name: str) -> None:
    for src in (f"{name} = NULL", f"schema {name}", f"automaton {name} {{ initial s }}"):
        expect(src, (f"'{name}' is a reserved primitive name and cannot be redefined", name))


def test_heads_naming_something_twice() -> None:
    expect("schema A[x, x]", ("'A' names a parameter twice", "A"))
    expect("schema A <v, v>", ("'A' names a result twice", "A"))
    expect("schema A(x, x)()", ("'A' lists a port twice", "A"))
    expect("schema A(x)(x)", ("port 'x' of 'A' is both an input and an output", "A"))
    expect("port a\nport b, a", ("port 'a' is declared twice", "a", 1))


def test_a_restriction_restricts_one_instance() -> None:
    expect("schema A\nX == A ; A",
           ("a restriction (==) defines a new schema from one instance, e.g. "
            "'AX[v1, v2] == A[3, v1, v2]'", "A ; A"))
    assert diagnostics("schema A[x]\nX == A[3]") == []


# ------------------------------------------------------------------ head ports

def test_head_ports_must_agree_with_the_body() -> None:
    src = "schema A(p)(q)\nX(a)(q) = A"
    expect(src,
           ("'X' declares input port 'a' but its body has none such", "X"),
           ("the body of 'X' has input port 'p', which its head does not declare", "X"))
    src = "schema A(p)(q)\nX(p)(q, r) = A"
    expect(src, ("'X' declares output port 'r' but its body has none such", "X"))
    src = "schema A(p)(q, r)\nX(p)(q) = A"
    expect(src, ("the body of 'X' has output port 'r', which its head does not declare",
                 "X"))
    assert diagnostics("schema A(p)(q)\nX(p)(q) = A") == []


def test_a_head_with_one_port_list_has_those_inputs_and_no_outputs() -> None:
    src = "schema Locate[m](a) <si>\nschema Grasp[i]\nAcq(a) = Locate[1]<si> : Grasp[si]"
    result = check_program(parse_program(src, "t.rs"))
    assert result.ok
    loc, acq = result.model.schemas["Locate"], result.model.schemas["Acq"]
    assert (loc.ins, loc.outs, loc.result_names) == (("a",), (), ("si",))
    assert (acq.ins, acq.outs, acq.ports_declared) == (("a",), (), True)
    expect("schema B()(q)\nX(a) = IN[a]<v> : B",
           ("the body of 'X' has output port 'q', which its head does not declare", "X"))


def test_inferred_ports_of_definitions() -> None:
    src = "schema A(p)()\nschema B()(q)\nX = A ; B\nY = X\nZ(p)(q) = Y"
    assert diagnostics(src) == []


# ------------------------------------------------------------- sequential ports

@pytest.mark.parametrize("op", [";", ":", "::", ":;"])
def test_port_both_input_and_output_in_a_sequential_composition(op: str) -> None:
    src = f"schema A(p)()\nschema B()(p)\nX = A {op} B"
    expect(src, (f"port 'p' is used both as an input and as an output of this '{op}' "
                 "composition (sequential compositions share ports by name)", f"A {op}"))


def test_primitive_ports_conflict_too() -> None:
    src = "X = IN[p]<v> : OUT[p, v]"
    expect(src, ("port 'p' is used both as an input and as an output of this ':' "
                 "composition (sequential compositions share ports by name)", "IN"))


def test_concurrent_compositions_connect_same_named_ports() -> None:
    for op in ["##", "#"]:
        assert diagnostics(f"schema A(p)()\nschema B()(p)\nX = A {op} B") == []
    assert diagnostics("schema A(p)()\nschema B()(p)\nX = (A, B) ; [A, B]") == []


# ------------------------------------------------------------ connect / expose

NET = "schema S()(x)\nschema T(y)()\n"


@pytest.mark.parametrize(("body", "message", "needle", "nth"), [
    ("(S, T) connect { S.x -> C.y }", "no component named 'C' here", "C.y", 0),
    ("(S, T) connect { S.x -> T.z }", "T has no port 'z'", "T.z", 0),
    ("(S, T) connect { S.q -> T.y }", "S has no port 'q'", "S.q", 0),
    ("(S, T) connect { T.y -> T.y }",
     "T.y is an input port; a connection must go from an output to an input", "T.y", 0),
    ("(S, S as s2) connect { S.x -> s2.x }",
     "s2.x is an output port; a connection must go from an output to an input", "s2.x", 0),
    ("(S, S, T) connect { S.x -> T.y }",
     "'S' names 2 components here; give them distinct labels with 'as'", "S.x", 0),
    ("[S, T] expose { S.nope }", "S has no port 'nope'", "S.nope", 0),
    ("[S, T] connect { S.x -> T.y } expose { T.y }",
     "port T.y is connected inside the assemblage and cannot be exposed", "T.y", 1),
])
def test_connect_and_expose_errors(body: str, message: str, needle: str, nth: int) -> None:
    expect(NET + "X = " + body, (message, needle, nth))


def test_connecting_input_to_input_and_output_to_output() -> None:
    src = NET + "X = (S, T) connect { T.y -> S.x }"
    expect(src,
           ("T.y is an input port; a connection must go from an output to an input", "T.y"),
           ("S.x is an output port; a connection must go from an output to an input", "S.x"))


def test_a_connection_may_not_join_a_component_to_itself() -> None:
    src = "schema L(a)(b)\nX = (L, NULL) connect { L.b -> L.a }"
    expect(src, ("connection L.b -> L.a joins a component to itself", "L.b"))


def test_two_ports_exposed_under_one_name() -> None:
    src = "schema S()(x)\nschema U()(w)\nX = [S, U] expose { S.x as o, U.w as o }"
    expect(src, ("two different ports are exposed as 'o'", "U.w"))


def test_an_explicit_connect_map_replaces_connection_by_name() -> None:
    src = "schema S()(x)\nschema T(x)()\nX = (S, T) connect { }"
    expect(src, ("port 'x' would be both an input and an output of this composition "
                 "(an explicit connect map replaces connection by name)", "(S"))


def test_connect_and_expose_that_are_fine() -> None:
    ok = ("schema S()(x)\nschema T(y)()\nschema U(x)()\n"
          "A1 = (S, T) connect { S.x -> T.y }\n"
          "A2 = [S as s, (T, U)] connect { s.x -> T.y, s.x -> U.x }\n"
          "A3 = [S, T] expose { S.x as out, T.y }\n"
          "A4(y)(out) = A3\n")
    assert diagnostics(ok) == []


# ------------------------------------------------------------------- recursion

@pytest.mark.parametrize(("src", "needle"), [
    ("schema A\nX = X ; A", "X ;"),
    ("schema A\nX = NULL ; X", "X", ),
    ("schema A\nX = (X, A)", "X,"),
    ("schema A\nX = STOP : X", "X"),
    ("schema A\nX = DELAY[0] ; X", "X"),
    ("schema A\nX = A # X", "X"),
    ("schema A\nX = X ## A", "X ##"),
    ("schema A\nX = [A, X]", "X]"),
])
def test_unguarded_recursion(src: str, needle: str) -> None:
    nth = 1 if needle == "X" else 0
    expect(src, ("unguarded recursion: 'X' can reach itself before any process takes a "
                 "step", needle, nth))


def test_mutual_unguarded_recursion() -> None:
    src = "schema A\nX = Y ; A\nY = NULL ; X"
    expect(src,
           ("unguarded recursion: 'X' can reach itself before any process takes a step",
            "Y ;"),
           ("unguarded recursion: 'Y' can reach itself before any process takes a step",
            "X", 1))


@pytest.mark.parametrize("body", ["A ; X", "DELAY[1] ; X", "IN[p]<v> : X", "RAN ; X",
                                  "A ## (INF ; X)", "Y ; X", "(A, B ; X)"])
def test_guarded_recursion(body: str) -> None:
    assert diagnostics(f"schema A\nschema B\nY = A\nX = {body}") == []


def test_unguarded_recurring_operators() -> None:
    expect("X = NULL :: INF",
           ("unguarded '::': its left operand can end without taking a step, so it would "
            "start copies forever", "NULL"))
    expect("X = NULL :; STOP",
           ("unguarded ':;': both operands can end without taking a step, so it would "
            "repeat forever", "NULL"))
    assert diagnostics("X = NULL :; DELAY[1]") == []
    assert diagnostics("X = RAN :: STOP") == []


# -------------------------------------------------------------------- automata

def auto(body: str) -> str:
    return "automaton R[k](a)(b) <r> {\n" + body + "\n}"


@pytest.mark.parametrize(("body", "message", "needle"), [
    ("ok s1", "automaton R must name exactly one initial state (found 0)", "R"),
    ("initial s0\ninitial s1", "automaton R must name exactly one initial state (found 2)",
     "R"),
    ("initial s0\nok s1\nabort s1\ns0 -> s1 : tau", "state 's1' cannot be both an ok and "
     "an abort end", "abort"),
    ("initial s0\ns0 -> s0 : c?v", "'c' is not an input port of R", "c?v"),
    ("initial s0\ns0 -> s0 : a?v, a?w", "one transition reads 'a' twice", "a?w"),
    ("initial s0\ns0 -> s0 : b!z", "'z' is not bound here", "z"),
    ("initial s0\ns0 -> s0 : c!1", "'c' is not an output port of R", "c!1"),
    ("initial s0\ns0 -> s0 : b!1, b!2", "one transition writes 'b' twice", "b!2"),
    ("initial s0\ns0 -> s0 : q := 1", "'q' is not a result of R", "q :="),
    ("initial s0\ns0 -> s0 : tick, b!1", "a 'tick' transition cannot read or write ports",
     "s0 ->"),
    ("initial s0\ns0 -> s1[1] : tau\ns1 -> s0 : tau",
     "state 's1' is used with 0 argument(s) here and 1 elsewhere", "s1 ->"),
    ("initial s0[w]", "'w' is not bound here", "w"),
    ("initial s0\ns0 -> s0 when y > 0 : tau", "'y' is not bound here", "y"),
])
def test_automaton_diagnostics(body: str, message: str, needle: str) -> None:
    src = auto(body)
    expect(src, (message, needle))


def test_automaton_that_is_fine() -> None:
    src = auto("initial s0\nok s1\ns0 -> s1[v] when k > 0 : a?v, b!v + 1, r := v\n"
               "s1[n] -> s1[n] : tick")
    assert diagnostics(src) == []
    assert diagnostics(src, "warning") == [
        (*at(src, "s1[n] ->"), "'s1' is an end state: transitions out of it are never taken")]
    assert diagnostics(src.replace("s1[n] -> s1[n] : tick", ""), "warning") == []


def test_a_guard_sees_parameters_not_the_values_the_transition_reads() -> None:
    src = auto("initial s0\nok s2\ns0 -> s1[v] when v > 0 : a?v\ns1[v] -> s2 when v > 0 : tau")
    expect(src, ("'v' is not bound here", "v >"))


def test_automaton_end_state_never_reached_is_a_warning() -> None:
    src = auto("initial s0\nok s9\ns0 -> s0 : tau")
    assert diagnostics(src) == []
    assert diagnostics(src, "warning") == [(1, 1, "end state 's9' is never reached by a "
                                                  "transition")]


# ----------------------------------------------------------------- robustness

def test_diagnostics_come_sorted_by_position() -> None:
    src = "X = Q2\nY = Q1 ; Q3"
    assert [(d[0], d[1]) for d in diagnostics(src)] == [(1, 5), (2, 5), (2, 10)]


def test_deeply_nested_programs_are_checked_or_reported() -> None:
    src = "schema A\nY = A\nX = " + " ; ".join(["A"] * 3000) + "\nZ = A ; A"
    result = check_program(parse_program(src, "t.rs"))
    # located at the definition that nests too deeply, not at line 1
    assert [(d.span.line, d.span.col, d.message) for d in result.diagnostics] == [
        (3, 1, "the program is nested too deeply to check: 'X' nests 3,000 levels deep "
               "(write it as several definitions)")]
    deep_expr = "schema A\nX = DELAY[" + "+".join(["1"] * 4000) + "]\n"
    result = check_program(parse_program(deep_expr, "t.rs"))
    assert [(d.span.line, d.message) for d in result.diagnostics] == [
        (2, "the program is nested too deeply to check: 'X' nests 4,001 levels deep "
            "(write it as several definitions)")]
    assert check_program(parse_program("schema A\nX = " + " ; ".join(["A"] * 50))).ok
