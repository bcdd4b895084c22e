"""TD prediction: move ``V(S_t)`` towards a target that bootstraps from ``V``.

TD(0) (Sutton & Barto 2018, section 6.1; the lecture's
``V(S_t) <- V(S_t) + alpha (R_{t+1} + gamma V(S_{t+1}) - V(S_t))``) is the
``n = 1`` case of n-step TD (section 7.1): one implementation,
:func:`n_step_updates`, serves both. TD(lambda) (section 12.2) keeps eligibility
traces instead (:func:`trace_updates`), on the same episodes. Both update many
settings (``n`` or ``lambda``, ``alpha``) and many runs at once, on the episodes of
each run laid end to end (:class:`rlnotes.learn._episodes.Concatenated`): the
prediction functions here are their one-setting case, for one run on the env or
many runs sampled from its model, and :mod:`rlnotes.learn.traces` sweeps the
settings of Sutton & Barto's figures with them.

The prediction functions share the signature of :func:`rlnotes.learn.mc.mc_prediction`:
``(env, policy, episodes, *, <n or lam>, alpha, gamma, seed, V0, max_steps,
history, runs)``.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from .. import _checks
from ._episodes import Concatenated, concatenate_episodes
from .loop import MAX_STEPS, warn_truncated
from .mc import prediction_run

__all__ = [
    "n_step_td_prediction",
    "n_step_updates",
    "td0_prediction",
    "td_lambda_prediction",
    "trace_updates",
]

#: The prediction functions lay about this many (run, step) entries end to end at a
#: time, so that memory stays bounded however many episodes are asked for.
_CHUNK = 1 << 20


def _predict(name, learn, env, policy, episodes, args, history, runs):
    """``learn(data, V, H)`` (:func:`n_step_updates` or :func:`trace_updates`, one
    setting) on the episodes of a checked :func:`rlnotes.learn.mc.prediction_run`,
    a chunk of whole episodes at a time; ``args`` are ``(alpha, gamma, seed, V0,
    max_steps)``; ``name`` the method, for the warning."""
    run = prediction_run(env, policy, episodes, *args, runs, need_alpha=True)
    n_runs, S = run.V.shape
    V = np.zeros((1, n_runs, S + 2))  # the states, then 0 (padding) and a spare
    V[0, :, :S] = run.V
    H = np.empty((n_runs, run.episodes, S)) if history else None
    chunk, steps, done = [], 0, 0
    for i in range(run.episodes):
        chunk.append(run.source.transitions(i == 0))
        steps += chunk[-1][0].size
        if steps >= _CHUNK or i == run.episodes - 1:
            data = concatenate_episodes(chunk, S)
            H_chunk = np.zeros((1, n_runs, len(chunk), S + 2)) if history else None
            learn(data, alpha=np.array([run.alpha]), gamma=run.gamma, V=V, H=H_chunk)
            if history:
                H[:, done : done + len(chunk)] = H_chunk[0, :, :, :S]
            chunk, steps, done = [], 0, done + len(chunk)
    run.V[:] = V[0, :, :S]
    cut, total = run.source.cut, run.episodes * n_runs
    warn_truncated(name, cut, total, run.max_steps, stacklevel=4)  # past _predict
    return run.result(H, history)


class _Recorder:
    """The estimates after each episode: ``H[g, run, episode]`` (g: a setting),
    written at the last step of each episode."""

    def __init__(self, data: Concatenated, H: np.ndarray):
        run, k = np.nonzero(data.last)
        self.run, self.episode, self.bounds = _by_step(
            k, data.s.shape[1], run, data.episode[run, k]
        )
        self.H = H

    def __call__(self, V: np.ndarray, k: int) -> None:
        lo, hi = self.bounds[k], self.bounds[k + 1]
        if lo < hi:
            run = self.run[lo:hi]
            self.H[:, run, self.episode[lo:hi]] = V[:, run]


def _terminated(data: Concatenated) -> np.ndarray:
    """(runs, episodes): whether each episode of ``data`` ended in a terminal state."""
    if data.terminated is None:
        return np.ones(data.T.shape, dtype=bool)
    return data.terminated


def _episode_ends(data: Concatenated, back: int, when):
    """For the episodes with ``when[run, episode]``: the step ``T - min(back, T)``
    of each (an index into a run's steps), its run and the state it ended in."""
    run, e = np.nonzero(when & (data.T > 0))
    end = np.cumsum(data.T, axis=1)[run, e]  # one past the episode's last step
    return end - np.minimum(back, data.T[run, e]), run, data.s1[run, end - 1]


def _by_step(k: np.ndarray, K: int, *columns) -> tuple:
    """``columns`` sorted by the step ``k`` of each entry, then ``bounds``: the
    entries of step ``k`` are ``bounds[k]:bounds[k + 1]``."""
    order = np.argsort(k, kind="stable")
    bounds = np.searchsorted(k[order], np.arange(K + 1)).tolist()
    return (*(c[order] for c in columns), bounds)


def n_step_updates(data: Concatenated, n, alpha, gamma: float, V, H=None) -> None:
    """n-step TD (S&B 7.1) on the episodes of ``data``, for many settings at once.

    Setting ``g`` replays every run of ``data`` with ``n[g]`` and ``alpha[g]`` (1-D
    arrays of one length, checked by the caller). ``V`` (settings, runs, pad + 2)
    holds each setting's estimates, updated in place: the states, then ``V = 0`` at
    ``pad`` and a spare column; ``H`` (settings, runs, episodes, pad + 2), if given,
    gets the estimates after each episode.

    The state of step ``t`` moves towards the n-step return ``G = R_{t+1} + ... +
    gamma^{m-1} R_{t+m} + gamma^m V(S_{t+m})`` with ``m = min(n, T - t)``: a return
    that reaches the end ``T`` does not bootstrap after a termination (the state
    entered has value 0) and bootstraps from ``V(S_T)`` after a truncation, as it was
    when the episode ended (``V_{T-1}`` in S&B's notation). These are the updates of
    the online algorithm, in its order: the one of ``tau = t - n + 1``, due at time
    ``t``, is made here at step ``tau``, when the ``V`` it reads is the same.
    ``n = 1`` is TD(0): ``G = R_{t+1} + gamma V(S_{t+1})``.

    >>> from rlnotes.learn._episodes import concatenate_episodes
    >>> S, S1 = np.array([[0], [1]]), np.array([[1], [2]])  # 0 -> 1 -> 2, reward 1
    >>> data = concatenate_episodes([(S, S1 - 1.0, S1, [2], [True])], pad=3)
    >>> V = np.zeros((2, 1, 5))  # two settings, one run
    >>> n_step_updates(data, np.array([1, 2]), np.array([0.5, 0.5]), 1.0, V)
    >>> V[:, 0, :3]  # TD(0) has not seen the reward from state 0 yet; n = 2 has
    array([[0. , 0.5, 0. ],
           [0.5, 0.5, 0. ]])
    """
    settings, runs, width = V.shape
    K = data.s.shape[1]
    ns, group = np.unique(n, return_inverse=True)  # the distinct n; each setting's
    g, dst, src, bounds = _n_step_ends(data, ns, group, width)
    W, c, b = _n_step_returns(data, ns, gamma, width)  # (K, len(ns), runs) each
    if len(ns) == settings:  # one setting per n: in the settings' order, no gathers
        W, c, b, group = W[:, group], c[:, group], b[:, group], slice(None)
    flat = V.reshape(settings, runs * width)  # a view; b, dst, src index it
    rows, alpha = np.arange(settings)[:, None], np.asarray(alpha)[:, None]
    s = data.s.T + np.arange(runs) * width  # S_t of each step, (K, runs)
    record = _Recorder(data, H) if H is not None else None
    for k in range(K):  # step k of every run, every setting
        lo, hi = bounds[k], bounds[k + 1]
        if lo < hi:  # the first return to reach an episode's end: V(S_T) = 0 or kept
            flat[g[lo:hi], dst[lo:hi]] = flat[g[lo:hi], src[lo:hi]]
        G = W[k][group] + c[k][group] * flat[rows, b[k][group]]  # n-step returns
        i = s[k]
        V_i = flat.take(i, axis=1)  # V(S_t), (settings, runs); faster than flat[:, i]
        flat[:, i] = V_i + alpha * (G - V_i)
        if record:
            record(V, k)


def _n_step_returns(data: Concatenated, ns, gamma: float, width: int):
    """For each step and each ``n`` of ``ns``: the rewards of the n-step return,
    ``W = R_{t+1} + ... + gamma^{m-1} R_{t+m}`` (summed in time order), the factor
    ``c = gamma^m`` and the flat index ``b`` of the value it bootstraps from: the
    state ``S_{t+m}``, or the 0 at ``pad`` (after a termination, and in the
    padding), or the spare column (a truncation, ``m < n``). (K, len(ns), runs)."""
    runs, K = data.s.shape
    run, pad, spare = np.arange(runs)[:, None], data.pad, data.pad + 1
    episode, live = np.maximum(data.episode, 0), data.episode >= 0  # padding: -1
    left = np.where(live, np.take_along_axis(data.T, episode, 1) - data.t, 0)
    terminated = np.take_along_axis(_terminated(data), episode, 1) | ~live
    longest = int(left.max())  # the longest episode: no return has more rewards
    powers = gamma ** np.arange(max(int(ns.max()), longest) + 1)
    W, c, b = (np.empty((K, len(ns), runs), dtype) for dtype in (float, float, int))
    total, terms = data.r.copy(), 1  # R_{t+1}; the sums grow with n, in time order
    for d, n in enumerate(ns):
        for j in range(terms, min(n, longest)):  # add gamma^j R_{t+j+1}
            total[:, :-j] += np.where(left[:, :-j] > j, powers[j] * data.r[:, j:], 0.0)
        terms = max(terms, min(n, longest))
        m = np.minimum(n, left)  # the rewards in the return
        state = data.s1[run, np.maximum(np.arange(K) + m - 1, 0)]  # S_{t+m}
        end = m == left  # the return reaches the episode's end
        state[end & terminated] = pad  # no bootstrap after a termination
        state[end & ~terminated & (m < n)] = spare  # V(S_T) when the episode ended
        W[:, d], c[:, d], b[:, d] = total.T, powers[m].T, (state + run * width).T
    return W, c, b


def _n_step_ends(data: Concatenated, ns, group, width: int):
    """The copies ``V[g, dst] = V[g, src]`` (flat indices, sorted by the step
    before whose update they are made; that of step ``k`` are ``bounds[k]:bounds[k +
    1]``) for every setting ``g``: in a terminated episode ``V(S_T) = 0`` (from
    ``pad``) before the first update whose return reaches the end, ``t = T - n``;
    in a truncated one ``V(S_T)`` into the spare column before the first that
    reaches it without bootstrapping at ``t + n`` (``t = T - n + 1``)."""
    ended, out = _terminated(data), []
    for d, n in enumerate(ns):
        k, run, S_T = _episode_ends(data, n, ended)
        copies = [(k, run * width + S_T, run * width + data.pad)]
        if n > 1:
            k, run, S_T = _episode_ends(data, n - 1, ~ended)
            copies.append((k, run * width + data.pad + 1, run * width + S_T))
        for g in np.flatnonzero(group == d):
            out += [(k, np.full(len(k), g), dst, src) for k, dst, src in copies]
    k, g, dst, src = (np.concatenate(x) for x in zip(*out, strict=True))
    return _by_step(k, data.s.shape[1], g, dst, src)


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
    learn = partial(n_step_updates, n=np.array([1]))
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
    name, learn = "n_step_td_prediction", partial(n_step_updates, n=np.array([n]))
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
    accumulate = traces == "accumulating"
    learn = partial(trace_updates, lam=np.array([lam]), accumulate=accumulate)
    return _predict(name, learn, env, policy, episodes, args, history, runs)


def trace_updates(
    data: Concatenated, lam, alpha, gamma: float, accumulate: bool, V, H=None
) -> None:
    """TD(lambda), the backward view (S&B 12.2), on the episodes of ``data``, for
    many settings at once (``lam[g]``, ``alpha[g]``; ``V`` and ``H`` as in
    :func:`n_step_updates`).

    Each step computes ``delta = R_{t+1} + gamma V(S_{t+1}) - V(S_t)`` (after
    setting ``V(S_{t+1}) = 0`` if the step terminates), marks ``S_t`` in the trace
    ``E`` (``accumulate``: ``E(S_t) += 1``, else ``E(S_t) = 1``), moves every state
    by ``alpha delta E`` and decays ``E *= gamma lam``; traces are 0 at the start of
    each episode. A step size too large for ``lam`` makes the estimates diverge (to
    inf or nan), as in S&B's Figure 12.6.

    >>> from rlnotes.learn._episodes import concatenate_episodes
    >>> S, S1 = np.array([[0], [1]]), np.array([[1], [2]])  # 0 -> 1 -> 2, reward 1
    >>> data = concatenate_episodes([(S, S1 - 1.0, S1, [2], [True])], pad=3)
    >>> V = np.zeros((2, 1, 5))  # lambda 0 and 1, one run
    >>> trace_updates(data, np.array([0.0, 1.0]), np.array([0.5, 0.5]), 1.0, True, V)
    >>> V[:, 0, :3]
    array([[0. , 0.5, 0. ],
           [0.5, 0.5, 0. ]])
    """
    settings, runs, width = V.shape
    K, offset = data.s.shape[1], np.arange(runs) * width  # flat: run * width + s
    k, run, S_T = _episode_ends(data, 1, _terminated(data))  # the terminal steps
    terminal, bounds = _by_step(k, K, run * width + S_T)
    Vt = np.ascontiguousarray(V.transpose(1, 2, 0))  # settings last: rows gather
    E = np.zeros(Vt.shape)
    Vf, Ef = (x.reshape(runs * width, settings) for x in (Vt, E))  # flat views
    s_step, s1_step, r_step = data.s.T + offset, data.s1.T + offset, data.r.T[..., None]
    record = _Recorder(data, H) if H is not None else None
    run, k = np.nonzero(data.last)  # after an episode's last step its traces are 0
    last, last_bounds = _by_step(k, K, run)
    decay = (gamma * np.asarray(lam))[None, None, :]
    with np.errstate(over="ignore", invalid="ignore"):
        for k in range(K):
            lo, hi = bounds[k], bounds[k + 1]
            if lo < hi:  # terminal successors: value 0, no bootstrap
                Vf[terminal[lo:hi]] = 0.0
            s, s1 = s_step[k], s1_step[k]
            V_s = Vf.take(s, axis=0)  # (runs, settings); take: faster than Vf[s]
            delta = r_step[k] + gamma * Vf.take(s1, axis=0) - V_s
            Ef[s] = Ef.take(s, axis=0) + 1.0 if accumulate else 1.0
            Vt += (alpha * delta)[:, None, :] * E
            E *= decay
            lo, hi = last_bounds[k], last_bounds[k + 1]
            if lo < hi:
                E[last[lo:hi]] = 0.0
            if record:
                record(Vt.transpose(2, 0, 1), k)
    V[:] = Vt.transpose(2, 0, 1)
