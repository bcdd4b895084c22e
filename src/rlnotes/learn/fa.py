"""Linear function approximation (Sutton & Barto 2018, chapters 9 to 11).

- :class:`TileCoder`: S&B's tile coding without hashing; ``coder(x)`` is the index
  of the one active tile in each tiling.
- :func:`polynomial_features`, :func:`fourier_features`, :func:`aggregation_features`:
  the other linear bases of chapter 9 for a one-dimensional state.
- :func:`on_policy_distribution`, :func:`value_error`, :func:`ve_minimiser` and
  :func:`td_fixed_point`: the prediction objective VE and the two weight vectors
  that matter for it, computed exactly from a tabular MRP.
- The 1000-state random walk: :func:`gradient_mc_aggregation` (Figure 9.1),
  :func:`semi_gradient_td_aggregation` (Figure 9.2, left) and
  :func:`n_step_td_sweep` (Figure 9.2, right).
- Mountain Car: :func:`mountain_car_step` (gymnasium's ``MountainCar-v0``
  dynamics in numpy) and :func:`sarsa_mountain_car`, episodic semi-gradient SARSA
  with tile coding vectorised over runs (Figures 10.1 and 10.2).
- :class:`LinearSarsaAgent`: the same method with the lecture's ``predict`` /
  ``learn`` API, for any gymnasium environment (CartPole).
- Baird's counterexample: :func:`baird_features`, :func:`baird_td` and
  :func:`baird_dp` (Figure 11.2).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .. import _checks
from ._episodes import concatenate_episodes
from .control import greedy
from .td import n_step_updates

__all__ = [
    "BAIRD_W0",
    "LinearSarsaAgent",
    "MOUNTAIN_CAR_HIGH",
    "MOUNTAIN_CAR_LOW",
    "MountainCarRuns",
    "TileCoder",
    "aggregation_features",
    "baird_dp",
    "baird_features",
    "baird_td",
    "cost_to_go",
    "fourier_features",
    "gradient_mc_aggregation",
    "mountain_car_step",
    "n_step_td_sweep",
    "on_policy_distribution",
    "polynomial_features",
    "sarsa_mountain_car",
    "semi_gradient_td_aggregation",
    "td_fixed_point",
    "value_error",
    "ve_minimiser",
]


# --- Features -------------------------------------------------------------------------


class TileCoder:
    """Tile coding of a box ``[low, high]`` in ``d`` dimensions, without hashing.

    Each of the ``tilings`` tilings cuts every dimension into ``tiles`` tiles of
    width ``(high - low) / tiles``, plus one tile for the offset. Tiling ``i`` is
    shifted by ``i (1, 3, 5, ...) / tilings`` tile widths (modulo one width), S&B's
    asymmetric offsets (section 9.5.4). ``coder(x)`` returns, for a state or a batch
    of states (last axis ``d``), the index of the one active tile in each tiling:
    an integer array ``(..., tilings)``, tiling ``i``'s indices in block ``i`` of
    ``n_features = tilings (tiles + 1) ** d``. States outside the box are clipped.

    >>> coder = TileCoder([-1.2, -0.07], [0.5, 0.07], tiles=8, tilings=8)
    >>> coder.n_features, coder([-0.5, 0.0]).shape
    (648, (8,))
    >>> near = np.intersect1d(coder([-0.5, 0.0]), coder([-0.45, 0.0])).size
    >>> far = np.intersect1d(coder([-0.5, 0.0]), coder([0.3, 0.05])).size
    >>> near, far
    (6, 0)
    """

    def __init__(self, low, high, tiles: int = 8, tilings: int = 8):
        low = np.atleast_1d(_checks.real_array("low", low)).astype(float)
        high = np.atleast_1d(_checks.real_array("high", high)).astype(float)
        if low.ndim != 1 or low.shape != high.shape:
            raise ValueError(
                f"low and high must be 1-d of the same length, got {low.shape} and "
                f"{high.shape}"
            )
        if np.any(high <= low):
            raise ValueError(f"need high > low, got low={low}, high={high}")
        self.tiles = _checks.positive_int("tiles", tiles)
        self.tilings = _checks.positive_int("tilings", tilings)
        self.low, self.high = low, high
        d = low.size
        odd = 2 * np.arange(d) + 1  # the displacement vector (1, 3, 5, ...)
        self.offsets = (np.arange(self.tilings)[:, None] * odd) % self.tilings
        self.offsets = self.offsets / self.tilings  # (tilings, d), in tile widths
        self._strides = (self.tiles + 1) ** np.arange(d)[::-1]
        self._block = (self.tiles + 1) ** d
        self.n_features = self.tilings * self._block
        self._scale = self.tiles / (high - low)
        self._base = np.arange(self.tilings) * self._block

    @property
    def dims(self) -> int:
        """The dimension ``d`` of a state."""
        return self.low.size

    def __call__(self, x) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if x.shape[-1:] != (self.dims,):
            raise ValueError(
                f"expected states with {self.dims} numbers on the last axis, got "
                f"shape {x.shape}"
            )
        return self.encode(*np.moveaxis(x, -1, 0))

    def encode(self, *coords) -> np.ndarray:
        """``coder(x)`` with the ``d`` coordinates of ``x`` as separate arrays (of
        one shape): the fast path for a batch of states, with no validation."""
        idx = self._base
        for k, c in enumerate(coords):
            u = (c - self.low[k]) * self._scale[k]
            u = np.minimum(np.maximum(u, 0.0), float(self.tiles))[..., None]
            idx = idx + (u + self.offsets[:, k]).astype(np.int64) * self._strides[k]
        return idx

    def features(self, x) -> np.ndarray:
        """The binary feature vector(s) ``(..., n_features)`` of ``x``."""
        idx = self(x)
        out = np.zeros(idx.shape[:-1] + (self.n_features,))
        np.put_along_axis(out, idx, 1.0, axis=-1)
        return out


def _unit(s, n_states: int) -> np.ndarray:
    s = np.asarray(s, dtype=float)
    return s / n_states


def polynomial_features(s, order: int, n_states: int = 1000) -> np.ndarray:
    """``x_i(s) = (s / n_states) ** i``, ``i = 0 .. order`` (S&B section 9.5.1).

    >>> polynomial_features([0, 500, 1000], 2).tolist()
    [[1.0, 0.0, 0.0], [1.0, 0.5, 0.25], [1.0, 1.0, 1.0]]
    """
    order = _checks.nonnegative_int("order", order)
    return _unit(s, n_states)[..., None] ** np.arange(order + 1)


def fourier_features(s, order: int, n_states: int = 1000) -> np.ndarray:
    """``x_i(s) = cos(i pi s / n_states)``, ``i = 0 .. order`` (S&B section 9.5.2).

    >>> fourier_features([0, 500], 2).round(6).tolist()
    [[1.0, 1.0, 1.0], [1.0, 0.0, -1.0]]
    """
    order = _checks.nonnegative_int("order", order)
    return np.cos(np.pi * _unit(s, n_states)[..., None] * np.arange(order + 1))


def aggregation_features(s, groups: int, n_states: int = 1000) -> np.ndarray:
    """One-hot group of ``s = 1 .. n_states`` in ``groups`` equal groups; the
    terminal states ``0`` and ``n_states + 1`` get the zero vector.

    >>> aggregation_features([0, 1, 100, 101, 1001], 10).argmax(axis=1).tolist()
    [0, 0, 0, 1, 0]
    """
    groups = _checks.positive_int("groups", groups)
    if n_states % groups:
        raise ValueError(f"groups must divide n_states={n_states}, got {groups}")
    s = np.asarray(s)
    inner = (s >= 1) & (s <= n_states)
    g = np.where(inner, (s - 1) // (n_states // groups), 0)
    return np.eye(groups)[g] * inner[..., None]


# --- The objective VE and its two solutions -------------------------------------------


def on_policy_distribution(P, start) -> np.ndarray:
    """S&B's on-policy distribution ``mu`` (equations 9.2 and 9.3).

    ``P`` is a policy's (S, S) transition matrix, ``start`` the start state (or a
    start distribution). ``eta = h + eta P`` over the non-terminal states (rows
    that are absorbing self-loops are terminal) is the expected number of visits
    per episode; ``mu = eta / sum(eta)``, zero on terminal states.

    >>> import rlnotes as rl
    >>> walk = rl.examples.random_walk_chain(5)
    >>> on_policy_distribution(walk.mrp(rl.uniform_policy(walk)).P, 3).round(3)
    array([0.   , 0.111, 0.222, 0.333, 0.222, 0.111, 0.   ])
    """
    P = np.asarray(P, dtype=float)
    if P.ndim != 2 or P.shape[0] != P.shape[1]:
        raise ValueError(f"P must be a square matrix, got shape {P.shape}")
    S = P.shape[0]
    h = np.zeros(S)
    if np.ndim(start) == 0:
        h[_checks.nonnegative_int("start", start)] = 1.0
    else:
        h = _checks.distribution("start", start, S)
    live = ~np.isclose(np.diag(P), 1.0)
    eta = np.zeros(S)
    A = np.eye(live.sum()) - P[np.ix_(live, live)]
    eta[live] = np.linalg.solve(A.T, h[live])
    return eta / eta.sum()


def value_error(v_hat, v, mu) -> float:
    """``VE = sum_s mu(s) (v(s) - v_hat(s))**2`` (S&B equation 9.1).

    >>> value_error([0.0, 1.0], [0.0, 3.0], [0.5, 0.5])
    2.0
    """
    v_hat, v, mu = (np.asarray(x, dtype=float) for x in (v_hat, v, mu))
    return float(mu @ (v - v_hat) ** 2)


def ve_minimiser(X, v, mu) -> np.ndarray:
    """The weights minimising VE over ``v_hat = X w``: weighted least squares,
    ``w = (X^T D X)^+ X^T D v`` with ``D = diag(mu)``.

    >>> ve_minimiser([[1.0], [1.0]], [0.0, 3.0], [0.5, 0.5])
    array([1.5])
    """
    X, v, mu = (np.asarray(x, dtype=float) for x in (X, v, mu))
    return np.linalg.lstsq(np.sqrt(mu)[:, None] * X, np.sqrt(mu) * v, rcond=None)[0]


def td_fixed_point(X, P, r, mu, gamma: float = 1.0) -> np.ndarray:
    """The TD fixed point ``w_TD = A^{-1} b`` (S&B equation 9.12) of linear
    semi-gradient TD(0): ``A = X^T D (X - gamma P X)``, ``b = X^T D r``, with ``r``
    the expected one-step reward of each state and ``D = diag(mu)``. Terminal states
    need zero feature rows.

    >>> td_fixed_point([[1.0], [0.0]], [[0.0, 1.0], [0.0, 1.0]], [2.0, 0.0], [1, 0])
    array([2.])
    """
    X, P, r, mu = (np.asarray(x, dtype=float) for x in (X, P, r, mu))
    gamma = _checks.gamma_value(gamma)
    XD = X.T * mu
    return np.linalg.solve(XD @ (X - gamma * P @ X), XD @ r)


# --- The 1000-state random walk (Figures 9.1 and 9.2) ---------------------------------

WALK_STATES, WALK_JUMP, WALK_START = 1000, 100, 500


def _jumps(rng, size) -> np.ndarray:
    """Uniform jumps in -100 .. -1, 1 .. 100."""
    k = rng.integers(1, WALK_JUMP + 1, size)
    return np.where(rng.random(size) < 0.5, -k, k)


def walk_paths(episodes: int, rng) -> tuple[np.ndarray, np.ndarray]:
    """``episodes`` episodes of the 1000-state walk under the random policy.

    Returns ``paths`` (episodes, L + 1), the states from ``S_0 = 500`` on, padded
    with the terminal state after the end, and ``T`` (episodes,), the lengths;
    ``L = T.max()``. ``paths[i, T[i]]`` is 0 or 1001.
    """
    episodes = _checks.positive_int("episodes", episodes)
    s = np.full(episodes, WALK_START)
    columns, T = [s], np.zeros(episodes, dtype=np.int64)
    live = np.ones(episodes, dtype=bool)
    while live.any():
        s = np.where(live, np.clip(s + _jumps(rng, episodes), 0, WALK_STATES + 1), s)
        T += live
        live &= (s > 0) & (s <= WALK_STATES)
        columns.append(s)
    return np.stack(columns, axis=1), T


def gradient_mc_aggregation(
    episodes: int = 100_000,
    groups: int = 10,
    alpha: float = 2e-5,
    seed: int | None = 0,
    snapshots: Sequence[int] = (),
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Gradient Monte Carlo with state aggregation on the 1000-state walk
    (S&B Figure 9.1: 10 groups, alpha 2e-5, 100 000 episodes).

    With gamma 1 and the only reward at the end, every ``G_t`` of an episode is its
    final reward ``G``, and a visit to group ``g`` moves ``w_g`` to
    ``w_g + alpha (G - w_g)``. So ``c`` visits in one episode give exactly
    ``w_g <- (1 - alpha)**c w_g + (1 - (1 - alpha)**c) G``: the episodes are
    simulated all at once and applied in order, one line each.

    Returns ``w`` (groups,), the weights after each episode listed in
    ``snapshots`` (len(snapshots), groups), and ``visits`` (1002,), how often each
    state was visited over all episodes (its share is the empirical ``mu``).

    >>> w, _, visits = gradient_mc_aggregation(2000, alpha=1e-3, seed=0)
    >>> bool(w[0] < -0.5 < 0.5 < w[-1]), int(visits[1:1001].sum() > 100_000)
    (True, 1)
    """
    episodes = _checks.positive_int("episodes", episodes)
    alpha = _checks.unit_interval("alpha", alpha, open_low=True)
    width = WALK_STATES // _group_count(groups)
    rng = np.random.default_rng(seed)
    counts = np.zeros((episodes, groups), dtype=np.int64)
    visits = np.zeros(WALK_STATES + 2, dtype=np.int64)
    s = np.full(episodes, WALK_START)
    idx, G = np.arange(episodes), np.zeros(episodes)
    while idx.size:
        np.add.at(counts, (idx, (s - 1) // width), 1)
        visits += np.bincount(s, minlength=WALK_STATES + 2)
        s = np.clip(s + _jumps(rng, idx.size), 0, WALK_STATES + 1)
        done = (s == 0) | (s == WALK_STATES + 1)
        G[idx[done]] = np.where(s[done] == 0, -1.0, 1.0)
        idx, s = idx[~done], s[~done]
    decay = (1.0 - alpha) ** counts
    w = np.zeros(groups)
    marks = sorted(_checks.nonnegative_int("snapshot", k) for k in snapshots)
    out, k = np.zeros((len(marks), groups)), 0
    while k < len(marks) and marks[k] == 0:
        k += 1
    for e in range(episodes):
        w = decay[e] * w + (1.0 - decay[e]) * G[e]
        while k < len(marks) and marks[k] == e + 1:
            out[k] = w
            k += 1
    return w, out, visits


def _group_count(groups) -> int:
    groups = _checks.positive_int("groups", groups)
    if WALK_STATES % groups:
        raise ValueError(f"groups must divide {WALK_STATES}, got {groups}")
    return groups


def semi_gradient_td_aggregation(
    episodes: int, groups: int = 10, alpha: float = 2e-4, seed: int | None = 0
) -> np.ndarray:
    """Semi-gradient TD(0) with state aggregation on the 1000-state walk (S&B
    Figure 9.2, left: 10 groups, alpha 2e-4, 100 000 episodes), online, one update
    per step in plain Python: ``w_g += alpha (R + w_{g'} - w_g)``, ``w_{g'} = 0``
    at the end. Returns the weights (groups,).

    >>> w = semi_gradient_td_aggregation(500, alpha=0.01, seed=0)
    >>> bool(w[0] < -0.3 < 0.3 < w[-1])
    True
    """
    episodes = _checks.positive_int("episodes", episodes)
    alpha = _checks.unit_interval("alpha", alpha, open_low=True)
    width = WALK_STATES // _group_count(groups)
    rng = np.random.default_rng(seed)
    w = [0.0] * groups
    jumps: list[int] = []
    for _ in range(episodes):
        s = WALK_START
        while True:
            if not jumps:
                jumps = _jumps(rng, 100_000).tolist()
            s1 = s + jumps.pop()
            g = (s - 1) // width
            if s1 < 1 or s1 > WALK_STATES:
                w[g] += alpha * ((-1.0 if s1 < 1 else 1.0) - w[g])
                break
            w[g] += alpha * (w[(s1 - 1) // width] - w[g])
            s = s1
    return np.array(w)


def n_step_td_sweep(
    ns: Sequence[int],
    alphas: Sequence[float],
    v_true,
    runs: int = 100,
    episodes: int = 10,
    groups: int = 20,
    seed: int | None = 0,
) -> np.ndarray:
    """S&B Figure 9.2 (right): n-step semi-gradient TD with state aggregation
    (20 groups) on the 1000-state walk; the RMS error over the 1000 states after
    each episode, averaged over the first ``episodes`` episodes and the ``runs``.

    With one group per state this would be tabular n-step TD, and with aggregation
    it is tabular n-step TD on the groups: the walks, read as episodes of the
    groups, go through td's n-step core (:func:`rlnotes.learn.td.n_step_updates`),
    every ``(n, alpha)`` one setting on the same walks. With gamma 1 and the only
    reward at the end, the n-step return is ``w_{g(S_{t+n})}``, or the final
    reward if the episode ends first.
    ``v_true`` is the (1002,) exact value function. Returns (len(ns), len(alphas)).

    >>> import rlnotes as rl
    >>> walk = rl.examples.random_walk_1000()
    >>> v = walk.mrp(rl.uniform_policy(walk)).values()
    >>> err = n_step_td_sweep([1, 4], [0.2], v, runs=5, episodes=3, seed=0)
    >>> err.shape, bool((err > 0.2).all() and (err < 0.6).all())
    ((2, 1), True)
    """
    ns = [_checks.positive_int("n", n) for n in ns]
    alphas = np.array([_checks.unit_interval("alpha", a) for a in alphas])
    v = _checks.real_array("v_true", v_true, (WALK_STATES + 2,))[1:-1]
    runs = _checks.positive_int("runs", runs)
    episodes = _checks.positive_int("episodes", episodes)
    width = WALK_STATES // _group_count(groups)
    rng = np.random.default_rng(seed)
    paths, T = walk_paths(runs * episodes, rng)
    final = np.where(paths[np.arange(runs * episodes), T] == 0, -1.0, 1.0)
    inner = (paths >= 1) & (paths <= WALK_STATES)
    gpath = np.where(inner, (paths - 1) // width, groups)  # terminal: group `groups`
    gpath = gpath.reshape(runs, episodes, -1)
    T, final = T.reshape(runs, episodes), final.reshape(runs, episodes)
    # The walks as episodes of the groups, each ending in a terminal state with its
    # final reward; H keeps every setting's w after each episode.
    t = np.arange(gpath.shape[2] - 1)[:, None]
    ends = np.ones(runs, dtype=bool)
    data = concatenate_episodes(
        [
            (g.T[:-1], np.where(t == T_e - 1, f_e, 0.0), g.T[1:], T_e, ends)
            for g, T_e, f_e in zip(gpath.transpose(1, 0, 2), T.T, final.T, strict=True)
        ],
        pad=groups,
    )
    settings = len(ns) * alphas.size
    H = np.zeros((settings, runs, episodes, groups + 2))
    n_step_updates(
        data,
        np.repeat(ns, alphas.size),
        np.tile(alphas, len(ns)),
        1.0,
        np.zeros((settings, runs, groups + 2)),
        H,
    )
    v_groups = v.reshape(groups, width)
    n_g, s1, s2 = width, v_groups.sum(axis=1), (v_groups**2).sum(axis=1)
    wg = H[..., :groups]
    sq = (n_g * wg**2 - 2 * wg * s1 + s2).sum(axis=-1) / WALK_STATES
    rms = np.sqrt(np.maximum(sq, 0.0))  # (settings, runs, episodes)
    total = sum(rms[:, :, e] for e in range(episodes))  # in episode order
    return (total.mean(axis=1) / episodes).reshape(len(ns), alphas.size)


# --- Mountain Car (Figures 10.1 and 10.2) ---------------------------------------------

#: The box of Mountain Car's states that S&B tile: position to the goal, velocity.
MOUNTAIN_CAR_LOW = (-1.2, -0.07)
MOUNTAIN_CAR_HIGH = (0.5, 0.07)


def mountain_car_step(position, velocity, action):
    """gymnasium's ``MountainCar-v0`` step in numpy, for arrays of states.

    ``action`` 0 pushes left, 1 does nothing, 2 pushes right. The operations are
    gymnasium's, in its order, so that the results are equal (tested). Returns
    ``(position, velocity, terminated)``; the reward is always -1.

    >>> p, v, done = mountain_car_step(np.array([-0.5]), np.array([0.0]), 2)
    >>> p.round(5).tolist(), bool(done[0])
    ([-0.49918], False)
    """
    position = np.asarray(position, dtype=float)
    velocity = np.asarray(velocity, dtype=float)
    velocity = velocity + (
        (np.asarray(action) - 1) * 0.001 + np.cos(3 * position) * (-0.0025)
    )
    velocity = np.minimum(np.maximum(velocity, -0.07), 0.07)
    position = np.minimum(np.maximum(position + velocity, -1.2), 0.6)
    velocity = np.where((position == -1.2) & (velocity < 0), 0.0, velocity)
    return position, velocity, (position >= 0.5) & (velocity >= 0.0)


@dataclass(frozen=True)
class MountainCarRuns:
    """What :func:`sarsa_mountain_car` returns.

    ``steps[i, j, k]``: the length of episode ``k`` of run ``j`` with ``alphas[i]``.
    ``snapshots[i, m]``: run 0's weights (3, n_features) for ``alphas[i]`` after
    episode ``episodes_at[m]``. ``coder``: the tile coder.
    """

    alphas: np.ndarray
    steps: np.ndarray
    episodes_at: tuple
    snapshots: np.ndarray
    coder: TileCoder


def sarsa_mountain_car(
    alphas: Sequence[float] = (0.1 / 8, 0.2 / 8, 0.5 / 8),
    runs: int = 10,
    episodes: int = 500,
    tilings: int = 8,
    seed: int | None = 0,
    snapshots: Sequence[int] = (),
    max_steps: int = 100_000,
) -> MountainCarRuns:
    """Episodic semi-gradient SARSA on Mountain Car with tile coding (S&B
    section 10.1, Figures 10.1 and 10.2), all alphas and runs at once.

    ``q(s, a) = sum of w[a, i]`` over the ``tilings`` active tiles of ``s``
    (:class:`TileCoder`, 8 x 8 tiles over position and velocity, S&B's grid);
    ``w = 0`` at first (optimistic, as rewards are -1), greedy actions (epsilon 0,
    ties at random), gamma 1, and ``w[A] += alpha (R + q(S', A') - q(S, A))`` on
    the active tiles of ``S``; ``alpha`` is per tile (S&B's ``0.5 / 8``). Every run
    starts its episodes at gymnasium's ``uniform(-0.6, -0.4)``, velocity 0, and
    runs to the goal with no time limit (as in S&B; ``MountainCar-v0`` cuts at
    200). ``max_steps`` stops a run that never finishes.

    >>> out = sarsa_mountain_car([0.5 / 8], runs=2, episodes=3, seed=0)
    >>> out.steps.shape, bool((out.steps > 80).all())
    ((1, 2, 3), True)
    """
    alphas = np.array(
        [_checks.unit_interval("alpha", a, open_low=True) for a in alphas]
    )
    runs = _checks.positive_int("runs", runs)
    episodes = _checks.positive_int("episodes", episodes)
    marks = tuple(_checks.nonnegative_int("snapshot", k) for k in snapshots)
    max_steps = _checks.positive_int("max_steps", max_steps)
    coder = TileCoder(MOUNTAIN_CAR_LOW, MOUNTAIN_CAR_HIGH, 8, tilings)
    rng = np.random.default_rng(seed)
    n, F = alphas.size * runs, coder.n_features
    lr = np.repeat(alphas, runs)
    w = np.zeros(n * 3 * F)  # flat: w[(run * 3 + a) * F + tile]
    base = (np.arange(n) * 3 * F)[:, None]  # (n, 1)
    base3 = base[:, :, None] + (np.arange(3) * F)[None, :, None]  # (n, 3, 1)
    rows = np.arange(n)
    steps = np.zeros((n, episodes), dtype=np.int64)
    shots = np.zeros((alphas.size, len(marks), 3, F))
    watched = np.arange(alphas.size) * runs  # run 0 of each alpha
    episode = np.zeros(n, dtype=np.int64)
    t = np.zeros(n, dtype=np.int64)

    state = coder.encode

    def snapshot(r):  # run r's weights (3, F)
        return w[r * 3 * F : (r + 1) * 3 * F].reshape(3, F)

    pos = rng.uniform(-0.6, -0.4, n)
    vel = np.zeros(n)
    tiles = state(pos, vel)
    A = greedy(w[base3 + tiles[:, None, :]].sum(axis=2), rng)
    for m, k in enumerate(marks):
        if k == 0:
            shots[:, m] = [snapshot(r) for r in watched]
    live = np.ones(n, dtype=bool)
    while live.any():
        sa = base + A[:, None] * F + tiles  # (n, tilings) flat indices of q(S, A)
        q_sa = w[sa].sum(axis=1)
        pos, vel, done = mountain_car_step(pos, vel, A)
        t += 1
        done |= t >= max_steps
        tiles1 = state(pos, vel)
        q1 = w[base3 + tiles1[:, None, :]].sum(axis=2)
        A1 = greedy(q1, rng)
        target = np.where(done, -1.0, q1[rows, A1] - 1.0)
        w[sa] += ((lr * live) * (target - q_sa))[:, None]
        if done.any():
            ended = np.flatnonzero(done & live)
            steps[ended, episode[ended]] = t[ended]
            episode[ended] += 1
            for i, r in enumerate(watched):
                if done[r] and live[r] and episode[r] in marks:
                    shots[i, marks.index(int(episode[r]))] = snapshot(r)
            live = episode < episodes
            fresh = np.flatnonzero(done)
            pos[fresh] = rng.uniform(-0.6, -0.4, fresh.size)
            vel[fresh] = 0.0
            t[fresh] = 0
            tiles1[fresh] = state(pos[fresh], vel[fresh])
            q_new = w[base3[fresh] + tiles1[fresh][:, None, :]].sum(axis=2)
            A1[fresh] = greedy(q_new, rng)
        tiles, A = tiles1, A1
    return MountainCarRuns(
        alphas, steps.reshape(alphas.size, runs, episodes), marks, shots, coder
    )


def cost_to_go(w, coder: TileCoder, positions, velocities) -> np.ndarray:
    """``-max_a q(s, a)`` on the grid ``positions x velocities`` (S&B Figure 10.1):
    an array (len(velocities), len(positions)).

    >>> coder = TileCoder(MOUNTAIN_CAR_LOW, MOUNTAIN_CAR_HIGH)
    >>> w = np.full((3, coder.n_features), -1.0)  # q = -8 everywhere
    >>> cost_to_go(w, coder, [-1, 0], [0.0]).tolist()
    [[8.0, 8.0]]
    """
    w = np.asarray(w, dtype=float)
    P, V = np.meshgrid(np.asarray(positions, float), np.asarray(velocities, float))
    tiles = coder(np.stack([P, V], axis=-1))  # (nv, np, tilings)
    q = w[:, tiles].sum(axis=-1)  # (3, nv, np)
    return -q.max(axis=0)


class LinearSarsaAgent:
    """Episodic semi-gradient SARSA with a tile coder, in the lecture's agent API.

    ``q(s, a) = sum_i w[a, coder(s)_i]``; ``predict(s)`` acts epsilon-greedily
    (ties at random); ``learn(s, a, r, s1, t)`` draws ``a'`` and moves
    ``w[a]`` on the active tiles of ``s`` by ``lr (r + discount q(s1, a') -
    q(s, a))`` (just ``r`` when ``t``); the next ``predict(s1)`` returns that
    ``a'``. ``lr`` is per tile, as in S&B (``0.5 / 8``). ``initial_value`` is the
    initial ``q(s, a)`` everywhere (optimistic when above the returns).

    >>> coder = TileCoder([0.0], [1.0], tiles=4, tilings=2)
    >>> agent = LinearSarsaAgent(coder, 2, lr=0.25, discount=1.0, seed=0)
    >>> agent.learn([0.3], 1, 1.0, [0.9], True)
    >>> agent.q([0.3]).tolist()
    [0.0, 0.5]
    """

    def __init__(
        self,
        coder: TileCoder,
        n_actions: int,
        lr: float,
        discount: float,
        epsilon: float = 0.0,
        seed: int | None = None,
        initial_value: float = 0.0,
    ):
        if not isinstance(coder, TileCoder):
            raise TypeError(f"coder must be a TileCoder, got {coder!r}")
        self.coder = coder
        self.n_actions = _checks.positive_int("n_actions", n_actions)
        self.lr = _checks.unit_interval("lr", lr, open_low=True)
        self.discount = _checks.unit_interval("discount", discount)
        self.epsilon = _checks.unit_interval("epsilon", epsilon)
        self.rng = np.random.default_rng(seed)
        q0 = _checks.finite_real("initial_value", initial_value)
        self.w = np.full((self.n_actions, coder.n_features), q0 / coder.tilings)
        self._next = self._seen = None

    def _tiles(self, s) -> np.ndarray:
        if self._seen is not None and self._seen[0] is s:
            return self._seen[1]  # s1 of the last learn: its tiles are known
        return self.coder(s)

    def q(self, s) -> np.ndarray:
        """The action values ``q(s, .)``."""
        return self.w[:, self._tiles(s)].sum(axis=1)

    def _choose(self, q: np.ndarray) -> int:
        if self.epsilon and self.rng.random() < self.epsilon:
            return int(self.rng.integers(self.n_actions))
        best = np.flatnonzero(q == q.max())
        return int(best[0] if best.size == 1 else self.rng.choice(best))

    def predict(self, s) -> int:
        if self._next is not None:
            a, self._next = self._next, None
            return a
        return self._choose(self.q(s))

    def learn(self, s, a, r, s1, t) -> None:
        tiles = self._tiles(s)
        target = float(r)
        self._next = self._seen = None
        if not t:
            tiles1 = self.coder(s1)
            q1 = self.w[:, tiles1].sum(axis=1)
            self._next = self._choose(q1)
            self._seen = (s1, tiles1)
            target += self.discount * q1[self._next]
        self.w[a, tiles] += self.lr * (target - self.w[a, tiles].sum())

    def end_episode(self) -> None:
        """Forget the pending action (after a truncated episode)."""
        self._next = self._seen = None


# --- Baird's counterexample (Figure 11.2) ---------------------------------------------

#: S&B's initial weights for Baird's counterexample.
BAIRD_W0 = (1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 10.0, 1.0)


def baird_features() -> np.ndarray:
    """The (7, 8) features of Baird's counterexample (S&B Figure 11.1): upper
    state ``i`` has ``v = 2 w_i + w_8``, the lower state ``v = w_7 + 2 w_8``.

    >>> baird_features()[[0, 6]].astype(int).tolist()
    [[2, 0, 0, 0, 0, 0, 0, 1], [0, 0, 0, 0, 0, 0, 1, 2]]
    """
    X = np.zeros((7, 8))
    X[np.arange(6), np.arange(6)] = 2.0
    X[:6, 7] = 1.0
    X[6, 6], X[6, 7] = 1.0, 2.0
    return X


def baird_td(
    steps: int = 1000, alpha: float = 0.01, gamma: float = 0.99, seed: int | None = 0
) -> np.ndarray:
    """Off-policy semi-gradient TD(0) on Baird's counterexample (S&B Figure 11.2,
    left). The behaviour policy takes dashed (to a uniform upper state) with
    probability 6/7, the target policy solid (to state 7), so the importance ratio
    is 7 on solid, 0 on dashed; ``w += alpha rho (gamma v(S') - v(S)) x(S)``.
    Returns the weights before and after each step, (steps + 1, 8).

    >>> W = baird_td(1000, seed=0)
    >>> bool(np.abs(W[-1]).max() > 10 * np.abs(W[0]).max())
    True
    """
    steps = _checks.nonnegative_int("steps", steps)
    alpha = _checks.unit_interval("alpha", alpha, open_low=True)
    gamma = _checks.gamma_value(gamma)
    rng = np.random.default_rng(seed)
    X = baird_features()
    w = np.array(BAIRD_W0)
    out = np.empty((steps + 1, 8))
    out[0] = w
    s = int(rng.integers(7))
    solid = rng.random(steps) < 1.0 / 7.0
    upper = rng.integers(6, size=steps)
    for k in range(steps):
        s1 = 6 if solid[k] else int(upper[k])
        if solid[k]:
            w = w + alpha * 7.0 * (gamma * X[s1] @ w - X[s] @ w) * X[s]
        out[k + 1] = w
        s = s1
    return out


def baird_dp(
    sweeps: int = 1000, alpha: float = 0.01, gamma: float = 0.99
) -> np.ndarray:
    """Semi-gradient DP on Baird's counterexample (S&B Figure 11.2, right): the
    expected update over all seven states at once under the target policy,
    ``w += alpha / 7 sum_s (gamma v(7) - v(s)) x(s)``. Returns (sweeps + 1, 8).

    >>> W = baird_dp(1000)
    >>> bool(np.linalg.norm(W[-1]) > np.linalg.norm(W[500]) > np.linalg.norm(W[0]))
    True
    """
    sweeps = _checks.nonnegative_int("sweeps", sweeps)
    alpha = _checks.unit_interval("alpha", alpha, open_low=True)
    gamma = _checks.gamma_value(gamma)
    X = baird_features()
    w = np.array(BAIRD_W0)
    out = np.empty((sweeps + 1, 8))
    out[0] = w
    for k in range(sweeps):
        v = X @ w
        w = w + alpha / 7.0 * X.T @ (gamma * v[6] - v)
        out[k + 1] = w
    return out
