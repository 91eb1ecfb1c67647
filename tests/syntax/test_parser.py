"""The parser, construct by construct (docs/language.md)."""

from __future__ import annotations

import pytest

from robotschemas.errors import RSSyntaxError
from robotschemas.syntax import ast as A
from robotschemas.syntax.model import build_model
from robotschemas.syntax.parser import grammar_text, parse_expr, parse_program, parse_term

from .helpers import syntax_error


def one(src: str) -> A.Statement:
    prog = parse_program(src, "t.rs")
    assert len(prog.statements) == 1, prog.statements
    return prog.statements[0]


def inst(name: str, **kw: object) -> A.Instance:
    return A.Instance(name, **kw)  # type: ignore[arg-type]


# ------------------------------------------------------------------ port declarations

def test_port_declaration_with_every_kind_of_domain() -> None:
    decl = one('port a, b: 0..3, colour: {red, green, 3, "dark blue"}, flag: bool, c')
    assert isinstance(decl, A.PortDecl)
    assert [s.name for s in decl.specs] == ["a", "b", "colour", "flag", "c"]
    assert decl.specs[0].domain is None
    assert decl.specs[1].domain == A.RangeDomain(0, 3)
    assert decl.specs[2].domain == A.EnumDomain(("red", "green", 3, "dark blue"))
    assert decl.specs[3].domain == A.BoolDomain()
    assert decl.specs[4].domain is None


def test_port_domain_rule_next_domain_then_default() -> None:
    model, diags = build_model(parse_program("port a, b: 0..3, c: bool, d, e\nport f: -2..-1"))
    assert diags == []
    assert model.domain("a") == (0, 1, 2, 3)  # takes the next domain written after it
    assert model.domain("b") == (0, 1, 2, 3)
    assert model.domain("c") == (False, True)
    assert model.domain("d") == (0, 1)  # trailing names get {0, 1}
    assert model.domain("e") == (0, 1)
    assert model.domain("f") == (-2, -1)
    assert model.domain("never_declared") == (0, 1)


def test_enum_names_become_constants() -> None:
    model, _ = build_model(parse_program("port c: {red, green, 7}"))
    assert model.enum_constants == {"red": "red", "green": "green"}


@pytest.mark.parametrize(("src", "expected"), [
    ("port a: 3..1", (1, 9, "empty range 3..1")),
    ("port a: {x, y, x}", (1, 9, "a value is listed twice in this domain")),
    ("port a: int", (1, 9, "unknown domain 'int'; write lo..hi, {v1, v2, ...} or bool")),
    ("port", (1, 5, "unexpected end of input; expected a name")),
    ("port a: 0..99999999999999999999",
     (1, 9, "this range has 100,000,000,000,000,000,000 values; a domain may have at most "
            "1,000,000")),
    ("port a: -5..999995", (1, 9, "this range has 1,000,001 values; a domain may have at "
                                  "most 1,000,000")),
    ("port a: 0.." + "9" * 4301, (1, 12, "this integer has 4,301 digits; at most 4,300 are "
                                         "allowed")),
    ("schema D <v: {1, " + "7" * 5000 + "}>",
     (1, 18, "this integer has 5,000 digits; at most 4,300 are allowed")),
])
def test_bad_port_declarations(src: str, expected: tuple[int, int, str]) -> None:
    assert syntax_error(src) == expected


def test_the_largest_domain_and_integer_are_accepted() -> None:
    prog = parse_program("port a: -5..999994\nT = DELAY[" + "9" * 4300 + "]")
    m, _ = build_model(prog)
    assert len(m.port_domains["a"]) == 1_000_000


@pytest.mark.parametrize(("src", "expected"), [
    ("T = DELAY[1e999]", (1, 11, "the number 1e999 is too large (a number must be below "
                                 "about 1.8e308)")),
    ("T = OUT[b, 2.5E+400] ; NULL", (1, 12, "the number 2.5E+400 is too large (a number "
                                            "must be below about 1.8e308)")),
    ("T = P[x = 1 + " + "1" * 4400 + "]", (1, 15, "this integer has 4,400 digits; at most "
                                                  "4,300 are allowed")),
    ("automaton C(a) { initial s ok t s -> t : a?" + "5" * 4301 + " }",
     (1, 44, "this integer has 4,301 digits; at most 4,300 are allowed")),
])
def test_numbers_that_cannot_be_represented_are_located(
        src: str, expected: tuple[int, int, str]) -> None:
    assert syntax_error(src) == expected


def test_tiny_floats_are_zero_not_errors() -> None:
    assert parse_expr("1e-999") == A.Num(0.0)


# ------------------------------------------------------------------ schema declarations

