"""scripts/badinput.py: every malformed input of its catalogue is refused with a
message naming the problem (issue 10), except the known gaps listed here."""

import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

#: Cases still taken silently, left to the module's owner. Empty since rlnotes.chains
#: checks every P as a transition matrix (rows summing to 1, real dense or sparse
#: data; the direct tests are in test_mutants_chains.py). A fixed gap is removed from
#: this set; a new failure may not be added without a reason.
KNOWN_GAPS: set[str] = set()


@pytest.fixture(scope="module")
def badinput():
    spec = importlib.util.spec_from_file_location(
        "badinput", ROOT / "scripts" / "badinput.py"
    )
    module = importlib.util.module_from_spec(spec)
    sys.modules["badinput"] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


@pytest.mark.timeout(600)  # 367 calls; the loaded 2-core box needs more than 120 s
def test_every_malformed_input_is_refused(badinput):
    counts, failures = badinput.run(limit=30.0)
    unexpected = [
        f"{outcome} [{c.group}] {c.name}: {detail}"
        for outcome, c, detail in failures
        if c.name not in KNOWN_GAPS
    ]
    assert not unexpected, "\n".join(unexpected)
    assert counts.get("unavailable", 0) == 0  # every case's function exists
    assert counts["refused"] >= len(badinput.CASES) - len(KNOWN_GAPS)


def test_the_harness_tells_refusals_from_the_rest(badinput):
    """The classifier itself: silent acceptance, a message not naming the argument,
    another exception type and a hang are each not counted as refused."""

    def case(call, *words):
        return badinput.Case("test", "case", call, words)

    def silent():
        return 1

    def vague():
        raise ValueError("something went wrong")

    def named():
        raise TypeError("gamma must be a real number, got str")

    def other():
        raise KeyError("gamma")

    def forever():
        while True:
            pass

    assert badinput.classify(case(silent, "gamma"), 5)[0] == "accepted"
    assert badinput.classify(case(vague, "gamma"), 5)[0] == "unclear"
    assert badinput.classify(case(named, "gamma"), 5)[0] == "refused"
    assert badinput.classify(case(other, "gamma"), 5)[0] == "unclear"
    assert badinput.classify(case(forever, "gamma"), 0.2)[0] == "hung"
    # One-letter names are whole words: "P" is not found in "shape".
    assert badinput.classify(case(lambda: named(), "P"), 5)[0] == "unclear"
    assert badinput._names("P row 0 sums to 2", "P")
    assert not badinput._names("R must have shape (2,)", "P")
    assert badinput._names("policy row 0", "polic*")
    assert not badinput._names("policy row 0", "polic")


def test_the_guard_puts_an_outer_alarm_back(badinput):
    """pytest-timeout's SIGALRM guard survives the harness's own per-case guard."""
    import signal

    def outer(signum, frame):
        raise AssertionError("outer alarm")

    previous = signal.signal(signal.SIGALRM, outer)
    signal.setitimer(signal.ITIMER_REAL, 100.0)
    try:
        badinput.classify(badinput.Case("test", "case", lambda: 1, ("x",)), 5)
        left, _ = signal.getitimer(signal.ITIMER_REAL)
        assert 90.0 < left <= 100.0
        assert signal.getsignal(signal.SIGALRM) is outer
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
