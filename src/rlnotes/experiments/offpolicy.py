"""Sutton & Barto's off-policy figures (book chapter 11): Examples 5.4 and 5.5,
Figures 5.3 and 5.4, and the n-step off-policy study of chapter 7.

- :func:`example_5_4_value` and :func:`figure_5_3`: both importance-sampling
  estimators of one blackjack state's value (:class:`ISRuns`);
- :func:`example_5_5_returns`, :func:`example_5_5_block_sums` and
  :func:`figure_5_4`: the one-state MDP of
  Example 5.5 (:func:`rlnotes.envs.examples.infinite_variance`), where ordinary
  importance sampling has infinite variance;
- :func:`off_policy_study`: tree backup against IS n-step SARSA on a tabular MDP,
  for several ``n`` and step sizes.

The estimators and the n-step methods are :mod:`rlnotes.learn.offpolicy`'s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..games import blackjack
from ..learn.offpolicy import (
    behaviour_streams,
    importance_ratios,
    n_step_sarsa,
    ordinary_is,
    tree_backup,
    weighted_is,
)
from ..mdp.models import MDP, check_policy, q_from_v

__all__ = [
    "ISRuns",
    "example_5_4_value",
    "example_5_5_block_sums",
    "example_5_5_returns",
    "figure_5_3",
    "figure_5_4",
    "off_policy_study",
]

#: Example 5.4's state: usable ace, player sum 13, dealer showing 2.
EXAMPLE_5_4_STATE = (1, 13, 2)


# --- Example 5.4: one blackjack state ----------------------------------------------


@dataclass(frozen=True)
class ISRuns:
    """Ratios ``rho`` and returns ``G`` of (runs, episodes) episodes, the true
    value, and the running estimates of both estimators."""

    rho: np.ndarray
    G: np.ndarray
    value: float
    ordinary: np.ndarray
    weighted: np.ndarray

    def mse(self, which: str) -> np.ndarray:
        """Mean squared error over runs after each episode, ``"ordinary"`` or
        ``"weighted"``."""
        if which not in ("ordinary", "weighted"):
            raise ValueError(f"which must be 'ordinary' or 'weighted', got {which!r}")
        return ((getattr(self, which) - self.value) ** 2).mean(axis=0)


def example_5_4_value() -> float:
    """``v_pi`` of Example 5.4's state (usable ace, sum 13, dealer 2) under "stick on
    20 or 21", exactly, by :func:`rlnotes.games.blackjack.exact`.

    S&B print -0.27726, the mean of 10^8 sampled episodes.

    >>> round(example_5_4_value(), 4)
    -0.2772
    """
    usable, total, up = EXAMPLE_5_4_STATE
    V = blackjack.exact(blackjack.stick_on(20)).V
    return float(V[usable, total - 12, up - 1])


def figure_5_3(runs: int = 100, episodes: int = 10_000, seed: int | None = 0) -> ISRuns:
    """S&B Example 5.4 / Figure 5.3: both estimators of one blackjack state's value.

    Every episode starts in (usable ace, 13, dealer 2) and follows the uniformly
    random behaviour policy; the target policy sticks on 20 or 21. All
    ``runs * episodes`` episodes are played at once
    (:func:`rlnotes.games.blackjack.play_random`).

    >>> r = figure_5_3(runs=2, episodes=100, seed=0)
    >>> r.ordinary.shape, bool(r.mse("weighted")[-1] < r.mse("ordinary")[-1])
    ((2, 100), True)
    """
    runs = _checks.positive_int("runs", runs)
    episodes = _checks.positive_int("episodes", episodes)
    n = runs * episodes
    ep, s, a, reward = blackjack.play_random(n, seed, start=EXAMPLE_5_4_STATE)
    pi = np.eye(2)[np.asarray(blackjack.stick_on(20)).ravel()]
    b = np.full((200, 2), 0.5)
    rho = importance_ratios(pi, b, ep, s, a, n).reshape(runs, episodes)
    G = reward.reshape(runs, episodes)
    return ISRuns(rho, G, example_5_4_value(), ordinary_is(rho, G), weighted_is(rho, G))


# --- Example 5.5: infinite variance --------------------------------------------------


def example_5_5_returns(shape, seed=None) -> tuple[np.ndarray, np.ndarray]:
    """``(rho, G)`` of episodes of Example 5.5 under the uniform behaviour policy.

    Each step goes left and stays (probability 0.5 * 0.9), left and ends with +1
    (0.5 * 0.1) or right and ends with 0 (0.5): the length ``T`` is geometric with
    end probability 0.55, and the episode ends with +1 with probability 1/11. The
    target policy (always left) gives ``rho = 2^T`` to an all-left episode, 0 to one
    that ends going right. ``seed``: an int, ``None`` or a Generator.

    >>> rho, G = example_5_5_returns(5, seed=1)
    >>> bool(np.all((rho == 0) | (G == 1)))
    True
    """
    rng = np.random.default_rng(seed)
    T = rng.geometric(0.55, shape)
    left = rng.random(shape) < 1 / 11
    return np.where(left, 2.0**T, 0.0), left.astype(float)


def example_5_5_block_sums(
    sizes, seed=None, exact_lengths: int = 60
) -> tuple[np.ndarray, np.ndarray]:
    """``(sum of rho G, number of all-left episodes)`` over blocks of ``sizes``
    episodes of Example 5.5, drawn without playing the episodes.

    An episode is all-left with +1 and length ``k`` with probability
    ``0.05 * 0.45^(k - 1)`` (then ``rho G = 2^k``), and otherwise has
    ``rho G = 0`` (:func:`example_5_5_returns`). So the counts of each length in a
    block of ``m`` episodes are multinomial, and the block's sum is
    ``sum_k 2^k N_k``: one multinomial draw per block, exact whatever ``m``.
    All-left episodes longer than ``exact_lengths`` form one more class; their
    lengths are ``exact_lengths`` plus a geometric(0.55) each (the length is
    memoryless), drawn one by one. ``sizes``: an array of block sizes (any
    shape, e.g. (runs, blocks)); ``seed``: an int, ``None`` or a Generator.

    >>> total, hits = example_5_5_block_sums([[1, 10**8]], seed=0)
    >>> total.shape, int(hits[0, 0]) in (0, 1), bool(total[0, 1] >= 2 * hits[0, 1])
    ((1, 2), True, True)
    >>> bool(8_000_000 < hits[0, 1] < 10_000_000)  # about 10^8 / 11 all-left
    True
    """
    sizes = np.asarray(sizes)
    if sizes.dtype.kind not in "iu" or np.any(sizes < 0):
        raise ValueError(f"sizes must be non-negative integers, got {sizes!r}")
    K = _checks.positive_int("exact_lengths", exact_lengths)
    rng = np.random.default_rng(seed)
    k = np.arange(1, K + 1)
    p = np.r_[0.05 * 0.45 ** (k - 1), 0.45**K / 11, 10 / 11]  # sums to 1
    counts = rng.multinomial(sizes.astype(np.int64), p)  # sizes.shape + (K + 2,)
    total = counts[..., :K] @ 2.0**k
    longer = counts[..., K].ravel()
    if longer.any():  # rare: with K = 60, about 10^-22 per episode
        T = K + rng.geometric(0.55, int(longer.sum()))
        flat = total.reshape(-1)
        np.add.at(flat, np.repeat(np.arange(flat.size), longer), 2.0**T)
        total = flat.reshape(total.shape)
    return total, counts[..., : K + 1].sum(axis=-1)


def figure_5_4(
    runs: int = 10, episodes: int = 10**8, seed: int | None = 0, points: int = 200
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """S&B Figure 5.4: ordinary (and weighted) IS estimates of ``v_pi(s) = 1`` in
    Example 5.5 over ``episodes`` episodes, ``runs`` runs (S&B's: 10 runs of
    ``10^8``).

    Returns ``(n, ordinary, weighted)``: the episode counts ``n`` (every count up
    to 100, then about ``points`` spaced evenly on a log axis) and the
    (runs, len(n)) estimates after them. The episodes between two counts are one
    block of :func:`example_5_5_block_sums`, so the cost does not grow with
    ``episodes``. With every early count present, the first ``n`` at which
    ``weighted`` is 1 is the run's first all-left episode (if that comes within
    100 episodes, as it does but with probability ``(10/11)^100``).

    >>> n, o, w = figure_5_4(runs=2, episodes=1000, seed=0, points=10)
    >>> o.shape, n[-3:].tolist(), bool(np.all(w[:, -1] == 1.0))
    ((2, 103), [215, 464, 1000], True)
    """
    runs = _checks.positive_int("runs", runs)
    episodes = _checks.positive_int("episodes", episodes)
    points = _checks.positive_int("points", points)
    early = np.arange(1, min(episodes, 100) + 1)
    n = np.unique(np.r_[early, np.geomspace(1, episodes, points).round()].astype(int))
    blocks = np.broadcast_to(np.diff(n, prepend=0), (runs, n.size))
    total, _ = example_5_5_block_sums(blocks, seed)
    ordinary = total.cumsum(axis=1) / n  # eq. 5.5: divided by episodes, not blocks
    # every G with rho > 0 is 1, so a block acts as one episode with rho = its sum
    weighted = weighted_is(total, np.ones_like(total))
    return n, ordinary, weighted


# --- n-step off-policy prediction (S&B 7.3-7.5) -------------------------------------


def off_policy_study(
    mdp: MDP,
    target,
    behaviour,
    start: int,
    ns=(1, 2, 4),
    alphas=(0.1, 0.2, 0.4, 0.6, 0.8, 1.0),
    runs: int = 100,
    episodes: int = 20,
    seed: int | None = 0,
) -> dict[tuple[str, int], np.ndarray]:
    """RMS error of ``Q`` against ``q_pi`` after ``episodes`` episodes, averaged over
    ``runs``, for tree backup and IS n-step SARSA, each ``n`` and step size.

    All methods learn from the same behaviour episodes (one set per run); the
    error is over the allowed actions of the non-terminal states. Returns
    ``{("tree backup" or "IS n-step SARSA", n): rms over alphas}``.

    >>> import rlnotes as rl
    >>> walk = rl.examples.random_walk()
    >>> pi = np.tile([0.1, 0.9], (7, 1))
    >>> out = off_policy_study(walk, pi, rl.uniform_policy(walk), 3, ns=(1,),
    ...                        alphas=(0.5,), runs=5, episodes=5)
    >>> sorted(out)
    [('IS n-step SARSA', 1), ('tree backup', 1)]
    """
    pi = check_policy(mdp, target)
    alphas = np.asarray(alphas, dtype=float)
    q = q_from_v(mdp, mdp.mrp(pi).values())
    mask = mdp.allowed & ~mdp.terminal[:, None]
    streams = behaviour_streams(mdp, behaviour, runs, episodes, start, seed)
    tiled = streams.tile(len(alphas))
    alpha = np.repeat(alphas, runs)
    out = {}
    for n in ns:
        for name, Q in (
            ("tree backup", tree_backup(mdp, tiled, pi, n, alpha)),
            ("IS n-step SARSA", n_step_sarsa(mdp, tiled, pi, behaviour, n, alpha)),
        ):
            err = np.sqrt(((Q - q)[:, mask] ** 2).mean(axis=1))
            out[name, n] = err.reshape(len(alphas), runs).mean(axis=1)
    return out