@pytest.mark.parametrize(("src", "head"), [
    ("schema GT", A.Head("GT")),
    ("schema Jset(s, x)(u)", A.Head("Jset", None, ("s", "x"), ("u",))),
    ("schema Dial()() <v>", A.Head("Dial", None, (), (), (A.ResultSpec("v"),))),
    ("schema Locate[m] <si>", A.Head("Locate", ("m",), None, None, (A.ResultSpec("si"),))),
    ("schema Jpos[i]()(x)", A.Head("Jpos", ("i",), (), ("x",))),
    # one port list is the inputs (no outputs written)
    ("schema Locate[m](a) <si>", A.Head("Locate", ("m",), ("a",), None,
                                        (A.ResultSpec("si"),))),
    ("schema Sink(a, b)", A.Head("Sink", None, ("a", "b"), None)),
    ("schema S[] <>", A.Head("S", (), None, None, ())),
    ("schema D <v: 0..3, w: {a, b}>",
     A.Head("D", None, None, None, (A.ResultSpec("v", A.RangeDomain(0, 3)),
                                    A.ResultSpec("w", A.EnumDomain(("a", "b")))))),
])
def test_schema_declarations(src: str, head: A.Head) -> None:
    decl = one(src)
    assert isinstance(decl, A.SchemaDecl)
    assert decl.head == head


def test_head_span_covers_the_whole_head() -> None:
    decl = one("schema Jset(s, x)(u) <v>")
    assert isinstance(decl, A.SchemaDecl)
    span = decl.head.span
    assert (span.line, span.col, span.end_line, span.end_col) == (1, 8, 1, 25)
    assert (decl.span.col, decl.span.end_col) == (1, 25)


# -------------------------------------------------------- definitions and restrictions

def test_definition_with_params_ports_and_results() -> None:
    d = one("Joint[i](s)()<v: bool> = Jset(s, x)(u)")
    assert isinstance(d, A.Definition)
    assert not d.restriction
    assert d.head == A.Head("Joint", ("i",), ("s",), (), (A.ResultSpec("v", A.BoolDomain()),))
    assert d.body == inst("Jset", ins=("s", "x"), outs=("u",))


@pytest.mark.parametrize("op", ["==", "≡"])
def test_restriction_both_spellings(op: str) -> None:
    d = one(f"AX[v1, v2] {op} A[3, v1, v2]")
    assert isinstance(d, A.Definition)
    assert d.restriction
    assert d.body == inst("A", args=(A.Arg(None, A.Num(3)), A.Arg(None, A.Var("v1")),
                                     A.Arg(None, A.Var("v2"))))


def test_restriction_spellings_give_equal_programs() -> None:
    assert parse_program("S1<x> == Sel[1]<x>") == parse_program("S1<x> ≡ Sel[1]<x>")


# ---------------------------------------------------------------------------- instances

def test_instance_with_every_part() -> None:
    t = parse_term("P[2, i = 2*x + x^2](a, b)(c)<r, s> as p1")
    assert t == A.Instance(
        "P",
        (A.Arg(None, A.Num(2)),
         A.Arg("i", A.BinOp("+", A.BinOp("*", A.Num(2), A.Var("x")),
                            A.BinOp("^", A.Var("x"), A.Num(2))))),
        ("a", "b"), ("c",), ("r", "s"), "p1")
    assert t.ref_name == "p1"


def test_empty_brackets_are_the_same_as_none() -> None:
    assert parse_term("A[]<>") == parse_term("A")
    assert parse_term("A()()") == inst("A", ins=(), outs=())
    assert parse_term("A()()") != parse_term("A")


def test_instance_span() -> None:
    t = parse_term("  Move[x](a)(b)<r> as m ; B")
    assert isinstance(t, A.Compose)
    s = t.left.span
    assert (s.line, s.col, s.end_line, s.end_col) == (1, 3, 1, 24)
    assert (t.span.col, t.span.end_col) == (3, 28)


@pytest.mark.parametrize(("src", "prim"), [
    ("NULL", A.Primitive("NULL")),
    ("ABORT", A.Primitive("ABORT")),
    ("INF", A.Primitive("INF")),
    ("STOP", A.Primitive("STOP")),
    ("RAN", A.Primitive("RAN")),
    ("IN[p]<v>", A.Primitive("IN", (A.Var("p"),), ("v",))),
    ("OUT[q, v + 1]", A.Primitive("OUT", (A.Var("q"), A.BinOp("+", A.Var("v"), A.Num(1))))),
    ("DELAY[t1 + t2]", A.Primitive("DELAY", (A.BinOp("+", A.Var("t1"), A.Var("t2")),))),
    ("EXISTS[Light]<si>", A.Primitive("EXISTS", (A.Var("Light"),), ("si",))),
    ("LOCATE[m]<i>", A.Primitive("LOCATE", (A.Var("m"),), ("i",))),
    ("NULL as n", A.Primitive("NULL", label="n")),
])
def test_every_primitive(src: str, prim: A.Primitive) -> None:
    assert parse_term(src) == prim


