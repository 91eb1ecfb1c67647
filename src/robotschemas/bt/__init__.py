"""Behaviour trees in: BehaviorTree.CPP XML imported as RS (``docs/bt.md``).

``import_tree(path, text, options)`` is the front end the loader uses for ``.xml``
files; ``leaf``, ``get_input`` and ``set_output`` write a tree's leaves in Python for
``rs run``.
"""

from .importer import import_program as import_program
from .importer import import_tree as import_tree
from .runtime import Blackboard as Blackboard
from .runtime import Script as Script
from .runtime import get_input as get_input
from .runtime import leaf as leaf
from .runtime import scripted_leaves as scripted_leaves
from .runtime import set_output as set_output

__all__ = ["Blackboard", "Script", "get_input", "import_program", "import_tree", "leaf",
           "scripted_leaves", "set_output"]
