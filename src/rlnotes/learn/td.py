"""TD prediction: move ``V(S_t)`` towards a target that bootstraps from ``V``.

TD(0) (Sutton & Barto 2018, section 6.1; the lecture's
``V(S_t) <- V(S_t) + alpha (R_{t+1} + gamma V(S_{t+1}) - V(S_t))``) is the
``n = 1`` case of n-step TD (section 7.1): one implementation, :func:`_n_step`,
serves both, for one run on the env or many runs sampled from its model.
TD(lambda) (section 12.2) keeps eligibility traces instead (:func:`_traces`), on
the same episodes.

The prediction functions share the signature of :func:`rlnotes.learn.mc.mc_prediction`:
``(env, policy, episodes, *, <n or lam>, alpha, gamma, seed, V0, max_steps,
history, runs)``.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from .. import _checks
from .loop import MAX_STEPS, warn_truncated
from .mc import PredictionRun, prediction_run


def _predict(name, learn, env, policy, episodes, args, history, runs):
    """``learn(run)`` (:func:`_n_step` or :func:`_traces`) on a checked
    :func:`rlnotes.learn.mc.prediction_run`; ``args`` are ``(alpha, gamma, seed, V0,
    max_steps)``; ``name`` the method, for the warning."""
    run = prediction_run(env, policy, episodes, *args, runs, need_alpha=True)
    H = learn(run)
    cut, total = run.source.cut, run.episodes * len(run.V)
    warn_truncated(name, cut, total, run.max_steps, stacklevel=4)  # past _predict
    return run.result(H, history)


def _n_step(run: PredictionRun, n: int) -> np.ndarray:
    """n-step TD over the episodes of ``run``; updates ``run.V``, returns the
    (runs, episodes, S) estimates after each episode.

    The source yields, step by step, flat indices into ``V.ravel()`` over the runs
    still in their episode (a prefix that shrinks as runs end). The last ``n``
    steps' states and rewards sit in ring buffers, row ``t % n``. At step ``t`` the
    state of ``tau = t - n + 1`` moves towards ``G = R_{tau+1} + ... +
    gamma^{n-1} R_{tau+n} + gamma^n V(S_{tau+n})``; when runs end, the steps left
    in their buffers move towards returns cut short by the end (no bootstrap after
    a termination, whose state's value is 0; a bootstrap from the last state after
    a truncation). ``n = 1`` is TD(0): ``G = R_{t+1} + gamma V(S_{t+1})``.
    """
    V, alpha = run.V, run.alpha
    Vs = V.reshape(-1)  # every run's V in one vector (a view); s and s1 index it
    H = np.empty((V.shape[0], run.episodes, V.shape[1]))
    powers = run.gamma ** np.arange(n + 1)
    window = [(tau + np.arange(n)) % n for tau in range(n)]  # rows tau .. tau + n - 1

    def update(s, rows, lo, hi, last):
        """``V(s) += alpha (G - V(s))`` for the runs ``lo:hi``, the rewards of the
        buffer ``rows`` (in time order) and then ``last = V(S_end)``."""
        k = len(rows)
        if k == 1:
            G = R[rows[0], lo:hi]
        else:
            G = powers[:k] @ R[rows, lo:hi]
        G = G + powers[k] * last
        Vs[s] += alpha * (G - Vs[s])

    for i in range(run.episodes):
        R = S = None
        t, c, s1 = 0, 0, None
        for s, r, s1_t, ended in run.source.episode(i == 0):
            s = np.asarray(s).reshape(-1)  # one run: scalars
            if R is None:
                R, S = np.zeros((n, len(s))), np.zeros((n, len(s)), dtype=int)
            if len(s) < c:  # runs len(s):c ended at the last step
                _tails(update, S, t, n, len(s), c, Vs[s1[len(s) : c]])
            s1, c = np.asarray(s1_t).reshape(-1), len(s)
            R[t % n, :c], S[t % n, :c] = r, s
            if ended is not None:  # terminal successors: value 0, no bootstrap
                Vs[ended] = 0.0
            tau = t - n + 1
            if tau >= 0:
                update(S[tau % n, :c], window[tau % n], 0, c, Vs[s1])
            t += 1
        _tails(update, S, t, n, 0, c, Vs[s1])
        H[:, i] = V
    return H


def _tails(update, S, T, n, lo, hi, last) -> None:
    """The updates of the runs ``lo:hi`` whose episodes ended with ``T`` steps:
    ``tau = T - n + 1 .. T - 1``, returns cut short by the end."""
    for tau in range(max(T - n + 1, 0), T):
        rows = (tau + np.arange(T - tau)) % n
        update(S[tau % n, lo:hi], rows, lo, hi, last)


def td0_prediction(
    env,
    policy,
    episodes: int,
    *,
    alpha: float,
    gamma: float,
    seed: int | None = None,
    V0=0.0,
    max_steps: int | None = MAX_STEPS,
    history: bool = False,
    runs: int | None = None,
) -> np.ndarray:
    """Estimate ``V_pi`` of a Discrete-observation ``env`` online with TD(0).

    ``policy``, ``episodes``, ``gamma``, ``seed``, ``V0``, ``max_steps`` (default
    :data:`rlnotes.learn.loop.MAX_STEPS`, with a warning when it cuts episodes),
    ``history`` and ``runs`` (many runs at once, sampled from the model) as in
    :func:`rlnotes.learn.mc.mc_prediction`; ``alpha`` the step size. A terminal
    transition does not bootstrap (the state entered gets value 0); a truncated one
    does, from ``V(s1)``. It is :func:`n_step_td_prediction` with ``n = 1``.

    Examples
    --------
    >>> import gymnasium as gym
    >>> import rlnotes as rl
    >>> walk = gym.make("rlnotes/RandomWalk-v0")
    >>> pi = rl.uniform_policy(walk.unwrapped.mdp)
    >>> td0_prediction(walk, pi, 1000, alpha=0.05, gamma=1.0, seed=0).round(2)
    array([0.  , 0.16, 0.4 , 0.57, 0.79, 0.92, 0.  ])

    Returns
    -------
    numpy.ndarray
        ``V`` of length n, or with ``history=True`` the (episodes, n) estimates after
        each episode; with ``runs``, (runs, n) or (runs, episodes, n).
    """
    args = alpha, gamma, seed, V0, max_steps
    learn = partial(_n_step, n=1)
    return _predict("td0_prediction", learn, env, policy, episodes, args, history, runs)


def n_step_td_prediction(
    env,
    policy,
    episodes: int,
    *,
    n: int,
    alpha: float,
    gamma: float,
    seed: int | None = None,
    V0=0.0,
    max_steps: int | None = MAX_STEPS,
    history: bool = False,
    runs: int | None = None,
) -> np.ndarray:
    """Estimate ``V_pi`` online with n-step TD (S&B section 7.1).

    At time ``t + 1`` the state visited at ``tau = t - n + 1`` moves towards the
    n-step return ``G = R_{tau+1} + ... + gamma^{n-1} R_{tau+n}
    + gamma^n V(S_{tau+n})``; returns that reach the episode's end are plain Monte
    Carlo returns (no bootstrap after a termination, a bootstrap from the last state
    after a truncation). ``n = 1`` is :func:`td0_prediction` (the same code);
    ``n`` at least the episode length is constant-alpha MC. The other arguments and
    the result as in :func:`td0_prediction`.

    Examples
    --------
    S&B's random walk, stepping left or right by a coin (true values 1/6 .. 5/6):

    >>> from gymnasium import make
    >>> coin = lambda s, rng: int(rng.integers(2))
    >>> walk = make("rlnotes/RandomWalk-v0")
    >>> V = n_step_td_prediction(walk, coin, 1000, n=4, alpha=0.02, gamma=1.0, seed=0)
    >>> bool(abs(V[1:6] - [1/6, 2/6, 3/6, 4/6, 5/6]).max() < 0.2)
    True
    """
    n = _checks.positive_int("n", n)
    args = alpha, gamma, seed, V0, max_steps
    name, learn = "n_step_td_prediction", partial(_n_step, n=n)
    return _predict(name, learn, env, policy, episodes, args, history, runs)


def td_lambda_prediction(
    env,
    policy,
    episodes: int,
    *,
    lam: float,
    alpha: float,
    gamma: float,
    traces: str = "accumulating",
    seed: int | None = None,
    V0=0.0,
    max_steps: int | None = MAX_STEPS,
    history: bool = False,
    runs: int | None = None,
) -> np.ndarray:
    """Estimate ``V_pi`` online with TD(lambda), the backward view (S&B 12.2).

    Each step computes ``delta = R_{t+1} + gamma V(S_{t+1}) - V(S_t)``, marks
    ``S_t`` in the eligibility trace ``E`` (``traces="accumulating"``:
    ``E(S_t) += 1``; ``"replacing"``: ``E(S_t) = 1``), moves every state by
    ``alpha delta E`` and decays ``E *= gamma lam``. Traces start at 0 in each
    episode. ``lam = 0`` is :func:`td0_prediction` exactly; ``lam = 1`` with
    accumulating traces is every-visit constant-alpha MC, up to the online updates.
    The other arguments and the result as in :func:`td0_prediction`.

    Examples
    --------
    On the random walk, with the (S, A) array of the uniform policy:

    >>> import gymnasium
    >>> import numpy as np
    >>> walk, pi = gymnasium.make("rlnotes/RandomWalk-v0"), np.full((7, 2), 0.5)
    >>> V = td_lambda_prediction(walk, pi, 500, lam=0.8, alpha=0.02, gamma=1.0, seed=1)
    >>> V.round(2)
    array([0.  , 0.21, 0.35, 0.5 , 0.71, 0.88, 0.  ])
    """
    lam = _checks.unit_interval("lam", lam)
    if traces not in ("accumulating", "replacing"):
        raise ValueError(
            f"traces must be 'accumulating' or 'replacing', got {traces!r}"
        )
    args = alpha, gamma, seed, V0, max_steps
    name = "td_lambda_prediction"
    learn = partial(_traces, lam=lam, accumulate=traces == "accumulating")
    return _predict(name, learn, env, policy, episodes, args, history, runs)


def _traces(run: PredictionRun, lam: float, accumulate: bool) -> np.ndarray:
    """TD(lambda) over the episodes of ``run`` (as :func:`_n_step`): each step
    ``delta``, the trace of ``S_t``, then every state of each live run moves by
    ``alpha delta E`` and its traces decay by ``gamma lam``."""
    alpha, gamma, V = run.alpha, run.gamma, run.V
    n_states, Vs = V.shape[1], V.reshape(-1)
    H = np.empty((len(V), run.episodes, n_states))
    E = np.zeros(V.shape)
    Es = E.reshape(-1)
    decay = gamma * lam
    for i in range(run.episodes):
        E[:] = 0.0
        for s, r, s1, ended in run.source.episode(i == 0):
            if ended is not None:  # terminal successors: value 0, no bootstrap
                Vs[ended] = 0.0
            delta = r + gamma * Vs[s1] - Vs[s]
            Es[s] = Es[s] + 1.0 if accumulate else 1.0
            rows, step = s // n_states, alpha * delta  # the live runs
            V[rows] += (step[:, None] if np.ndim(step) else step) * E[rows]
            E[rows] *= decay
        H[:, i] = V
    return H
