"""``rs node`` (a worker node of a distributed run) and the distributed options of
``rs run`` (``--place``, ``--listen``, ``--connect``, ``--wait-nodes``,
``--zenoh-config``, ``--peer-timeout``, ``--ros2``, ``--ros2-domain``); see
``docs/distributed.md``.
"""

from __future__ import annotations

import argparse
from typing import Any

from .common import CommandError, non_negative, positive

__all__ = ["add_run_options", "is_distributed", "register", "run_options"]


def register(sub: Any) -> None:
    p = sub.add_parser("node", help="be a worker node of distributed runs (over Zenoh)",
                       description="Wait for a coordinator (rs run --place ... --listen or "
                       "--connect) reached through ENDPOINT, run the instances it places "
                       "on NODE, and exit when its run is over.")
    p.add_argument("node", help="the node's name (as --place NAME=NODE names it)")
    p.add_argument("--connect", action="append", default=[], metavar="ENDPOINT",
                   help="a Zenoh endpoint of the coordinator, e.g. tcp/127.0.0.1:7447 "
                   "(repeatable)")
    p.add_argument("--listen", action="append", default=[], metavar="ENDPOINT",
                   help="where the other nodes can reach this one (default: "
                   "tcp/127.0.0.1 on any free port)")
    p.add_argument("--schemas", action="append", default=[], metavar="MODULE.py",
                   help="this node's copy of the schemas (default: the coordinator's "
                   "files); they must be the same as the coordinator's")
    p.add_argument("--program", metavar="FILE",
                   help="refuse to join unless the coordinator runs this program text")
    p.add_argument("--zenoh-config", metavar="FILE", help="a Zenoh configuration (JSON5)")
    p.add_argument("--wait-nodes", type=positive, default=30.0, metavar="SECONDS",
                   help="how long to wait for a coordinator's hello (default 30)")
    p.add_argument("--serve", action="store_true",
                   help="serve run after run, until a coordinator says bye")
    p.set_defaults(handler=cmd_node)


def cmd_node(args: argparse.Namespace) -> int:
    from ..distributed.placement import COORDINATOR, node_name
    from ..distributed.worker import serve_node

    name = node_name(args.node)
    if name == COORDINATOR:
        raise CommandError(f"rs: error: '{COORDINATOR}' is the coordinator's name; give the "
                           "node another one")
    if not args.connect and not args.listen:
        raise CommandError("rs: error: give --connect ENDPOINT (the coordinator's) or "
                           "--listen ENDPOINT")
    return serve_node(name, connect=args.connect, listen=args.listen, schemas=args.schemas,
                      program=args.program, config_file=args.zenoh_config,
                      wait=args.wait_nodes, serve=args.serve)


def add_run_options(p: Any) -> None:
    """The distributed options of ``rs run``."""
    g = p.add_argument_group("distributed runs (docs/distributed.md)")
    g.add_argument("--place", action="append", default=[], metavar="NAME=NODE",
                   help="run every instance of definition or label NAME on node NODE "
                   "(repeatable); the nodes are started here unless --listen/--connect")
    g.add_argument("--listen", action="append", default=[], metavar="ENDPOINT",
                   help="wait for nodes started elsewhere (rs node NODE --connect "
                   "ENDPOINT) on this Zenoh endpoint, e.g. tcp/127.0.0.1:7447")
    g.add_argument("--connect", action="append", default=[], metavar="ENDPOINT",
                   help="reach the nodes (or a Zenoh router) through this endpoint")
    g.add_argument("--wait-nodes", type=positive, default=30.0, metavar="SECONDS",
                   help="how long to wait for the nodes to join (default 30)")
    g.add_argument("--zenoh-config", metavar="FILE", help="a Zenoh configuration (JSON5)")
    g.add_argument("--peer-timeout", type=positive, default=30.0, metavar="SECONDS",
                   help="a node that does not answer within this long is lost "
                   "(default 30)")
    g.add_argument("--ros2", action="append", default=[], metavar="PORT=/topic:pkg/msg/T",
                   help="bind a top-level port to a ROS 2 topic (rmw_zenoh's format), "
                   "e.g. cmd=/cmd_vel:geometry_msgs/msg/Twist.linear.x (repeatable)")
    g.add_argument("--ros2-domain", type=non_negative, metavar="N",
                   help="the ROS 2 domain (default: ROS_DOMAIN_ID, or 0)")


def is_distributed(args: argparse.Namespace, source: str) -> bool:
    """Whether ``rs run`` runs over Zenoh (placement, endpoints, ROS 2 topics, or the
    program's deployment lines)."""
    return bool(args.place or args.listen or args.connect or args.ros2
                or any(line.lstrip().startswith("//!") for line in source.splitlines()))


def run_options(args: argparse.Namespace) -> dict[str, Any]:
    """The keyword arguments of ``run_distributed`` that ``rs run``'s options give."""
    from ..distributed.placement import parse_place

    return {"place": dict(parse_place(p) for p in args.place), "listen": args.listen,
            "connect": args.connect, "wait_nodes": args.wait_nodes,
            "config_file": args.zenoh_config, "peer_timeout": args.peer_timeout,
            "ros2": args.ros2,
            "ros2_domain": int(args.ros2_domain) if args.ros2_domain is not None else None,
            "schema_paths": args.schemas}