@pytest.mark.parametrize(("src", "expected"), [
    ("X = IN(a)()[p]", (1, 12, "unexpected '['")),
    ("X = IN[p](a)()<v>", (1, 5, "the primitive IN takes no port lists")),
    ("X = DELAY[t = 3]", (1, 11, "the primitive DELAY takes positional arguments only")),
])
def test_primitive_syntax_errors(src: str, expected: tuple[int, int, str]) -> None:
    line, col, msg = syntax_error(src)
    assert (line, col) == expected[:2]
    assert msg.startswith(expected[2].split("; expected")[0])


# -------------------------------------------------------------- networks, assemblages

def test_network_and_connect() -> None:
    t = parse_term("(A, B) connect { A.x -> B.y, A.x -> C.z }")
    assert t == A.Network(
        (inst("A"), inst("B")),
        (A.Connection(A.PortRef("A", "x"), A.PortRef("B", "y")),
         A.Connection(A.PortRef("A", "x"), A.PortRef("C", "z"))))


def test_network_without_connect_block_is_by_name() -> None:
    t = parse_term("(A, B, C)")
    assert isinstance(t, A.Network)
    assert t.connect is None


def test_one_component_parentheses_group() -> None:
    assert parse_term("(A)") == inst("A")
    assert parse_term("((A ; B))") == A.Compose(";", inst("A"), inst("B"))
    assert parse_term("(A) connect { }") == A.Network((inst("A"),), ())


def test_assemblage_with_connect_and_expose() -> None:
    t = parse_term("[Jpos[i]()(x), Jset(s, x)(u)] connect { Jpos.x -> Jset.x } "
                   "expose { Jset.s as s, Jset.u }")
    assert isinstance(t, A.Assemblage)
    assert len(t.components) == 2
    assert t.connect == (A.Connection(A.PortRef("Jpos", "x"), A.PortRef("Jset", "x")),)
    assert t.expose == (A.Exposure(A.PortRef("Jset", "s"), "s"),
                        A.Exposure(A.PortRef("Jset", "u"), "u"))


def test_assemblage_blocks_are_optional_and_may_be_empty() -> None:
    assert parse_term("[A]") == A.Assemblage((inst("A"),))
    assert parse_term("[]") == A.Assemblage(())
    assert parse_term("[A] expose { }") == A.Assemblage((inst("A"),), None, ())
    assert parse_term("[A, B] connect { }") == A.Assemblage((inst("A"), inst("B")), ())


def test_network_takes_no_expose_block() -> None:
    line, col, msg = syntax_error("X = (A, B) expose { A.x }")
    assert (line, col) == (1, 12)
    assert msg.startswith("unexpected 'expose'")


# ---------------------------------------------------------------------------- operators

@pytest.mark.parametrize("op", A.OPERATORS)
def test_every_operator(op: str) -> None:
    assert parse_term(f"P {op} Q") == A.Compose(op, inst("P"), inst("Q"))


def test_operators_need_no_spaces() -> None:
    assert parse_term("A##B#C;D:E::F:;G") == parse_term("A ## B # C ; D : E :: F :; G")


# ------------------------------------------------------------------------- expressions

@pytest.mark.parametrize(("src", "expr"), [
    ("42", A.Num(42)),
    ("2.5", A.Num(2.5)),
    ("1e3", A.Num(1000.0)),
    ("1.5e-2", A.Num(0.015)),
    ('"a\\"b\\n\\\\"', A.Str('a"b\n\\')),
    ("true", A.Bool(True)),
    ("false", A.Bool(False)),
    ("pi", A.Var("pi")),
    ("-x", A.Unary("-", A.Var("x"))),
    ("+x", A.Unary("+", A.Var("x"))),
    ("not a", A.Unary("not", A.Var("a"))),
    ("max(1, 2, 3)", A.Call("max", (A.Num(1), A.Num(2), A.Num(3)))),
    ("f()", A.Call("f", ())),
    ("a and b or c", A.BinOp("or", A.BinOp("and", A.Var("a"), A.Var("b")), A.Var("c"))),
    ("not a == b", A.Unary("not", A.BinOp("==", A.Var("a"), A.Var("b")))),
    ("1 - 2 - 3", A.BinOp("-", A.BinOp("-", A.Num(1), A.Num(2)), A.Num(3))),
    ("2 ^ 3 ^ 2", A.BinOp("^", A.Num(2), A.BinOp("^", A.Num(3), A.Num(2)))),
    ("-2 ^ 2", A.Unary("-", A.BinOp("^", A.Num(2), A.Num(2)))),
    ("2 ^ -1", A.BinOp("^", A.Num(2), A.Unary("-", A.Num(1)))),
    ("a * (b + c) % d", A.BinOp("%", A.BinOp("*", A.Var("a"),
                                             A.BinOp("+", A.Var("b"), A.Var("c"))),
                                A.Var("d"))),
    ("x <= 1 != y", None),  # comparisons do not chain
])
def test_expressions(src: str, expr: A.Expr | None) -> None:
    if expr is None:
        with pytest.raises(RSSyntaxError):
            parse_expr(src)
    else:
        assert parse_expr(src) == expr


