"""Small tools the chapters use, tested here instead of written in the notebooks.

- :class:`RandomAgent`: the template's ``predict`` / ``learn`` API, acting at random.
- :class:`Discretizer`: a continuous observation (CartPole's four numbers) as a tuple
  of bin indices, so that tabular agents can use it.
- :func:`sample_episodes` and :func:`mc_estimates`: episodes of a policy and the
  empirical means ``V(s)`` and ``Q(s, a)`` of the returns that follow.
- :func:`greedy_episode` and :func:`greedy_path`: the transitions and the states of
  one episode acting greedily in an agent's ``Q`` (or with a given policy).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from .. import _checks
from . import mc
from ._episodes import OneRun
from .loop import Transition, rollout

__all__ = [
    "Discretizer",
    "RandomAgent",
    "greedy_episode",
    "greedy_path",
    "mc_estimates",
    "sample_episodes",
]


class RandomAgent:
    """The template's agent API (``predict(s)``, ``learn(s, a, r, s1, t)``), acting
    uniformly at random over ``n_actions`` with its own seeded generator."""

    def __init__(self, n_actions: int, seed: int | None = None):
        self.n_actions = _checks.positive_int("n_actions", n_actions)
        self.rng = np.random.default_rng(seed)

    def predict(self, s) -> int:
        return int(self.rng.integers(self.n_actions))

    def learn(self, s, a, r, s1, t) -> None:
        """A random agent learns nothing."""

    def end_episode(self) -> None:
        """Nothing to forget."""


class Discretizer:
    """Bins for each dimension of a continuous observation.

    Dimension ``i`` is cut into ``bins`` equal intervals over
    ``[-limits[i], limits[i]]``; values outside fall into the first or last bin.
    ``discretizer(obs)`` returns the tuple of bin indices (``0 .. bins - 1``).
    :meth:`cartpole` uses the book's limits for CartPole: cart position 2.4,
    velocity 3.0, pole angle the termination angle (12 degrees), angular velocity
    3.5.
    """

    def __init__(self, limits: Sequence[float], bins: int = 10):
        limits = _checks.real_array("limits", limits)
        if limits.ndim != 1 or limits.size == 0 or np.any(limits <= 0):
            raise ValueError(f"limits must be positive numbers, got {limits.tolist()}")
        self.bins = _checks.positive_int("bins", bins)
        self.limits = limits
        self.edges = [np.linspace(-x, x, self.bins + 1)[1:-1] for x in limits]

    @classmethod
    def cartpole(cls, bins: int = 10) -> Discretizer:
        """The limits of the book's CartPole table (chapter 0)."""
        return cls([2.4, 3.0, 12 * 2 * np.pi / 360, 3.5], bins)

    @property
    def n_states(self) -> int:
        """The number of cells, ``bins ** dimensions``."""
        return self.bins ** len(self.edges)

    def __call__(self, obs) -> tuple[int, ...]:
        obs = np.asarray(obs, dtype=float)
        if obs.shape != (len(self.edges),):
            raise ValueError(
                f"expected an observation of {len(self.edges)} numbers, got shape "
                f"{obs.shape}"
            )
        return tuple(
            int(np.digitize(x, e)) for x, e in zip(obs, self.edges, strict=True)
        )


def sample_episodes(
    env, policy: Callable, n: int, seed: int | None = None, max_steps=None
) -> list[list[Transition]]:
    """``n`` episodes of ``env`` acting with ``a = policy(s, rng)``.

    ``rng = numpy.random.default_rng(seed)``; ``env.reset(seed=seed)`` on the first
    episode only. Each episode is the list of :class:`rlnotes.learn.loop.Transition`, as
    the prediction functions see it (:class:`rlnotes.learn._episodes.OneRun`).
    """
    if not callable(policy):
        raise TypeError("policy must be a callable policy(s, rng) -> action")
    n = _checks.nonnegative_int("n", n)
    rng = np.random.default_rng(seed)
    run = OneRun(env, lambda s: policy(s, rng), seed, max_steps)
    return [list(run.steps(i == 0)) for i in range(n)]


