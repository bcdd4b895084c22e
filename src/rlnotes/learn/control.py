"""The tabular control update rules and the epsilon-greedy choice, in one place.

Each rule is written once and used both by the scalar agents of
:mod:`rlnotes.learn.agents` (one transition: ``q1`` a row of ``A`` values, ``r`` a
float, ``done`` a bool) and by the vectorised runs of :mod:`rlnotes.learn.runs`,
:mod:`rlnotes.learn.planning` and :mod:`rlnotes.learn.fa` (many transitions at once:
``q1`` an ``(n, A)`` array, ``r`` and ``done`` arrays of length ``n``):

- :func:`q_learning_target`: ``r + gamma max_a Q(s', a)`` (S&B eq. 6.8);
- :func:`sarsa_target`: ``r + gamma Q(s', a')`` (S&B eq. 6.7); Double Q-learning
  is this target with ``a'`` greedy in the other table (S&B eq. 6.10);
- :func:`expected_sarsa_target`: ``r + gamma sum_a pi(a|s') Q(s', a)`` with the
  epsilon-greedy ``pi`` of :func:`epsilon_greedy_probabilities` (S&B eq. 6.9);
- :func:`move`: ``Q(s, a) += alpha (target - Q(s, a))``.

No bootstrap after a terminal transition (``done``). The one-transition forms use
Python floats (a step of an agent costs a few of them); both forms give the same
numbers. :func:`greedy` and :func:`epsilon_greedy` choose actions for many rows at
once, ties broken at random (one uniform number per entry).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "epsilon_greedy",
    "epsilon_greedy_probabilities",
    "expected_sarsa_target",
    "greedy",
    "greedy_from",
    "move",
    "q_learning_target",
    "sarsa_target",
]


def greedy_from(q: np.ndarray, u: np.ndarray) -> np.ndarray:
    """The maximising action of each row of ``q``; among ties the one of largest ``u``.

    ``u`` holds one uniform number per entry of ``q`` (same shape), so ties are
    broken uniformly at random.

    >>> greedy_from(np.array([[1.0, 3.0, 3.0], [2.0, 0.0, 1.0]]),
    ...             np.array([[0.9, 0.2, 0.7], [0.1, 0.5, 0.9]])).tolist()
    [2, 0]
    """
    best = q == q.max(axis=-1, keepdims=True)
    return np.where(best, u, -1.0).argmax(axis=-1)


def greedy(q: np.ndarray, rng: np.random.Generator, allowed=None) -> np.ndarray:
    """:func:`greedy_from` with ``rng.random(q.shape)``; only ``allowed`` actions
    (a boolean array like ``q``) if given.

    >>> greedy(np.array([[0.0, 1.0], [5.0, 1.0]]), np.random.default_rng(0)).tolist()
    [1, 0]
    """
    if allowed is not None:
        q = np.where(allowed, q, -np.inf)
    return greedy_from(q, rng.random(q.shape))


def epsilon_greedy(
    q: np.ndarray, epsilon, rng: np.random.Generator, allowed=None
) -> np.ndarray:
    """An epsilon-greedy action for each row of ``q`` (ties at random).

    Per row: with probability ``epsilon`` an action uniformly among the ``allowed``
    ones (all if not given), else :func:`greedy`. Draws, in this order: the tie
    breakers ``rng.random(q.shape)``, the coins ``rng.random(n)``, and the
    exploring actions ``rng.random(n)``.

    >>> rng = np.random.default_rng(0)
    >>> a = epsilon_greedy(np.tile([0.0, 1.0, 0.0], (100_000, 1)), 0.3, rng)
    >>> round(float((a != 1).mean()), 2)  # 0.3 explore, 2/3 of them not action 1
    0.2
    """
    a = greedy(q, rng, allowed)
    n, A = q.shape
    explore = rng.random(n) < epsilon
    draw = rng.random(n)
    e = explore.nonzero()[0]
    if allowed is None:
        a[e] = (draw[e] * A).astype(int)
    else:
        ok = allowed[e]
        k = (draw[e] * ok.sum(axis=1)).astype(int)  # the k-th allowed action
        a[e] = (np.cumsum(ok, axis=1) > k[:, None]).argmax(axis=1)
    return a


def epsilon_greedy_probabilities(q: np.ndarray, epsilon) -> np.ndarray:
    """``pi(.|s)`` of the epsilon-greedy policy in ``q`` (a row, or one per row):
    ``epsilon / A`` each, the greedy share ``1 - epsilon`` split among ties.

    >>> epsilon_greedy_probabilities(np.array([1.0, 3.0, 3.0, 0.0]), 0.2).tolist()
    [0.05, 0.45, 0.45, 0.05]
    """
    epsilon = np.asarray(epsilon)[..., None] if np.ndim(epsilon) else epsilon
    best = q == q.max(axis=-1, keepdims=True)
    ties = np.count_nonzero(best, axis=-1, keepdims=True)
    return epsilon / q.shape[-1] + (1 - epsilon) * best / ties


def q_learning_target(r, gamma: float, q1: np.ndarray, done):
    """Q-learning's target ``r + gamma max_a q1[a]``, or ``r`` if ``done``.

    >>> q_learning_target(1.0, 0.9, np.array([0.0, 2.0]), False)
    2.8
    >>> q_learning_target(np.array([1.0, 1.0]), 0.9, np.array([[0.0, 2.0], [4.0, 0.0]]),
    ...                   np.array([False, True])).tolist()
    [2.8, 1.0]
    """
    if q1.ndim == 1:
        return r if done else r + gamma * max(q1.tolist())
    return r + np.where(done, 0.0, gamma * q1.max(axis=1))


def sarsa_target(r, gamma: float, q1: np.ndarray, a1, done):
    """SARSA's target ``r + gamma q1[a1]``, or ``r`` if ``done``.

    >>> sarsa_target(1.0, 0.9, np.array([0.0, 2.0]), 0, False)
    1.0
    >>> sarsa_target(np.array([1.0, 1.0]), 0.5, np.array([[0.0, 2.0], [4.0, 0.0]]),
    ...              np.array([1, 0]), np.array([False, False])).tolist()
    [2.0, 3.0]
    """
    if q1.ndim == 1:
        return r if done else r + gamma * float(q1[a1])
    return r + np.where(done, 0.0, gamma * q1[np.arange(len(q1)), a1])


def expected_sarsa_target(r, gamma: float, q1: np.ndarray, epsilon, done):
    """Expected SARSA's target ``r + gamma sum_a pi(a) q1[a]`` (``pi`` epsilon-greedy
    in ``q1``, :func:`epsilon_greedy_probabilities`), or ``r`` if ``done``.

    >>> expected_sarsa_target(0.0, 1.0, np.array([0.0, 4.0]), 0.5, False)
    3.0
    """
    if q1.ndim == 1:
        return (
            r
            if done
            else r + float(gamma * epsilon_greedy_probabilities(q1, epsilon) @ q1)
        )
    pi = epsilon_greedy_probabilities(q1, epsilon)
    return r + np.where(done, 0.0, np.einsum("ij,ij->i", gamma * pi, q1))


def move(Q: np.ndarray, index, target, alpha) -> None:
    """``Q[index] += alpha (target - Q[index])`` in place: one entry or many.

    >>> Q = np.zeros((2, 2))
    >>> move(Q, (0, 1), 2.0, 0.5)
    >>> Q.tolist()
    [[0.0, 1.0], [0.0, 0.0]]
    """
    Q[index] += alpha * (target - Q[index])
