"""Labelled transition systems: the explicit form of a process's meaning.

An :class:`LTS` is small immutable data over integer arrays: states are ``0..n-1``,
transitions are three parallel arrays ``src``, ``lab``, ``dst`` and labels are interned
strings (``p?v``, ``q!v``, ``c.v``, ``tau``, ``tick``: docs/semantics.md).  Every state has
a status: running, ok or abort.  Algorithms live elsewhere as free functions.

Examples
--------
>>> lts = LTS.from_edges(3, [(0, "a?1", 1), (1, "tau", 2)], status=[RUNNING, RUNNING, OK])
>>> lts.num_states, lts.num_transitions, lts.label_of(1)
(3, 2, 'tau')
>>> lts.status_name(2)
'ok'
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from .rules import ABORT, OK, RUNNING

__all__ = ["ABORT", "LTS", "OK", "RUNNING", "STATUS_NAMES", "TAU", "TICK"]

STATUS_NAMES = ("running", "ok", "abort")
TAU = "tau"
TICK = "tick"

IntArray = npt.NDArray[np.int64]


@dataclass(frozen=True, eq=False)
class LTS:
    """An explicit labelled transition system with state statuses.

    Invariant: ``len(src) == len(lab) == len(dst)``; all state ids are in
    ``range(num_states)``; all label ids are in ``range(len(labels))``; labels are
    distinct strings.
    """

    labels: tuple[str, ...]
    initial: int
    status: npt.NDArray[np.int8]
    src: IntArray
    lab: IntArray
    dst: IntArray
    complete: bool = True
    #: optional human-readable description of each state (same length as status or empty)
    state_names: tuple[str, ...] = field(default=())

    @property
    def num_states(self) -> int:
        return int(self.status.shape[0])

    @property
    def num_transitions(self) -> int:
        return int(self.src.shape[0])

    def label_id(self, text: str) -> int:
        """The id of label ``text``, or -1 when the LTS has no such label."""
        try:
            return self.labels.index(text)
        except ValueError:
            return -1

    def label_of(self, transition: int) -> str:
        return self.labels[int(self.lab[transition])]

    def status_name(self, state: int) -> str:
        return STATUS_NAMES[int(self.status[state])]

    def transitions(self) -> Iterator[tuple[int, str, int]]:
        """All transitions as ``(source, label text, target)`` triples."""
        labels = self.labels
        for s, a, t in zip(self.src.tolist(), self.lab.tolist(), self.dst.tolist(), strict=True):
            yield s, labels[a], t

    def successors(self) -> list[list[tuple[int, int]]]:
        """Adjacency lists: ``succ[s]`` is a list of ``(label id, target)``."""
        succ: list[list[tuple[int, int]]] = [[] for _ in range(self.num_states)]
        for s, a, t in zip(self.src.tolist(), self.lab.tolist(), self.dst.tolist(), strict=True):
            succ[s].append((a, t))
        return succ

    @staticmethod
    def from_edges(
        num_states: int,
        edges: Iterable[tuple[int, str, int]],
        *,
        status: Sequence[int] | None = None,
        initial: int = 0,
        complete: bool = True,
        labels: Sequence[str] = (),
        state_names: Sequence[str] = (),
    ) -> LTS:
        """Build an LTS from ``(source, label, target)`` triples."""
        index: dict[str, int] = {}
        names: list[str] = []
        for text in labels:
            if text not in index:
                index[text] = len(names)
                names.append(text)
        src: list[int] = []
        lab: list[int] = []
        dst: list[int] = []
        for s, text, t in edges:
            a = index.get(text)
            if a is None:
                a = index[text] = len(names)
                names.append(text)
            src.append(s)
            lab.append(a)
            dst.append(t)
        stat = np.zeros(num_states, dtype=np.int8) if status is None else np.asarray(
            status, dtype=np.int8
        )
        if stat.shape[0] != num_states:
            raise ValueError(f"status has {stat.shape[0]} entries, expected {num_states}")
        return LTS(
            labels=tuple(names),
            initial=initial,
            status=stat,
            src=np.asarray(src, dtype=np.int64),
            lab=np.asarray(lab, dtype=np.int64),
            dst=np.asarray(dst, dtype=np.int64),
            complete=complete,
            state_names=tuple(state_names),
        )
