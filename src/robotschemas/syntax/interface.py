"""Ports of terms and the wiring of concurrent compositions (docs/semantics.md
section 4).

* Sequential-style compositions (``;``, ``:``, ``::``, ``:;``) share ports by name: the
  interface is the union.
* Concurrent compositions (network, assemblage, ``##``, ``#``) connect an output port of
  one component to the same-named input port of another, unless a ``connect`` map is
  given, which replaces the by-name default.  Unconnected ports become ports of the
  composite; unconnected same-named same-direction ports merge into one.  An assemblage
  then hides every port except those listed in ``expose``.

:func:`wire` computes this once, from the components' interfaces, for the checker and
for the semantics alike.

Examples
--------
>>> w = wire([Interface(("a",), ("x",)), Interface(("x",), ("b",))])
>>> [(g.name, g.source, g.targets) for g in w.groups]
[('x', (0, 'x'), ((1, 'x'),))]
>>> w.interface
Interface(ins=('a',), outs=('b',))
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

from ..errors import Diagnostic
from . import ast as A

__all__ = ["Group", "Interface", "Schemas", "Wiring", "component_index", "term_interface",
           "wire"]


class _Ports(Protocol):
    @property
    def ins(self) -> tuple[str, ...]: ...

    @property
    def outs(self) -> tuple[str, ...]: ...


class Schemas(Protocol):
    """What :func:`term_interface` needs of a program: each schema's declared ports
    (``syntax.model.Model`` is one; the model is built from interfaces, so this module
    names what it needs instead of importing it)."""

    @property
    def schemas(self) -> Mapping[str, _Ports]: ...

PortAt = tuple[int, str]  # (component index, port name of that component)


@dataclass(frozen=True)
class Interface:
    """Input and output port names, in order of first appearance."""

    ins: tuple[str, ...] = ()
    outs: tuple[str, ...] = ()

    def union(self, other: Interface) -> Interface:
        return Interface(
            tuple(dict.fromkeys((*self.ins, *other.ins))),
            tuple(dict.fromkeys((*self.outs, *other.outs))),
        )

    @property
    def conflicts(self) -> tuple[str, ...]:
        """Names that are both an input and an output."""
        return tuple(p for p in self.ins if p in self.outs)


@dataclass(frozen=True)
class Group:
    """One producer and the inputs it feeds: a transfer copies the value to every
    target in one step, when the source slot is full and every target slot is empty."""

    name: str  # the connection's name in labels ``name.value``
    source: PortAt
    targets: tuple[PortAt, ...]


@dataclass(frozen=True)
class Wiring:
    """How a concurrent composition's component ports are joined."""

    groups: tuple[Group, ...]
    #: external name -> component ports merged into it (network level)
    ext_ins: dict[str, tuple[PortAt, ...]] = field(default_factory=dict)
    ext_outs: dict[str, tuple[PortAt, ...]] = field(default_factory=dict)
    #: assemblages: exposed name -> network-level port name (None: a network, no hiding)
    exposed: dict[str, str] | None = None
    diagnostics: tuple[Diagnostic, ...] = ()

    @property
    def interface(self) -> Interface:
        if self.exposed is None:
            return Interface(tuple(self.ext_ins), tuple(self.ext_outs))
        ins = tuple(n for n, p in self.exposed.items() if p in self.ext_ins)
        outs = tuple(n for n, p in self.exposed.items() if p in self.ext_outs)
        return Interface(ins, outs)


def _refs_inside(t: A.Term) -> set[str]:
    return {s.ref_name for s in A.subterms(t) if isinstance(s, A.Instance | A.Primitive)}


def component_index(components: Sequence[A.Term], name: str) -> list[int]:
    """Indices of the components that ``name`` (in ``name.port``) can refer to.

    A direct instance or primitive whose name or ``as`` label is ``name`` wins;
    otherwise any compound component with such an instance inside it.
    """
    direct = [i for i, c in enumerate(components)
              if isinstance(c, A.Instance | A.Primitive) and c.ref_name == name]
    if direct:
        return direct
    return [i for i, c in enumerate(components) if name in _refs_inside(c)]


