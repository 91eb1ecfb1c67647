"""Ports renamed where an instance is used: inside, a schema uses its own names.

``One = Echo(a)(b)`` runs the schema declared ``Echo(i)(o)`` on the slots ``a`` and
``b``: the Python schema reads ``i`` and writes ``o`` (the names it declares), and the
context's names mean nothing to it.  The same for automata and defined schemas.
"""

from __future__ import annotations

from robotschemas.kernel import conforms, run, schema

PROGRAM = """schema Echo(i)(o)
automaton Pass(i)(o) {
  initial s0
  ok s1
  s0 -> s1 : i?v, o!v
}
Relay(i)(o) = IN[i]<v> : OUT[o, v]
"""


@schema("Echo(i)(o)")
async def echo(ctx):  # type: ignore[no-untyped-def]
    await ctx.write("o", await ctx.read("i"))


@schema("Echo(i)(o)")
async def wrong_names(ctx):  # type: ignore[no-untyped-def]
    await ctx.write("b", 1)


def test_a_python_schema_uses_its_own_port_names() -> None:
    r = run(PROGRAM, term="Echo(a)(b)", schemas=[echo], inputs=["a=1@1"])
    assert (r.status, r.outputs) == ("ok", [{"port": "b", "value": 1, "time": 1.0}])
    assert conforms(PROGRAM, None, r.trace, term="Echo(a)(b)").conforms


def test_the_context_s_name_means_nothing_inside() -> None:
    r = run(PROGRAM, term="Echo(a)(b)", schemas=[wrong_names], inputs=["a=1@1"])
    assert r.status == "abort"
    assert "has no output port 'b' (output ports: o)" in r.errors[0]["message"]


def test_an_automaton_and_a_definition_renamed() -> None:
    for term in ("Pass(a)(b)", "Relay(a)(b)", "(Pass(a)(c), Relay(c)(b))"):
        r = run(PROGRAM, term=term, inputs=["a=1@2"])
        assert (r.status, r.outputs) == ("ok", [{"port": "b", "value": 1, "time": 2.0}]), term
        assert conforms(PROGRAM, None, r.trace, term=term).conforms, term


def test_a_chain_of_a_thousand_definitions_is_not_recursion() -> None:
    chain = "".join(f"A{i} = A{i + 1}\n" for i in range(1000)) + "A1000 = OUT[x, 1]\n"
    r = run(chain, "A0")
    assert (r.status, [o["port"] for o in r.outputs]) == ("ok", ["x"])
    verdict = conforms(chain, "A0", r.trace)
    assert verdict.conforms, verdict.message
