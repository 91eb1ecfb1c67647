"""The explorer benchmark's families in Promela with their labels, for LTL with SPIN.

``bench/bench_explore.py`` writes each family in Promela so that SPIN's states are ours.
An LTL property of ours speaks of *labels* (the step taken from a position), which a
Promela state does not show, so the models here add one global, ``last``: every atomic
step (one RS step) also sets ``last`` to the code of its label.  SPIN's state ``i + 1``
then shows the label of our position ``i``, and our formula F becomes ``X F'`` for
SPIN, where F' reads each action atom as a test of ``last``.  SPIN as Debian builds it
has no ``X`` in its LTL; only SPIN's initial state has ``last == NONE``, so that first
``X F'`` is ``(last == NONE) U (last != NONE && F')``, and properties with ``next``
inside (time bounds unfold into ``next``) are cross-checked by the brute-force
evaluator of the tests instead.

A run of ours that ends (the alarm, once the button is pressed) goes on in its end
state by a step that matches no action atom; in Promela a last process ``Done`` sets
``last = END`` once everything has ended (no input, no output left), and SPIN's own
stutter extension of a finite run repeats that state: the two words are the same.

:func:`spin_formula` writes a property (through the checker's own negation normal
form, so both tools see the same unfolding of time bounds) in SPIN's syntax;
:func:`check_with_spin` runs ``spin -a`` on the model with the property as an ``ltl``
block, compiles ``pan`` without partial-order reduction and runs ``pan -a``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

from .bench_explore import DOMAIN, T1, T2, alarm_clock, run_measured

NONE, END, TAU, TICK = 0, 1, 2, 3


@dataclass(frozen=True)
class Labelled:
    """A model and its label codes: ``codes[label]`` for every label of the family."""

    text: str
    codes: dict[str, int]


def _codes(ins: list[str], outs: list[str], out_values: dict[str, tuple[int, ...]] | None = None
           ) -> dict[str, int]:
    codes = {"tau": TAU, "tick": TICK}
    nxt = 4
    for p in ins:
        for v in DOMAIN:
            codes[f"{p}?{v}"] = nxt
            nxt += 1
    for p in outs:
        for v in (out_values or {}).get(p, DOMAIN):
            codes[f"{p}!{v}"] = nxt
            nxt += 1
    return codes


def _set(code: int | str) -> str:
    """What every step does besides its own work: record its label."""
    return f"last = {code}"


HEAD = "byte last = 0;"


def _writer(name: str, chan: str, port: str, codes: dict[str, int], guard: str = "") -> str:
    g = f"{guard} && nfull({chan}) -> " if guard else ""
    opts = " ".join(f":: atomic {{ {g}{chan}!{v}; {_set(codes[f'{port}?{v}'])} }}"
                    for v in DOMAIN)
    return f"active proctype {name}() {{ do {opts} od }}"


def _reader(name: str, chan: str, port: str, codes: dict[str, int]) -> str:
    base = codes[f"{port}!{DOMAIN[0]}"]
    return (f"active proctype {name}() {{ byte w; do :: atomic {{ {chan}?w; "
            f"{_set(f'{base} + w')}; w = 0 }} od }}")


def _relay(name: str, src: str, dst: str) -> str:
    return (f"active proctype {name}() {{ byte v;\n"
            f"  do :: atomic {{ {src}?v; {_set(TAU)} }}; "
            f"atomic {{ {dst}!v; v = 0; {_set(TAU)} }} od\n}}")


def pipeline(n: int) -> Labelled:
    codes = _codes(["x0"], [f"x{n}"])
    out = [f"/* relay pipeline, N = {n}, with labels (bench/_promela_ltl.py) */",
           HEAD]
    out += [f"chan i{k} = [1] of {{byte}}; chan o{k} = [1] of {{byte}};" for k in range(n)]
    out.append(_writer("EnvIn", "i0", "x0", codes))
    out.append(_reader("EnvOut", f"o{n - 1}", f"x{n}", codes))
    out += [_relay(f"Relay{k}", f"i{k}", f"o{k}") for k in range(n)]
    out += [f"active proctype Wire{k}() {{ byte w;\n"
            f"  do :: atomic {{ nempty(o{k}) && nfull(i{k + 1}) -> o{k}?w; i{k + 1}!w; "
            f"w = 0; {_set(TAU)} }} od\n}}" for k in range(n - 1)]
    return Labelled("\n".join(out) + "\n", codes)


def loops(n: int) -> Labelled:
    codes = _codes([f"a{k}" for k in range(n)], [f"b{k}" for k in range(n)])
    out = [f"/* {n} concurrent IN:OUT loops, with labels (bench/_promela_ltl.py) */",
           HEAD]
    out += [f"chan a{k} = [1] of {{byte}}; chan b{k} = [1] of {{byte}};" for k in range(n)]
    for k in range(n):
        out.append(_writer(f"EnvA{k}", f"a{k}", f"a{k}", codes))
        out.append(_reader(f"EnvB{k}", f"b{k}", f"b{k}", codes))
        out.append(_relay(f"Loop{k}", f"a{k}", f"b{k}"))
    return Labelled("\n".join(out) + "\n", codes)


def alarm(n: int) -> Labelled:
    rings = [f"ring{k}" for k in range(n)]
    codes = _codes(["button"], rings, {r: (1,) for r in rings})
    pend = [f"pend{k}" for k in range(n)]

    def set_all(v: int) -> str:
        return " ".join(f"{p} = {v};" for p in pend)

    calm = " && ".join(["empty(button)", *(f"(!pend{k} || full(ring{k}))" for k in range(n))])
    out = [f"/* the alarm clock (37), {n} bells, Repeater[{T1}, {T2}], with labels "
           "(bench/_promela_ltl.py); see bench_explore.py for the model */",
           f"#define T1 {T1}", f"#define T2 {T2}", HEAD,
           "chan button = [1] of {byte};"]
    out += [f"chan ring{k} = [1] of {{byte}}; bool pend{k} = 0;" for k in range(n)]
    out.append("bool alive = 1; byte phase = 0; byte cnt = T1;")
    out.append(f"#define CALM ({calm})")
    out.append(_writer("EnvButton", "button", "button", codes, guard="alive"))
    out += [f"active proctype EnvRing{k}() {{ do :: atomic {{ ring{k}?_; "
            f"{_set(codes[f'ring{k}!1'])} }} od }}" for k in range(n)]
    out.append("active proctype Button() {\n"
               "  atomic { nempty(button) -> button?_; alive = 0; phase = 0; cnt = 0; "
               f"{set_all(0)} {_set(TAU)} }}\n}}")
    out += [f"active proctype Ring{k}() {{\n"
            f"  do :: atomic {{ pend{k} && nfull(ring{k}) -> ring{k}!1; pend{k} = 0; "
            f"{_set(TAU)} }} od\n}}" for k in range(n)]
    out.append(alarm_clock(n, _set(TICK)))
    done = " && ".join(["!alive", "empty(button)", *(f"empty(ring{k})" for k in range(n))])
    out.append(f"active proctype Done() {{ atomic {{ {done} -> {_set(END)} }} }}")
    return Labelled("\n".join(out) + "\n", codes)


MODELS = {"pipeline": pipeline, "loops": loops, "alarm": alarm}


def spin_formula(formula: str, codes: dict[str, int]) -> str:
    """Our LTL ``formula`` as a SPIN ``ltl`` formula over ``last`` (module doc)."""
    from robotschemas.verify.ltl import Core
    from robotschemas.verify.parse import parse_ltl

    core = Core(domain=lambda port: DOMAIN)
    f = core.translate(parse_ltl(formula))

    def atom(i: int) -> str:
        kind, text = core.atoms[i]
        if kind == "state":
            raise ValueError(f"state atoms have no Promela twin here: {text}")
        if kind == "word" and text == "any":
            return f"(last != {END})"
        if kind == "prefix":
            hits = [c for label, c in codes.items() if label.startswith(text)]
            return "(" + " || ".join(f"last == {c}" for c in hits) + ")" if hits else "false"
        code = codes.get(text)
        return f"(last == {code})" if code is not None else "false"

    if any(core.nodes[g][0] == "X" for g in core.subformulas(f)):
        raise ValueError(f"{formula!r} has a next inside: SPIN's LTL here has no X")
    body = core.show(f, atom, {"&": "&&", "|": "||", "U": "U", "R": "V"})
    return f"((last == {NONE}) U ((last != {NONE}) && {body}))"


_STORED = re.compile(r"^\s*(\d+) states, stored", re.M)
_TRANS = re.compile(r"^\s*(\d+) transitions \(= stored\+matched\)", re.M)
_ERRORS = re.compile(r"errors: (\d+)")


def check_with_spin(model: Labelled, formula: str, workdir: Path,
                    expected_states: int = 100_000) -> dict[str, float]:
    """``spin -a`` with ``formula`` as an ``ltl`` block, ``gcc -O2 -DNOREDUCE``, ``pan
    -a``: whether it holds (no acceptance cycle), pan's stored states, and the CPU
    seconds of pan and of the build."""
    workdir.mkdir(parents=True, exist_ok=True)
    text = model.text + f"ltl p {{ {spin_formula(formula, model.codes)} }}\n"
    (workdir / "model.pml").write_text(text, encoding="utf-8")
    build = 0.0
    for cmd in (["spin", "-a", "model.pml"], ["gcc", "-O2", "-DNOREDUCE", "-o", "pan",
                                              "pan.c"]):
        ran = run_measured(cmd, cwd=workdir, timeout=600)
        if ran.code != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed:\n{ran.out}{ran.err}")
        build += ran.cpu
    w = min(28, max(12, math.ceil(math.log2(max(expected_states, 2))) + 1))
    depth = max(10_000, 2 * expected_states + 1000)
    ran = run_measured([str(workdir / "pan"), "-a", "-n", f"-m{depth}", f"-w{w}"],
                       cwd=workdir)
    out = ran.out + ran.err
    stored, trans, errors = _STORED.search(out), _TRANS.search(out), _ERRORS.search(out)
    if stored is None or errors is None:
        raise RuntimeError(f"could not read pan's output:\n{out}")
    return {"holds": float(int(errors.group(1)) == 0), "states": int(stored.group(1)),
            "transitions": int(trans.group(1)) if trans else -1, "cpu": ran.cpu,
            "build": build, "peak_mb": ran.maxrss_mb if ran.maxrss_mb is not None
            else float("nan"), "truncated": float("max search depth too small" in out)}
