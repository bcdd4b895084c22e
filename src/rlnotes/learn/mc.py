"""Monte Carlo prediction: ``V(s)`` as the average of the returns that follow ``s``.

The lecture's empirical mean ``V(s) = sum_t 1[S_t = s] G_t / sum_t 1[S_t = s]``,
computed incrementally after each episode, or with a constant step ``alpha``
(constant-alpha MC, Sutton & Barto 2018, eq. 6.1).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .. import _checks
from .._sampling import cumulative, draw
from ._episodes import ModelRuns, OneRun
from .loop import MAX_STEPS, check_max_steps, warn_truncated


def _prepare(env, policy, V0, seed) -> tuple[Callable, np.ndarray]:
    """The action function ``act(s)`` and the initial ``V`` for a Discrete ``env``.

    ``policy`` is a callable ``policy(state, rng) -> action`` or an (S, A) array of
    probabilities; ``rng = numpy.random.default_rng(seed)``.
    """
    obs, act_space = env.observation_space, env.action_space
    if not hasattr(obs, "n") or not hasattr(act_space, "n"):
        raise TypeError(
            "prediction needs Discrete observation and action spaces, got "
            f"{obs} and {act_space}"
        )
    n_states, n_actions = int(obs.n), int(act_space.n)
    rng = np.random.default_rng(seed)
    if callable(policy):

        def act(s):
            return policy(s, rng)

    else:
        pi = _checks.real_array("policy", policy, (n_states, n_actions))
        _checks.stochastic_rows("policy", pi, lambda i: f"state {i[0]}")
        rows = cumulative(pi).tolist()  # draw on lists: searchsorted(side="right")

        def act(s):
            return draw(rows[s], rng.random())

    if np.ndim(V0) == 0:
        V = np.full(n_states, float(_checks.real_array("V0", V0)))
    else:
        V = _checks.real_array("V0", V0, (n_states,)).copy()
    return act, V


@dataclass(frozen=True)
class PredictionRun:
    """The checked arguments of a prediction run and where its episodes come from.

    ``source`` is an :class:`rlnotes.learn._episodes.OneRun` (``runs=None``) or a
    :class:`rlnotes.learn._episodes.ModelRuns`; ``V`` the initial (runs, S) estimates.
    """

    episodes: int
    gamma: float
    alpha: float | None
    max_steps: int | None
    source: OneRun | ModelRuns
    V: np.ndarray

    def result(self, H: np.ndarray, history: bool) -> np.ndarray:
        """What the prediction functions return: ``V`` or the history ``H``, with
        the leading runs axis only when ``runs`` was given."""
        out = H if history else self.V
        return out[0] if isinstance(self.source, OneRun) else out


def prediction_run(
    env, policy, episodes, alpha, gamma, seed, V0, max_steps, runs, need_alpha=False
) -> PredictionRun:
    """Check the arguments shared by the prediction functions of :mod:`rlnotes.learn.mc`
    and :mod:`rlnotes.learn.td`, and set up their episodes: the env itself
    (``runs=None``, one run) or ``runs`` runs sampled from its model. ``need_alpha``:
    the method
    has no sample-mean form, so ``alpha=None`` is refused."""
    episodes = _checks.positive_int("episodes", episodes)
    gamma = _checks.gamma_value(gamma)
    if alpha is None and need_alpha:
        raise TypeError("alpha must be a real number in (0, 1], got None")
    if alpha is not None:
        alpha = _checks.unit_interval("alpha", alpha, open_low=True)
    max_steps = check_max_steps(max_steps)
    if runs is None:
        act, V = _prepare(env, policy, V0, seed)
        source, V = OneRun(env, act, seed, max_steps), V[None].copy()
    else:
        source = ModelRuns(env, policy, runs, episodes, seed, max_steps)
        _, V = _prepare(env, policy, V0, seed)
        V = np.tile(V, (source.runs, 1))
    return PredictionRun(episodes, gamma, alpha, max_steps, source, V)


def mc_prediction(
    env,
    policy,
    episodes: int,
    *,
    first_visit: bool = True,
    alpha: float | None = None,
    gamma: float,
    seed: int | None = None,
    V0=0.0,
    max_steps: int | None = MAX_STEPS,
    history: bool = False,
    runs: int | None = None,
) -> np.ndarray:
    """Estimate ``V_pi`` of a Discrete-observation ``env`` from sampled episodes.

    The prediction functions (this one and those of :mod:`rlnotes.learn.td`) share one
    signature: ``(env, policy, episodes, *, <the method's parameter: first_visit,
    n or lam>, alpha, gamma, seed, V0, max_steps, history, runs)``, everything
    after ``episodes`` by keyword.

    Parameters
    ----------
    env
        A gymnasium environment with Discrete observations (states ``0 .. n-1``).
    policy
        A callable ``policy(state, rng) -> action`` or an (S, A) array ``pi[s, a]``.
    episodes
        Number of episodes.
    first_visit
        Average the return after the first visit of ``s`` in each episode only
        (default), or after every visit.
    alpha
        ``None``: sample means (step ``1 / N(s)``); a number: constant-alpha MC.
    gamma
        The discount factor.
    seed
        Seeds the policy's generator and ``env.reset`` of the first episode.
    V0
        Initial estimate, a number or an array of length n.
    max_steps
        Truncate episodes after this many steps (default
        :data:`rlnotes.learn.loop.MAX_STEPS`; ``None``: no limit). A truncated episode
        has no returns and is not used; an
        :class:`~rlnotes.learn.loop.EpisodeLimitWarning`
        says when the default limit cut episodes.
    history
        Return the (episodes, n) array of the estimates after each episode.
    runs
        ``None``: one run, stepping ``env``. A number: that many independent runs at
        once, sampled by numpy from the model of ``env`` (an rlnotes
        :class:`~rlnotes.envs.MDPEnv`, ``policy`` an (S, A) array), all from one
        ``numpy.random.default_rng(seed)``; the same estimator, run for run, on
        other random numbers (:class:`rlnotes.learn._episodes.ModelRuns`).

    Examples
    --------
    The five-state random walk (S&B Example 6.2), true values 1/6 .. 5/6:

    >>> import gymnasium as gym
    >>> import rlnotes as rl
    >>> walk = gym.make("rlnotes/RandomWalk-v0")
    >>> pi = rl.uniform_policy(walk.unwrapped.mdp)
    >>> mc_prediction(walk, pi, 1000, gamma=1.0, seed=0).round(2)
    array([0.  , 0.17, 0.33, 0.51, 0.68, 0.85, 0.  ])

    Returns
    -------
    numpy.ndarray
        ``V`` of length n (or the history; its last row is ``V``). States entered
        at termination get value 0; unvisited states keep ``V0``. With ``runs``,
        one more leading axis: (runs, n) or (runs, episodes, n).
    """
    args = alpha, gamma, seed, V0, max_steps, runs
    run = prediction_run(env, policy, episodes, *args)
    V, source = run.V, run.source
    N = np.zeros(V.shape, dtype=int)
    H = np.empty((V.shape[0], run.episodes, V.shape[1]))
    for i in range(run.episodes):
        states, rewards, ok, last = source.arrays(i == 0)
        _learn_from_returns(
            V, N, states, rewards, ok, last, run.gamma, run.alpha, first_visit
        )
        H[:, i] = V
    warn_truncated("mc_prediction", source.cut, run.episodes * len(V), run.max_steps)
    return run.result(H, history)


def visit_returns(keys, rewards, ok, gamma: float, first_visit: bool = True):
    """The return that follows each visit, in the episodes of many columns at once.

    The Monte Carlo core of the package: :func:`mc_prediction`,
    :func:`rlnotes.learn.helpers.mc_estimates`, :func:`rlnotes.learn.batch.batch_mc` and
    :func:`rlnotes.games.blackjack.mc_prediction` all learn from what it gives.

    ``keys``, ``rewards`` and ``ok`` are (T, columns) arrays, one episode a column:
    ``keys[t, j]`` the integer visited at time ``t`` (a state, or a pair ``s * A +
    a``), ``rewards[t, j]`` the reward ``R_{t+1}`` that follows (0 after the
    episode's end), ``ok`` the steps that have a return (those of terminated
    episodes). ``G_t = R_{t+1} + gamma G_{t+1}``, backwards, as
    :func:`rlnotes.mdp.returns.returns`.

    Returns the flat arrays ``column, key, G, visit``, column by column in time
    order, of the steps with a return; ``visit`` counts the earlier visits of the
    same key in the same column (0: the first visit). With ``first_visit`` only the
    first visits are returned.

    Examples
    --------
    >>> keys, rewards = np.array([[2], [3], [2]]), np.array([[0.0], [0.0], [1.0]])
    >>> column, key, G, visit = visit_returns(keys, rewards, keys >= 0, 0.5, False)
    >>> key.tolist(), G.tolist(), visit.tolist()
    ([2, 3, 2], [0.25, 0.5, 1.0], [0, 0, 1])
    >>> visit_returns(keys, rewards, keys >= 0, 0.5)[1].tolist()  # first visits
    [2, 3]
    """
    G = np.zeros(rewards.shape)
    g = np.zeros(rewards.shape[1:])
    for t in range(len(rewards) - 1, -1, -1):
        g = rewards[t] + gamma * g
        G[t] = g
    column, t = np.nonzero(ok.T)  # column by column, in time order
    key, G = keys[t, column], G[t, column]
    pair = column * (int(key.max(initial=0)) + 1) + key  # (column, key) as one int
    order = np.argsort(pair, kind="stable")  # by (column, key), in time order
    pair = pair[order]
    first = np.flatnonzero(np.r_[True, pair[1:] != pair[:-1]])
    visit = np.empty(key.size, dtype=int)
    visit[order] = np.arange(key.size) - np.repeat(
        first, np.diff(np.r_[first, key.size])
    )
    if first_visit:
        use = visit == 0
        return column[use], key[use], G[use], visit[use]
    return column, key, G, visit


def _learn_from_returns(V, N, states, rewards, ok, last, gamma, alpha, first_visit):
    """MC updates of each run's ``V`` from one episode per run.

    ``states``, ``rewards`` (T, runs): ``S_t`` and ``R_{t+1}`` (0 after a run's
    end); ``ok`` marks the steps of terminated episodes (a truncated one has no
    returns); ``last`` the state each episode ended in (its value becomes 0).
    The returns after the visits come from :func:`visit_returns`; then
    ``V(S_t) += step (G_t - V(S_t))``, ``step = alpha`` or ``1 / N(S_t)``, in
    time order for each (run, state): the j-th visits of all of them at once.
    """
    n = V.shape[1]
    done = ok.any(axis=0)
    V[np.flatnonzero(done), last[done]] = 0.0
    run, s, G, visit = visit_returns(states, rewards, ok, gamma, first_visit)
    key = run * n + s  # an index into V.ravel()
    flat_V, flat_N = V.reshape(-1), N.reshape(-1)
    for j in range(int(visit.max(initial=-1)) + 1):
        use = visit == j
        s = key[use]
        flat_N[s] += 1
        step = alpha if alpha is not None else 1.0 / flat_N[s]
        flat_V[s] += step * (G[use] - flat_V[s])
