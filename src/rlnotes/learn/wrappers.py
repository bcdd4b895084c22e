"""Wrappers around environments and agents for the book's experiments.

:class:`RewardNoise` makes the rewards of an environment random, e.g. the
N(-0.1, 1) rewards of Sutton & Barto's Example 6.7 on top of the expected reward
``R[s, a]`` an :class:`rlnotes.envs.MDPEnv` pays. :class:`AllowedActions` restricts
a tabular agent's epsilon-greedy choice to the actions a state allows (the MDP's
``allowed`` mask), since the agents of :mod:`rlnotes.learn.agents` choose among all
``n_actions`` everywhere.
"""

from __future__ import annotations

from numbers import Real

import gymnasium
import numpy as np

from .. import _checks
from .agents import state_key

__all__ = ["AllowedActions", "RewardNoise"]


class RewardNoise(gymnasium.Wrapper):
    """Add zero-mean Gaussian noise to every reward: ``r + std * N(0, 1)``.

    Parameters
    ----------
    env
        A gymnasium environment.
    std
        A number (the same noise everywhere), or an (S, A) array ``std[s, a]`` for
        an environment with Discrete observations and actions: the noise of the
        reward of taking ``a`` in ``s`` (S&B Example 6.7: 1 in B, 0 elsewhere).
    seed
        Seeds the noise generator. ``reset(seed=k)`` reseeds it from ``k`` too, so
        a seeded first reset fixes the whole stream (as for ``env.np_random``).
    """

    def __init__(self, env, std, seed: int | None = None):
        super().__init__(env)
        if np.ndim(std) == 0:
            self.std = float(_checks.real_array("std", std, ()))
            if self.std < 0:
                raise ValueError(f"std must be >= 0, got {self.std}")
        else:
            try:
                shape = (int(env.observation_space.n), int(env.action_space.n))
            except AttributeError:
                raise TypeError(
                    "a per-(s, a) std needs Discrete observation and action spaces"
                ) from None
            self.std = _checks.real_array("std", std, shape)
            if np.any(self.std < 0):
                raise ValueError("std must be >= 0 everywhere")
        self.noise_rng = np.random.default_rng(seed)
        self._s = None

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self.noise_rng = np.random.default_rng([seed, 6_7])
        obs, info = self.env.reset(seed=seed, options=options)
        self._s = obs
        return obs, info

    def step(self, action):
        if self._s is None:
            raise RuntimeError("call reset() before step()")
        std = self.std if isinstance(self.std, float) else self.std[self._s, action]
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._s = obs
        if std > 0:
            reward = float(reward) + std * self.noise_rng.standard_normal()
        return obs, reward, terminated, truncated, info


class AllowedActions:
    """A tabular agent that acts epsilon-greedily among the allowed actions only.

    ``predict(s)`` draws, with probability ``agent.epsilon``, an action uniformly
    from ``allowed[s]``, and otherwise the greedy one among them (ties at random),
    from ``agent.Q`` with ``agent.rng``; ``learn`` and ``end_episode`` are the
    agent's own. For off-policy agents (Q-learning, Double Q-learning), whose
    ``predict`` is epsilon-greedy in ``Q``; their targets ``max_a Q(s', a)`` must
    only meet states where every action is allowed (true in Example 6.7).

    Parameters
    ----------
    agent
        A :class:`rlnotes.learn.agents.TabularAgent` (``Q``, ``epsilon``, ``rng``).
    allowed
        Boolean (S, A) array, ``mdp.allowed``; states are the indices 0 .. S-1.
    """

    def __init__(self, agent, allowed):
        for name in ("Q", "epsilon", "rng", "learn"):
            if not hasattr(agent, name):
                raise TypeError(f"agent must be a TabularAgent; it has no {name!r}")
        allowed = np.array(allowed)
        if allowed.dtype != bool or allowed.ndim != 2:
            raise TypeError("allowed must be a 2-D boolean array (S, A)")
        if allowed.shape[1] != agent.n_actions:
            raise ValueError(
                f"allowed has {allowed.shape[1]} actions, the agent {agent.n_actions}"
            )
        if not allowed.any(axis=1).all():
            raise ValueError("every state must allow at least one action")
        self.agent = agent
        self.allowed = allowed

    def predict(self, s) -> int:
        s = state_key(s)
        actions = np.flatnonzero(self.allowed[s])
        rng = self.agent.rng
        epsilon = self.agent.epsilon
        if isinstance(epsilon, Real) and rng.random() < epsilon:
            return int(rng.choice(actions))
        q = self.agent.Q.peek(s)[actions]
        best = actions[q == q.max()]
        return int(best[0]) if len(best) == 1 else int(rng.choice(best))

    def learn(self, s, a, r, s1, t) -> None:
        self.agent.learn(s, a, r, s1, t)

    def end_episode(self) -> None:
        self.agent.end_episode()