def mc_estimates(
    env,
    policy: Callable,
    episodes: int,
    *,
    gamma: float,
    first_visit: bool = True,
    seed: int | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Monte Carlo estimates ``V(s)`` and ``Q(s, a)``: mean returns after visits.

    The lecture's empirical means ``sum 1[S_t = s] G_t / sum 1[S_t = s]`` (and the
    same for ``(s, a)``), first-visit by default or every-visit, from the returns
    of :func:`rlnotes.learn.mc.visit_returns`. Episodes from :func:`sample_episodes`;
    Discrete spaces; truncated episodes have no returns and are skipped; unvisited
    entries are 0. Arguments as in :func:`rlnotes.learn.mc.mc_prediction`.

    Examples
    --------
    >>> import gymnasium as gym
    >>> walk = gym.make("rlnotes/RandomWalk-v0")
    >>> coin = lambda s, rng: int(rng.integers(2))
    >>> V, Q = mc_estimates(walk, coin, 1000, gamma=1.0, seed=0)
    >>> V.round(2)  # true values 1/6 .. 5/6
    array([0.  , 0.18, 0.34, 0.5 , 0.69, 0.83, 0.  ])
    >>> Q[3].round(2)  # from C: left to B (1/3) or right to D (2/3)
    array([0.34, 0.69])
    """
    gamma = _checks.gamma_value(gamma)
    n_s, n_a = int(env.observation_space.n), int(env.action_space.n)
    steps = sample_episodes(env, policy, episodes, seed)
    T = max((len(x) for x in steps), default=0)
    keys = np.zeros((2, T, len(steps)), dtype=int)  # s, and s * n_a + a
    rewards, ok = np.zeros((T, len(steps))), np.zeros((T, len(steps)), dtype=bool)
    for j, episode in enumerate(steps):
        t = len(episode)
        keys[0, :t, j] = [int(x.s) for x in episode]
        keys[1, :t, j] = [int(x.s) * n_a + int(x.a) for x in episode]
        rewards[:t, j] = [x.r for x in episode]
        ok[:t, j] = episode[-1].terminated
    means = []
    for k, size in ((keys[0], n_s), (keys[1], n_s * n_a)):
        _, key, G, _ = mc.visit_returns(k, rewards, ok, gamma, first_visit)
        total = np.bincount(key, G, minlength=size)
        means.append(total / np.maximum(np.bincount(key, minlength=size), 1))
    return means[0], means[1].reshape(n_s, n_a)


def greedy_episode(
    env, agent, max_steps: int = 100, seed: int | None = None
) -> list[Transition]:
    """One episode from ``env.reset(seed=seed)`` acting greedily: its transitions.

    ``agent`` is an object with a ``Q`` table (it acts by ``argmax_a Q(s, a)``, ties
    to the lowest index, with no exploration and no learning, so the agent is left
    unchanged) or a callable ``act(s)``, e.g. the greedy action of a DP policy. The
    episode ends when it terminates or after ``max_steps`` steps (truncated).
    """
    if callable(agent) and not hasattr(agent, "Q"):
        act = agent
    elif hasattr(agent, "Q"):

        def act(s):
            return int(np.argmax(agent.Q.peek(s)))

    else:
        raise TypeError(
            f"agent must have a Q table or be a callable act(s), got {agent!r}"
        )
    return list(rollout(env, act, seed=seed, max_steps=max_steps))


def greedy_path(env, agent, max_steps: int = 100, seed: int | None = None) -> list:
    """The states visited in :func:`greedy_episode` (same arguments).

    The list ends with the state the episode ended in (or the state reached after
    ``max_steps`` steps), so it has one more entry than steps.
    """
    steps = greedy_episode(env, agent, max_steps, seed)
    return [step.s for step in steps] + [steps[-1].s1]