def wire(
    ifaces: Sequence[Interface],
    components: Sequence[A.Term] | None = None,
    connect: tuple[A.Connection, ...] | None = None,
    expose: tuple[A.Exposure, ...] | None = None,
    assemblage: bool = False,
) -> Wiring:
    """The wiring of a concurrent composition of components with ``ifaces``."""
    diags: list[Diagnostic] = []
    groups: list[Group] = []
    fed: set[PortAt] = set()
    feeding: set[PortAt] = set()
    if connect is None:
        names_out: dict[str, list[int]] = {}
        names_in: dict[str, list[int]] = {}
        for i, f in enumerate(ifaces):
            for p in f.outs:
                names_out.setdefault(p, []).append(i)
            for p in f.ins:
                names_in.setdefault(p, []).append(i)
        for p, srcs in names_out.items():
            for i in srcs:
                targets = tuple((j, p) for j in names_in.get(p, ()) if j != i)
                if targets:
                    groups.append(Group(p, (i, p), targets))
                    feeding.add((i, p))
                    fed.update(targets)
    else:
        comps = components or ()
        by_source: dict[PortAt, list[PortAt]] = {}
        labels: dict[PortAt, str] = {}
        for c in connect:
            src = _resolve(comps, ifaces, c.source, "output", diags)
            dst = _resolve(comps, ifaces, c.target, "input", diags)
            if src is None or dst is None:
                continue
            if src[0] == dst[0]:
                diags.append(Diagnostic(
                    "error", f"connection {c.source.component}.{c.source.port} -> "
                    f"{c.target.component}.{c.target.port} joins a component to itself",
                    c.span))
                continue
            fanout = by_source.setdefault(src, [])
            if dst not in fanout:
                fanout.append(dst)
            labels.setdefault(src, f"{c.source.component}.{c.source.port}")
        for src, fanout in by_source.items():
            groups.append(Group(labels[src], src, tuple(fanout)))
            feeding.add(src)
            fed.update(fanout)
    ext_ins: dict[str, list[PortAt]] = {}
    ext_outs: dict[str, list[PortAt]] = {}  # lists while building, tuples in the Wiring
    for i, f in enumerate(ifaces):
        for p in f.ins:
            if (i, p) not in fed:
                ext_ins.setdefault(p, []).append((i, p))
        for p in f.outs:
            if (i, p) not in feeding:
                ext_outs.setdefault(p, []).append((i, p))
    for p in ext_ins:
        if p in ext_outs:
            diags.append(Diagnostic(
                "error", f"port '{p}' would be both an input and an output of this "
                "composition (an explicit connect map replaces connection by name)"))
    exposed: dict[str, str] | None = None
    if assemblage:
        exposed = {}
        for e in expose or ():
            at = _resolve(components or (), ifaces, e.ref, None, diags)
            if at is None:
                continue
            i, p = at
            if (i, p) in fed or (i, p) in feeding:
                diags.append(Diagnostic(
                    "error", f"port {e.ref.component}.{e.ref.port} is connected inside the "
                    "assemblage and cannot be exposed", e.ref.span))
                continue
            prev = exposed.get(e.name)
            if prev is not None and prev != p:
                diags.append(Diagnostic(
                    "error", f"two different ports are exposed as '{e.name}'", e.span))
                continue
            exposed[e.name] = p
        ins_n = [n for n, p in exposed.items() if p in ext_ins]
        outs_n = [n for n, p in exposed.items() if p in ext_outs]
        for n in set(ins_n) & set(outs_n):
            diags.append(Diagnostic("error", f"'{n}' is exposed as an input and an output"))
    return Wiring(
        tuple(groups),
        {k: tuple(v) for k, v in ext_ins.items()},
        {k: tuple(v) for k, v in ext_outs.items()},
        exposed,
        tuple(diags),
    )