def test_paper_parameter_forms() -> None:
    # P_{i=2x+x^2}, Q_{sin(theta)-1}, R_{v1=ln(x), v2=e^{2x}}
    assert parse_term("P[i = 2*x + x^2]").args[0].name == "i"  # type: ignore[union-attr]
    q = parse_term("Q[sin(theta) - 1]")
    assert isinstance(q, A.Instance)
    assert q.args[0].value == A.BinOp("-", A.Call("sin", (A.Var("theta"),)), A.Num(1))
    r = parse_term("R[v1 = ln(x), v2 = e^(2*x)]")
    assert isinstance(r, A.Instance)
    assert [a.name for a in r.args] == ["v1", "v2"]
    assert r.args[1].value == A.BinOp("^", A.Var("e"), A.BinOp("*", A.Num(2), A.Var("x")))


def test_named_argument_versus_comparison() -> None:
    t = parse_term("A[x = 1, x == 1]")
    assert isinstance(t, A.Instance)
    assert t.args == (A.Arg("x", A.Num(1)), A.Arg(None, A.BinOp("==", A.Var("x"), A.Num(1))))


# ------------------------------------------------------------------------ syntax errors

@pytest.mark.parametrize(("src", "expected"), [
    ("X = ", (1, 5, "unexpected end of input; expected one of '(', '[', a name")),
    ("schema A\nX = A ;; B", (2, 8, "unexpected ';'; expected one of '(', '[', a name")),
    ("X = A $ B", (1, 7, "unexpected character '$'")),
    ("X = A\x00", (1, 6, "the input contains a NUL character")),
    ("schema A\nX = A ;\x00 A", (2, 8, "the input contains a NUL character")),
    ("schema 3", (1, 8, "unexpected '3'; expected a name")),
    ("X = (A, B", (1, 10, "unexpected end of input; expected one of ')', ','")),
    ("X = [A, B", (1, 10, "unexpected end of input; expected one of ']', ','")),
    ("X = A(a)", (1, 9, "unexpected end of input; expected '('")),
    ('X = A["unterminated]', (1, 7, "unexpected character '\"'")),
])
def test_syntax_error_messages_and_positions(src: str, expected: tuple[int, int, str]) -> None:
    line, col, msg = syntax_error(src)
    assert (line, col) == expected[:2]
    head, _, want = expected[2].partition("; expected ")
    assert msg.startswith(head)
    if want:  # the expected tokens, in any order, by user-facing names
        got = msg.partition("; expected ")[2].removeprefix("one of ")
        assert sorted(got.split(", ")) == sorted(want.removeprefix("one of ").split(", "))


def test_syntax_errors_never_name_lark() -> None:
    for src in ["X = ", "X = A ;; B", "X = A $", "automaton { }", "port a: {}"]:
        with pytest.raises(RSSyntaxError) as info:
            parse_program(src)
        assert "lark" not in str(info.value).lower()
        assert "Token(" not in str(info.value)


def test_entry_points_reject_trailing_text() -> None:
    with pytest.raises(RSSyntaxError):
        parse_term("A ; B C")
    with pytest.raises(RSSyntaxError):
        parse_expr("1 + 2 3")
    assert parse_term("\n A ; B \n") == parse_term("A ; B")


def test_non_text_input_is_a_type_error() -> None:
    with pytest.raises(TypeError, match="text must be a str, not bytes"):
        parse_program(b"X = A")  # type: ignore[arg-type]


def test_deep_nesting_parses_without_recursion() -> None:
    depth = 3000
    t = parse_term("(" * depth + "A" + ")" * depth)
    assert t == inst("A")
    chain = parse_term(" ; ".join(["A"] * depth))
    n = 0
    while isinstance(chain, A.Compose):
        chain, n = chain.right, n + 1
    assert n == depth - 1


def test_grammar_text_is_the_shipped_grammar() -> None:
    text = grammar_text()
    assert "term_start" in text
    assert 'BITRANS: "#"' in text
