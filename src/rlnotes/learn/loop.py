"""The lecture's "simple RL loop" on the gymnasium API (``step`` returns 5 values).

:func:`rollout` is the one place that steps an environment; :func:`run_episodes`
(agents) and the prediction methods (:mod:`rlnotes.learn.mc`, :mod:`rlnotes.learn.td`)
use it.

Nothing runs forever: ``run_episodes`` and the prediction methods cut every episode
at ``max_steps`` (default :data:`MAX_STEPS`, 10 000 steps) and, when that default
cut an episode, say so with an :class:`EpisodeLimitWarning`: an environment that
never terminates (or a greedy agent walking into a wall for ever) then ends with a
message instead of hanging.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Iterator
from typing import NamedTuple

from .. import _checks

#: Default step limit per episode of ``run_episodes``, ``mc_prediction`` and
#: ``td0_prediction``.
MAX_STEPS = 10_000


class EpisodeLimitWarning(UserWarning):
    """Episodes were cut at the default ``max_steps`` before they terminated."""


def check_max_steps(max_steps) -> int | None:
    """``max_steps`` as an int >= 1, or ``None`` (no limit: the caller's choice)."""
    if max_steps is None:
        return None
    return _checks.positive_int("max_steps", max_steps)


def warn_truncated(
    where: str, cut: int, episodes: int, max_steps: int | None, stacklevel: int = 3
):
    """Warn if the default limit cut ``cut`` of ``episodes`` episodes; the warning
    points ``stacklevel`` frames up (3: the caller of the function calling this)."""
    if cut and max_steps == MAX_STEPS:
        warnings.warn(
            f"{where}: {cut} of {episodes} episodes did not terminate within "
            f"max_steps={max_steps} steps and were truncated. Does the environment "
            "reach a terminal state under this policy? Pass max_steps=... to change "
            "the limit (None: no limit).",
            EpisodeLimitWarning,
            stacklevel=stacklevel,
        )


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


def _progress_bar(episodes: int):
    from tqdm.auto import tqdm  # deferred: only when a bar is asked for

    return tqdm(total=episodes, unit="episode", desc="episodes")


def run_episodes(
    agent,
    env,
    episodes: int,
    max_steps: int | None = MAX_STEPS,
    seed: int | None = None,
    learn: bool = True,
    progress: bool = False,
):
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
    episodes
        Number of episodes.
    max_steps
        Step limit per episode (truncation), default :data:`MAX_STEPS`; an
        :class:`EpisodeLimitWarning` says when the default cut an episode.
        ``None``: no limit (an episode that never terminates then never returns).
    seed
        ``env.reset(seed=seed)`` on the first episode only; the environment's
        generator then continues. The agent has its own generator.
    learn
        ``False`` evaluates the agent: ``learn`` and ``end_episode`` are not called.
    progress
        Show a progress bar (``tqdm.auto``) over the episodes; off by default, so
        that notebook outputs stay deterministic.

    Returns
    -------
    pandas.DataFrame
        One row per episode: ``episode``, ``steps``, ``return`` (undiscounted sum of
        rewards), ``terminated``, ``truncated``.

    Examples
    --------
    Q-learning on the cliff (S&B Example 6.6), then its greedy path:

    >>> import gymnasium as gym
    >>> import rlnotes as rl
    >>> env = gym.make("CliffWalking-v1")
    >>> agent = rl.agents.QLearningAgent(0.5, 1.0, n_actions=4, epsilon=0.1, seed=0)
    >>> runs = run_episodes(agent, env, episodes=500, seed=0)
    >>> list(runs.columns)
    ['episode', 'steps', 'return', 'terminated', 'truncated']
    >>> agent.epsilon = 0.0  # greedy: 13 steps along the edge of the cliff
    >>> run_episodes(agent, env, 1, seed=1, learn=False)[["steps", "return"]].values
    array([[ 13., -13.]])
    """
    import pandas as pd  # deferred: ``import rlnotes`` stays fast

    episodes = _checks.nonnegative_int("episodes", episodes)
    max_steps = check_max_steps(max_steps)
    if not callable(getattr(agent, "predict", None)) or not callable(
        getattr(agent, "learn", None)
    ):
        raise TypeError(f"agent must have predict(s) and learn(...), got {agent!r}")
    if not callable(getattr(env, "reset", None)) or not callable(
        getattr(env, "step", None)
    ):
        raise TypeError(
            f"env must be a gymnasium environment with reset() and step(), got {env!r}"
        )
    end_episode = getattr(agent, "end_episode", None)
    update = agent.learn if learn else None
    bar = _progress_bar(episodes) if progress else None
    rows, cut = [], 0
    for i in range(episodes):
        steps, G = 0, 0.0
        # the last step's flags are read after the loop
        for s, a, r, s1, terminated, truncated in rollout(  # noqa: B007
            env, agent.predict, seed=seed if i == 0 else None, max_steps=max_steps
        ):
            if update is not None:
                update(s, a, r, s1, terminated)
            steps += 1
            G += r
        if truncated and update is not None and end_episode is not None:
            end_episode()
        cut += truncated and steps == max_steps
        rows.append((i, steps, G, terminated, truncated))
        if bar is not None:
            bar.update(1)
    if bar is not None:
        bar.close()
    warn_truncated("run_episodes", cut, episodes, max_steps)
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
