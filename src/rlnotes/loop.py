"""The lecture's "simple RL loop" on the gymnasium API (``step`` returns 5 values).

:func:`rollout` is the one place that steps an environment; :func:`run_episodes`
(agents) and the prediction methods (:mod:`rlnotes.mc`, :mod:`rlnotes.td`) use it.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator
from typing import NamedTuple

import pandas as pd

from . import _checks


class Transition(NamedTuple):
    """One step ``(s, a, r, s1)`` and how the episode goes on after it."""

    s: object
    a: object
    r: float
    s1: object
    terminated: bool
    truncated: bool


def rollout(
    env, act: Callable, *, seed: int | None = None, max_steps: int | None = None
) -> Iterator[Transition]:
    """Play one episode of ``env`` with ``a = act(s)``, yielding each transition.

    The generator is lazy: the caller can learn from a transition before the next
    action is chosen. ``max_steps`` truncates the episode (like a ``TimeLimit``);
    ``seed`` is passed to ``env.reset``.
    """
    s, _ = env.reset(seed=seed)
    steps = 0
    while True:
        a = act(s)
        s1, r, terminated, truncated, _ = env.step(a)
        steps += 1
        terminated = bool(terminated)
        truncated = bool(truncated) or (max_steps is not None and steps >= max_steps)
        yield Transition(s, a, float(r), s1, terminated, truncated and not terminated)
        if terminated or truncated:
            return
        s = s1


def run_episodes(
    agent,
    env,
    episodes: int,
    max_steps: int | None = None,
    seed: int | None = None,
    learn: bool = True,
    progress: bool = False,
) -> pd.DataFrame:
    """Run ``agent`` for ``episodes`` episodes of ``env`` and record each one.

    Parameters
    ----------
    agent
        Any object with ``predict(s)`` and ``learn(s, a, r, s1, t)`` (the template);
        ``t`` is ``terminated``. After a truncated episode ``agent.end_episode()`` is
        called if the agent has it (a time limit is not a terminal state: the last
        update bootstraps, but pending actions and traces must not carry over).
    env
        A gymnasium environment.
    episodes, max_steps
        Number of episodes; optional step limit per episode (truncation).
    seed
        ``env.reset(seed=seed)`` on the first episode only; the environment's
        generator then continues. The agent has its own generator.
    learn
        ``False`` evaluates the agent: ``learn`` and ``end_episode`` are not called.
    progress
        Print an episode counter on stderr.

    Returns
    -------
    pandas.DataFrame
        One row per episode: ``episode``, ``steps``, ``return`` (undiscounted sum of
        rewards), ``terminated``, ``truncated``.
    """
    episodes = _checks.positive_int("episodes", episodes)
    if max_steps is not None:
        max_steps = _checks.positive_int("max_steps", max_steps, allow_zero=False)
    if not callable(getattr(agent, "predict", None)) or not callable(
        getattr(agent, "learn", None)
    ):
        raise TypeError(f"agent must have predict(s) and learn(...), got {agent!r}")
    end_episode = getattr(agent, "end_episode", None)
    rows = []
    for i in range(episodes):
        steps, G, step = 0, 0.0, None
        for step in rollout(
            env, agent.predict, seed=seed if i == 0 else None, max_steps=max_steps
        ):
            if learn:
                agent.learn(step.s, step.a, step.r, step.s1, step.terminated)
            steps += 1
            G += step.r
        if learn and step.truncated and end_episode is not None:
            end_episode()
        rows.append((i, steps, G, step.terminated, step.truncated))
        if progress and (i + 1 == episodes or (i + 1) % max(1, episodes // 100) == 0):
            print(f"\repisode {i + 1}/{episodes}", end="", file=sys.stderr, flush=True)
    if progress:
        print(file=sys.stderr)
    frame = pd.DataFrame(
        rows, columns=["episode", "steps", "return", "terminated", "truncated"]
    )
    return frame.astype(
        {
            "episode": "int64",
            "steps": "int64",
            "return": "float64",
            "terminated": "bool",
            "truncated": "bool",
        }
    )
