"""The distributed kernel: one RS plan over several processes and machines, over Zenoh.

``rs run FILE PLAN --place NAME=NODE ...`` (or :func:`run_distributed`) runs the
instances of definition or label ``NAME`` on node ``NODE``, with the semantics of the
single-process kernel: creations, kills and ends decided by the node that holds the
composite, ports lent between nodes, virtual time global (a tick when every node is
quiescent), one trace whose events name their nodes.  ``rs node NODE --connect
ENDPOINT`` is a node started by hand.  ROS 2 topics can be bound to top-level ports
(rmw_zenoh's format, ``distributed/ros2``).  See ``docs/distributed.md``.
"""

from __future__ import annotations

from .placement import COORDINATOR as COORDINATOR
from .run import run_distributed as run_distributed
from .worker import serve_node as serve_node

__all__ = ["COORDINATOR", "run_distributed", "serve_node"]