def _resolve(
    comps: Sequence[A.Term],
    ifaces: Sequence[Interface],
    ref: A.PortRef,
    direction: str | None,
    diags: list[Diagnostic],
) -> PortAt | None:
    where = f"{ref.component}.{ref.port}"
    found = component_index(comps, ref.component)
    if not found:
        diags.append(Diagnostic("error", f"no component named '{ref.component}' here",
                                ref.span))
        return None
    if len(found) > 1:
        diags.append(Diagnostic(
            "error", f"'{ref.component}' names {len(found)} components here; give them "
            "distinct labels with 'as'", ref.span))
        return None
    i = found[0]
    f = ifaces[i]
    if direction == "output" and ref.port not in f.outs:
        if ref.port in f.ins:
            diags.append(Diagnostic(
                "error", f"{where} is an input port; a connection must go from an output "
                "to an input", ref.span))
        else:
            diags.append(Diagnostic("error", f"{ref.component} has no port '{ref.port}'",
                                    ref.span))
        return None
    if direction == "input" and ref.port not in f.ins:
        if ref.port in f.outs:
            diags.append(Diagnostic(
                "error", f"{where} is an output port; a connection must go from an output "
                "to an input", ref.span))
        else:
            diags.append(Diagnostic("error", f"{ref.component} has no port '{ref.port}'",
                                    ref.span))
        return None
    if direction is None and ref.port not in f.ins and ref.port not in f.outs:
        diags.append(Diagnostic("error", f"{ref.component} has no port '{ref.port}'",
                                ref.span))
        return None
    return (i, ref.port)


def concurrent_parts(t: A.Term) -> tuple[list[A.Term], tuple[A.Connection, ...] | None,
                                          tuple[A.Exposure, ...] | None, bool]:
    """Components, connect map, expose map and hiding flag of a concurrent term."""
    if isinstance(t, A.Network):
        return list(t.components), t.connect, None, False
    if isinstance(t, A.Assemblage):
        return list(t.components), t.connect, t.expose, True
    if isinstance(t, A.Compose) and t.op in ("#", "##"):
        return [t.left, t.right], None, None, False
    raise TypeError("not a concurrent composition")


def is_concurrent(t: A.Term) -> bool:
    return isinstance(t, A.Network | A.Assemblage) or (
        isinstance(t, A.Compose) and t.op in ("#", "##"))


def term_interface(
    t: A.Term,
    model: Schemas,
    strict: bool = True,
    report: Callable[[Diagnostic], None] | None = None,
) -> Interface:
    """The ports of term ``t``; problems go to ``report`` (when given)."""

    def note(d: Diagnostic) -> None:
        if report is not None:
            report(d)

    def go(t: A.Term) -> Interface:
        if isinstance(t, A.Primitive):
            port = t.args[0] if t.args else None
            if t.name in ("IN", "OUT") and isinstance(port, A.Var):
                return Interface((port.name,), ()) if t.name == "IN" else Interface((),
                                                                                  (port.name,))
            return Interface()
        if isinstance(t, A.Instance):
            info = model.schemas.get(t.name)
            if info is None:
                return Interface()
            if t.ins is None and t.outs is None:
                return Interface(info.ins, info.outs)
            ins = t.ins if t.ins is not None and len(t.ins) == len(info.ins) else info.ins
            outs = t.outs if t.outs is not None and len(t.outs) == len(info.outs) else info.outs
            return Interface(tuple(ins), tuple(outs))
        if is_concurrent(t):
            comps, conn, expose, hide = concurrent_parts(t)
            w = wire([go(c) for c in comps], comps, conn, expose, hide)
            for d in w.diagnostics:
                note(Diagnostic(d.severity, d.message,
                                d.span if d.span.line else t.span))
            return w.interface
        assert isinstance(t, A.Compose)
        left, right = go(t.left), go(t.right)
        result = left.union(right)
        for p in result.conflicts:
            if p in left.conflicts or p in right.conflicts:
                continue
            note(Diagnostic(
                "error", f"port '{p}' is used both as an input and as an output of this "
                f"'{t.op}' composition (sequential compositions share ports by name)",
                t.span))
        return result

    return go(t)
