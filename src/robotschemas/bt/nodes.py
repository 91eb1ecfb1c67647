"""The mapping: every BehaviorTree.CPP 4 node as an RS term (argued in ``docs/bt.md``).

SUCCESS is ``ok``, FAILURE is ``abort``, RUNNING is an instance still alive; one tick
of the tree is one RS time unit (``--tick-ms`` milliseconds, default 100).  Every tree
node becomes a definition of its own (``MainTree_L12_Fallback``: tree, XML line, node
ID), so no two nodes are ever one SI by Definition 7, and traces name the node.

:class:`Mapper` maps the trees of a document; it dispatches each element on its tag
to the module that maps that kind of node: ``bt/sequences.py`` (sequences, fallbacks,
IfThenElse, WhileDoElse), ``bt/parallel.py``, ``bt/decorators.py`` (with SubTree,
Sleep, AlwaysSuccess, AlwaysFailure), ``bt/conditions.py`` (scripts, Precondition,
Switch, pre- and post-conditions), ``bt/controls.py`` (nodes of a control library)
and ``bt/leaves.py`` (every other element without children).  The constructions they
share (the status branch, the re-check loop) are in ``bt/blocks.py``.

The internal ports are connected by name inside each construct and hidden by the
assemblage around each tree (``MainTree = [MainTree_L3_Sequence]``).

Examples
--------
>>> sorted(set(HANDLERS) - BUILTIN), sorted(BUILTIN - set(HANDLERS))
([], [])
"""

from __future__ import annotations

from .blackboard import Board
from .blocks import Handler, Options, Scope, err
from .conditions import HANDLERS as CONDITION_HANDLERS
from .conditions import POST, PRE, post_conditions, pre_conditions
from .controls import expand_control
from .decorators import HANDLERS as DECORATOR_HANDLERS
from .leaves import LeafUse, fill_arguments, leaf
from .model import Document, Element
from .names import rs_name
from .parallel import HANDLERS as PARALLEL_HANDLERS
from .program import Program
from .sequences import HANDLERS as SEQUENCE_HANDLERS

__all__ = ["BUILTIN", "CONTROL", "DECORATOR", "HANDLERS", "LEAF_MODELS", "Mapper", "Options",
           "Scope"]

CONTROL = ("Sequence", "SequenceWithMemory", "SequenceStar", "ReactiveSequence",
           "Fallback", "ReactiveFallback", "Parallel", "ParallelAll", "IfThenElse",
           "WhileDoElse", "Switch2", "Switch3", "Switch4", "Switch5", "Switch6")
DECORATOR = ("Inverter", "ForceSuccess", "ForceFailure", "Repeat", "RetryUntilSuccessful",
             "RetryUntilSuccesful", "KeepRunningUntilFailure", "RunOnce", "Timeout",
             "Delay", "Precondition", "SubTree", "SubTreePlus")
ACTION = ("AlwaysSuccess", "AlwaysFailure", "Sleep", "Script", "ScriptCondition",
          "SetBlackboard", "UnsetBlackboard")
BUILTIN = frozenset(CONTROL + DECORATOR + ACTION)
LEAF_MODELS = ("abstract", "instant", "success", "failure")
#: the built-in nodes: node ID -> how it is mapped
HANDLERS: dict[str, Handler] = {**SEQUENCE_HANDLERS, **PARALLEL_HANDLERS,
                                **DECORATOR_HANDLERS, **CONDITION_HANDLERS}


class Mapper:
    """Maps the trees of one document into one :class:`Program` (a
    :class:`robotschemas.bt.blocks.NodeMapper` for the modules that map the nodes)."""

    def __init__(self, doc: Document, options: Options) -> None:
        self.doc = doc
        self.opts = options
        self.models = {**doc.models, **options.models}
        self.prog = Program(doc.file)
        self.board = Board("")
        self._leaf_uses: list[LeafUse] = []
        for tid in doc.trees:
            self.prog.reserve(rs_name(tid))

    def map_all(self) -> Program:
        """Every tree of the document as a definition; the program."""
        for tid, root in self.doc.trees.items():
            name = rs_name(tid)
            self.board = Board(name)
            body = self.node(root, Scope(name, (tid,)))
            if self._finish_board(name):
                body = f"{body} ## {name}_Blackboard"
            self.prog.define_as(name, f"[{body}]", f"{self.doc.file}:"
                                f"{self.doc.tree_spans[tid].line}: <BehaviorTree ID=\"{tid}\">")
            self.prog.trees.append(name)
        self.prog.main = self.doc.main
        fill_arguments(self.prog, self._leaf_uses)
        self._leaf_uses = []
        return self.prog

    def _finish_board(self, tree: str) -> bool:
        """Decide the tree's tracked entries; give every site its term; whether the
        tree needs its blackboard automaton."""
        board = self.board
        board.infer()
        for s in board.sites:
            self.prog.set_body(s.name, board.site_term(s))
            if not board.tracked(s):
                self.prog.warnings.append(
                    f"{s.where}: a blackboard entry of this script has values not known "
                    "here (a leaf or the application sets it, or it takes more than "
                    "16 values): the script is abstract, any outcome may come")
        if not any(board.tracked(s) for s in board.sites):
            return False
        self.prog.automata.append(board.automaton(f"{tree}_Blackboard"))
        self.prog.reserve(f"{tree}_Blackboard")
        return True

    def node(self, el: Element, sc: Scope) -> str:
        """The name of the definition that stands for ``el`` (mapped on the way),
        with its pre- and post-conditions."""
        name = self._node(el, sc)
        if any(el.has(a) for a in POST):
            name = post_conditions(self, el, sc, name)
        if any(el.has(a) for a in PRE):
            name = pre_conditions(self, el, sc, name)
        return name

    def _node(self, el: Element, sc: Scope) -> str:
        handler = HANDLERS.get(el.tag)
        if handler is not None:
            return handler(self, el, sc)
        if el.tag in self.opts.controls:
            return expand_control(self, el, sc)
        if el.children:
            raise err(el, f"unknown control node <{el.tag}> (it has children): "
                      "give it in a control library with --controls FILE.rs")
        name, use = leaf(self, el, sc)
        self._leaf_uses.append(use)
        return name
