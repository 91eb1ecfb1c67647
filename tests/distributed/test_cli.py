"""``rs run --place`` with local workers, and ``rs node`` joining a coordinator that
listens: real processes, each bounded in time and stopped whatever happens."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest

from robotschemas.distributed.transport import free_endpoint

from .helpers import ALARM_RS, ALARM_SCHEMAS, RELAY, SCHEMAS
from .procs import alive, started


def test_rs_run_place_starts_and_stops_its_workers(tmp_path: Path) -> None:
    trace, svg = tmp_path / "alarm.json", tmp_path / "alarm.svg"
    with started("run", str(ALARM_RS), "Alarm", "--schemas", ALARM_SCHEMAS, "--input",
                 "press=1@30", "--place", "Ring=bell", "--trace", str(trace),
                 "--timeline", str(svg)) as p:
        out, err = p.communicate(timeout=90)
    assert p.returncode == 0, err
    assert "Alarm: ok at t=30" in out
    data = json.loads(trace.read_text())
    nodes = {n["name"]: n["pid"] for n in data["nodes"]}
    assert set(nodes) == {"main", "bell"}
    assert data["placement"] == {"bell": ["Ring"]}
    assert {e["node"] for e in data["events"] if e["kind"] == "note"} == {"bell"}
    deadline = time.monotonic() + 10
    while alive(nodes["bell"]) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not alive(nodes["bell"])  # rs run stopped its worker
    assert svg.read_text().startswith("<?xml")
    with started("conform", str(ALARM_RS), "Alarm", str(trace)) as c:
        out, err = c.communicate(timeout=60)
    assert c.returncode == 0, out + err
    assert "conforms" in out


def test_rs_node_joins_a_coordinator_that_listens(tmp_path: Path) -> None:
    prog = tmp_path / "relay.rs"
    prog.write_text(RELAY, encoding="utf-8")
    ep = free_endpoint()
    with started("run", str(prog), "Pipe", "--schemas", SCHEMAS, "--place", "Relay=far",
                 "--listen", ep, "--wait-nodes", "60", "--json") as coord, \
            started("node", "far", "--connect", ep, "--program", str(prog)) as node:
        out, err = coord.communicate(timeout=90)
        _node_out, node_err = node.communicate(timeout=30)
    assert coord.returncode == 0, err
    assert json.loads(out)["status"] == "ok"
    assert node.returncode == 0, node_err
    assert "node far: joined run" in node_err


def test_a_node_with_another_program_is_refused(tmp_path: Path) -> None:
    prog, other = tmp_path / "relay.rs", tmp_path / "other.rs"
    prog.write_text(RELAY, encoding="utf-8")
    other.write_text(RELAY + "Spare = NULL\n", encoding="utf-8")
    ep = free_endpoint()
    with started("run", str(prog), "Pipe", "--schemas", SCHEMAS, "--place", "Relay=far",
                 "--listen", ep, "--wait-nodes", "60") as coord, \
            started("node", "far", "--connect", ep, "--program", str(other)) as node:
        _out, err = coord.communicate(timeout=90)
        _node_out, node_err = node.communicate(timeout=30)
    assert coord.returncode == 2
    assert "node far was refused" in err and "is not the coordinator's" in err, err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert node.returncode == 2
    assert "rs: error: node far refused" in node_err


def test_a_node_with_other_schemas_is_refused(tmp_path: Path) -> None:
    prog = tmp_path / "relay.rs"
    prog.write_text(RELAY, encoding="utf-8")
    mine = tmp_path / "schemas.py"
    mine.write_text(Path(SCHEMAS).read_text() + "\n# changed\n", encoding="utf-8")
    ep = free_endpoint()
    with started("run", str(prog), "Pipe", "--schemas", SCHEMAS, "--place", "Relay=far",
                 "--listen", ep, "--wait-nodes", "60") as coord, \
            started("node", "far", "--connect", ep, "--schemas", str(mine)) as node:
        _out, err = coord.communicate(timeout=90)
        node.communicate(timeout=30)
    assert coord.returncode == 2
    assert "node far was refused" in err, err


@pytest.mark.parametrize(("args", "message"), [
    (["--place", "Nope=w"], "rs: error: --place Nope=w: 'Nope' is neither a schema nor "
     "an instance label of the program (it has: T)"),
    (["--place", "Nope"], "rs: error: bad placement 'Nope': expected NAME=NODE"),
    (["--place", "T=bad name"], "rs: error: bad node name 'bad name'"),
    (["--ros2", "a=/a:std_msgs/msg/Int32"], "rs: error: binding ports to ROS 2 topics "
     "(--ros2, '//! ros2') is not available in this version"),
])
def test_bad_distributed_options_are_one_line_errors(tmp_path: Path, args: list[str],
                                                     message: str) -> None:
    prog = tmp_path / "p.rs"
    prog.write_text("port a\nT = IN[a]<v>\n", encoding="utf-8")
    with started("run", str(prog), "T", *args) as p:
        _, err = p.communicate(timeout=60)
    assert p.returncode == 2
    assert err.startswith(message) and err.count("\n") == 1, err


def test_a_bad_deployment_line_is_a_source_error(tmp_path: Path) -> None:
    prog = tmp_path / "p.rs"
    prog.write_text("port a\n//! bogus\nT = IN[a]<v>\n", encoding="utf-8")
    with started("run", str(prog), "T") as p:
        _, err = p.communicate(timeout=60)
    assert p.returncode == 2
    assert err.splitlines() == [
        f"{prog}:2:5: error: a deployment line is '//! place NAME = NODE' or '//! ros2 "
        "PORT = /topic : pkg/msg/Type [field]'", "    //! bogus", "        ^~~~~"]


@pytest.mark.parametrize(("args", "message"), [
    (["main", "--connect", "tcp/127.0.0.1:9"], "rs: error: 'main' is the coordinator's"),
    (["w"], "rs: error: give --connect ENDPOINT"),
])
def test_bad_node_options_are_one_line_errors(args: list[str], message: str) -> None:
    with started("node", *args) as p:
        _, err = p.communicate(timeout=60)
    assert p.returncode == 2
    assert err.startswith(message) and err.count("\n") == 1, err
