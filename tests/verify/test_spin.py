"""The LTL checker against SPIN: on the benchmark families of ``bench/bench_explore.py``
(their Promela twins with labels, ``bench/_promela_ltl.py``), a set of LTL properties
checked by both gives the same verdicts.

SPIN comes from Debian's ``spin`` (installed here through ``tools/system_deps.py`` when
missing, as the benchmark does); without it, or without ``gcc``, the test is skipped.
Properties with ``next`` inside (and so time bounds) are not here: SPIN's LTL as Debian
builds it has no X; the brute-force evaluator checks those.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import campaign_count
from robotschemas.verify import Property, verify

ROOT = Path(__file__).resolve().parents[2]

# (family, N, property, expected verdict): the expected verdicts were derived by hand
# (docs/properties.md) and both tools must give them
CASES = [
    ("pipeline", 2, "always (x0?1 -> eventually x2!1)", True),  # FIFO, bounded capacity
    ("loops", 2, "always (a0?1 -> eventually b0!1)", False),  # no fairness: loop 1 runs
    ("alarm", 2, "always (button?_ -> eventually not any)", True),
    ("alarm", 2, "always (button?_ -> always not ring0!_)", False),  # a ring left unread
    ("pipeline", 2, "always (x0?1 -> (not x2!0) unless x2!1)", False),  # a 0 ahead
    ("loops", 1, "always (a0?1 -> eventually b0!1)", True),
    ("pipeline", 1, "eventually always tau", False),
    ("loops", 2, "always any", True),
    ("alarm", 1, "any unless button?_", True),
    ("alarm", 1, "eventually button?_", False),  # the operator may never press
    ("loops", 2, "precedence(a0?_, b0!_)", True),
    ("alarm", 2, "absence(ring0!_) before tick", True),
    ("pipeline", 2, "never x2!1", False),
    ("loops", 1, "always eventually b0!_", True),
    ("loops", 2, "always eventually b0!_", False),
    ("loops", 2, "response(a0?_, b0!_) after a1?1", False),
]


@pytest.fixture(scope="module")
def spin(tmp_path_factory: pytest.TempPathFactory) -> object:
    if shutil.which("spin") is None:
        subprocess.run([sys.executable, str(ROOT / "tools" / "system_deps.py"), "spin:spin"],
                       check=False, capture_output=True, timeout=600)
    if shutil.which("spin") is None:
        pytest.skip("SPIN (Debian package spin) is not installed and could not be")
    if shutil.which("gcc") is None:
        pytest.skip("gcc is missing: SPIN's pan.c cannot be compiled")
    sys.path.insert(0, str(ROOT))
    import bench._promela_ltl as module

    return module


@pytest.mark.slow
@pytest.mark.parametrize(("family", "n", "formula", "expected"),
                         CASES[:campaign_count(3)])
def test_same_verdicts_as_spin(spin: object, tmp_path: Path, family: str, n: int,
                               formula: str, expected: bool) -> None:
    from bench.bench_explore import FAMILIES

    text, term = FAMILIES[family].rs(n)
    text += f"Plan = {term}\n"
    (ours,) = verify(text, "Plan", [Property(formula, "Plan", formula)],
                     timed=FAMILIES[family].timed).verdicts
    model = spin.MODELS[family](n)  # type: ignore[attr-defined]
    theirs = spin.check_with_spin(model, formula, tmp_path)  # type: ignore[attr-defined]
    assert ours.holds is expected, (family, n, formula)
    assert bool(theirs["holds"]) is expected, (family, n, formula, theirs)


def test_formulas_go_to_spin_through_our_normal_form(spin: object) -> None:
    codes = {"tau": 2, "tick": 3, "a?0": 4, "a?1": 5}
    text = spin.spin_formula("always (a?_ -> eventually tau)", codes)  # type: ignore
    assert text == ("((last == 0) U ((last != 0) && (false V ((true U (last == 2)) || "
                    "!(last == 4 || last == 5)))))")
    with pytest.raises(ValueError, match="no X"):
        spin.spin_formula("next tau", codes)  # type: ignore[attr-defined]
