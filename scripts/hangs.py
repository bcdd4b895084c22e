"""The hangs of issue 10, each run under a wall-clock guard: how does each one end now?

Before the hardening, each case below never returned (or ran 10^6 sweeps): the
episode loops had ``max_steps=None`` as their default, the registered environments
had no time limit, and ``value_iteration`` found out only after a million sweeps
that gamma = 1 does not converge on a model without an absorbing state. This script
runs each case in a child process with a time limit (``--limit``, default 60 s) and
prints what happened (return value, warning or error message) and how long it took.

A case "ends" when it returns or raises a clear error before the guard fires; a
guard that fires is printed as ``HANG`` and makes the exit status 1.

Usage::

    python scripts/hangs.py [--limit 60]
"""

# ruff: noqa: E501  (the table of cases, one per line)
from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import sys
import textwrap
import time
import warnings


def _loop_mdp():
    """One state, one action, reward 1, no terminal state: an episode never ends."""
    from rlnotes import MDP

    return MDP([[[1.0]]], [[1.0]], gamma=1.0)


def _loop_env():
    from rlnotes.envs import MDPEnv

    return MDPEnv(_loop_mdp())


class _Stubborn:
    """An agent that always takes action 0 ("up": in the windy gridworld, against
    the top edge for ever, never reaching the goal) and learns nothing."""

    def predict(self, s):
        return 0

    def learn(self, s, a, r, s1, t):
        pass


def _q_agent():
    from rlnotes.agents import QLearningAgent

    return QLearningAgent(0.5, 1.0, n_actions=1, epsilon=0.0, seed=0)


def case_run_episodes():
    from rlnotes import run_episodes

    # Former call: max_steps was None by default.
    df = run_episodes(_q_agent(), _loop_env(), episodes=2, seed=0)
    return f"returned: steps per episode {df['steps'].tolist()}, truncated " + str(
        df["truncated"].tolist()
    )


def case_mc_prediction():
    from rlnotes import mc

    V = mc.mc_prediction(_loop_env(), [[1.0]], episodes=2, gamma=1.0, seed=0)
    return f"returned: V = {V.tolist()} (truncated episodes have no return)"


def case_td0_prediction():
    from rlnotes import td

    V = td.td0_prediction(
        _loop_env(), [[1.0]], episodes=2, alpha=0.1, gamma=0.5, seed=0
    )
    return f"returned: V = {[round(v, 6) for v in V.tolist()]}"


def case_gym_make_none():
    """A registered id (an MDPEnv) from gymnasium.make, run with max_steps=None:
    before, this id had no time limit."""
    import gymnasium

    from rlnotes import run_episodes

    env = gymnasium.make("rlnotes/WindyGridworld-v0")
    df = run_episodes(_Stubborn(), env, episodes=2, max_steps=None, seed=0)
    return (
        f"returned: gymnasium TimeLimit max_episode_steps={env.spec.max_episode_steps}; "
        f"steps {df['steps'].tolist()}, truncated {df['truncated'].tolist()}"
    )


def case_gym_make_ids():
    """Every registered id has a step limit."""
    import gymnasium

    from rlnotes.envs import ENV_IDS

    limits = {i: gymnasium.make(i).spec.max_episode_steps for i in ENV_IDS}
    missing = [i for i, n in limits.items() if n is None]
    if missing:
        raise AssertionError(f"ids without a time limit: {missing}")
    return "returned: " + ", ".join(f"{i} {n}" for i, n in limits.items())


def case_value_iteration():
    from rlnotes import dp

    dp.value_iteration(_loop_mdp())
    return "returned (no error)"


def case_value_iteration_big():
    """The same with 200 states in a cycle (the issue: much longer for bigger models)."""
    import numpy as np

    from rlnotes import MDP, dp

    S = 200
    P = np.zeros((S, 1, S))
    P[np.arange(S), 0, (np.arange(S) + 1) % S] = 1.0
    dp.value_iteration(MDP(P, np.ones((S, 1)), gamma=1.0))
    return "returned (no error)"


def case_explicit_none():
    """Explicit max_steps=None on a bare never-terminating MDPEnv: the caller's
    documented choice of no limit; still runs for ever, so the guard must stop it."""
    from rlnotes import run_episodes

    run_episodes(_q_agent(), _loop_env(), episodes=1, max_steps=None, seed=0)
    return "returned"


CASES = [
    ("run_episodes, never-terminating MDPEnv, default max_steps", case_run_episodes),
    ("mc.mc_prediction, never-terminating MDPEnv, default max_steps", case_mc_prediction),
    ("td.td0_prediction, never-terminating MDPEnv, default max_steps", case_td0_prediction),
    ("run_episodes(max_steps=None), gymnasium.make('rlnotes/WindyGridworld-v0')", case_gym_make_none),
    ("gymnasium.make: max_episode_steps of every registered id", case_gym_make_ids),
    ("dp.value_iteration, gamma=1, 1 state, no absorbing state", case_value_iteration),
    ("dp.value_iteration, gamma=1, 200-state cycle, no absorbing state", case_value_iteration_big),
    ("run_episodes(max_steps=None) on a bare never-terminating MDPEnv (no limit asked)", case_explicit_none),
]  # fmt: skip

#: Cases expected to run until the guard stops them (documented, not a bug).
EXPECTED_HANG = {"case_explicit_none"}


def _child(fn, queue):
    os.environ.setdefault("PYTHONHASHSEED", "0")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            outcome = fn()
        except Exception as err:  # noqa: BLE001  (reported, not hidden)
            outcome = f"raised {type(err).__name__}: {err}"
    notes = [f"{w.category.__name__}: {w.message}" for w in caught]
    queue.put((outcome, notes))


def run(fn, limit: float) -> tuple[str, list[str], float, bool]:
    """Run ``fn`` in a forked child; (outcome, warnings, seconds, hung)."""
    ctx = mp.get_context("fork")
    queue = ctx.Queue()
    proc = ctx.Process(target=_child, args=(fn, queue))
    t0 = time.monotonic()
    proc.start()
    proc.join(limit)
    seconds = time.monotonic() - t0
    if proc.is_alive():
        proc.kill()
        proc.join()
        return f"HANG: still running after {limit:g} s, killed", [], seconds, True
    outcome, notes = queue.get()
    return outcome, notes, seconds, False


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--limit", type=float, default=60.0, help="guard, seconds")
    args = parser.parse_args(argv)
    import gymnasium  # noqa: F401  (warm the parent so children start fast)

    import rlnotes  # noqa: F401

    unexpected = 0
    for title, fn in CASES:
        expected = fn.__name__ in EXPECTED_HANG
        # A documented endless run needs only a short guard to show it.
        limit = min(args.limit, 10.0) if expected else args.limit
        outcome, notes, seconds, hung = run(fn, limit)
        unexpected += hung != expected
        print(f"* {title}")
        print(f"  {seconds:.2f} s  {outcome}")
        for note in notes:
            print(textwrap.indent(textwrap.fill(note, 86), "    "))
        if expected:
            verdict = "as documented" if hung else "UNEXPECTED: it returned"
            print(f"  ({verdict}: max_steps=None means no limit)")
    load = os.getloadavg()
    print(f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    print("every former hang ends" if not unexpected else f"{unexpected} unexpected")
    return 1 if unexpected else 0


if __name__ == "__main__":
    sys.exit(main())
