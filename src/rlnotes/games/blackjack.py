"""Blackjack as Sutton & Barto (2018) play it (Example 5.1), exactly and by sampling.

The game is gymnasium's ``Blackjack-v1`` with ``sab=True``: an infinite deck (cards
1..10 with probabilities 1/13, and 4/13 for ten), the dealer hits below 17 and sticks
on a soft 17, a natural (ace and ten on the deal) wins unless the dealer also has one,
reward +1, 0 or -1 at the end, gamma = 1. The player always hits below 12, so the
decisions are made in the 200 states

``(usable ace 0/1, player sum 12..21, dealer's showing card 1..10)``,

stored as arrays of shape ``(2, 10, 10)`` (values, policies) or ``(2, 10, 10, 2)``
(action values; actions ``STICK = 0`` and ``HIT = 1`` as in gymnasium).

Why a simulator of our own: gymnasium's environment draws every card with
``np_random.choice(list)`` and steps one episode at a time, about 0.6 ms per episode on
the book's (loaded) machine, so the millions of episodes of Figures 5.1 and 5.2 would
take minutes. :func:`play` implements the same rules on numpy arrays, all episodes of a
batch at once; the tests check it against gymnasium's episodes
(:func:`gymnasium_episode`, which also realises exploring starts by setting the
environment's hands) and against :func:`exact`, the infinite-deck game solved by
dynamic programming: the values of a policy, or the optimal ones.

The seam for those tests: ``play(..., cards=...)`` deals each episode its own given
sequence of cards instead of drawing them, in gymnasium's order (the dealer's two
cards, the player's two, then every card drawn, the player's before the dealer's),
so the same cards can be fed to ``Blackjack-v1`` and compared deal by deal.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

from .. import _checks
from ..learn.mc import visit_returns

__all__ = [
    "HIT",
    "STICK",
    "Exact",
    "exact",
    "gymnasium_episode",
    "mc_control",
    "mc_es",
    "mc_prediction",
    "off_policy_mc_control",
    "play",
    "play_random",
    "stick_on",
]

STICK, HIT = 0, 1
SHAPE = (2, 10, 10)  # usable ace, player sum 12..21, dealer card 1..10
CARDS = np.array([1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 10, 10, 10])
_P_CARD = {c: (4 if c == 10 else 1) / 13 for c in range(1, 11)}


def stick_on(threshold: int = 20) -> np.ndarray:
    """The policy that sticks on a sum of ``threshold`` or more and hits below it."""
    threshold = _checks.nonnegative_int("threshold", threshold)
    pi = np.full(SHAPE, HIT, dtype=int)
    pi[:, max(threshold - 12, 0) :, :] = STICK
    return pi


def _policy(pi) -> list:
    pi = np.asarray(pi)
    if pi.shape != SHAPE or not np.isin(pi, (STICK, HIT)).all():
        raise ValueError(
            f"a policy is an array of shape {SHAPE} of actions 0 (stick) and 1 (hit)"
        )
    return pi.astype(int).tolist()


def _value(hand, ace):
    """A hand's value: an ace counts 11 when that does not bust (a usable ace)."""
    return hand + 10 if ace and hand <= 11 else hand


def _values(hand: np.ndarray, ace: np.ndarray) -> np.ndarray:
    return np.where(ace & (hand <= 11), hand + 10, hand)


def _draw(rng, n: int) -> np.ndarray:
    """``n`` cards of the infinite deck: 1 .. 10, ten four times as likely."""
    return np.minimum(rng.integers(1, 14, n), 10)


def _card_source(rng, n: int, cards):
    """``draw(episodes) -> cards``: one card for each of the episodes (indices).

    Without ``cards``, from the infinite deck with ``rng``; with ``cards`` (shape
    ``(n, k)``, values 1 .. 10), episode ``i`` gets the next unused card of row
    ``i``.
    """
    if cards is None:
        return lambda episodes: _draw(rng, len(episodes))
    cards = np.asarray(cards)
    if (
        cards.ndim != 2
        or cards.shape[0] != n
        or not np.issubdtype(cards.dtype, np.integer)
        or cards.size == 0
        or cards.min() < 1
        or cards.max() > 10
    ):
        raise ValueError(
            f"cards must be integers 1 .. 10 of shape ({n}, k), one row per "
            f"episode, got shape {cards.shape} of {cards.dtype}"
        )
    used = np.zeros(n, dtype=int)

    def draw(episodes):
        episodes = np.asarray(episodes)
        if episodes.size and used[episodes].max() >= cards.shape[1]:
            raise ValueError(
                f"an episode needs more than its {cards.shape[1]} cards: pass more "
                "columns"
            )
        out = cards[episodes, used[episodes]]
        used[episodes] += 1
        return out

    return draw


def _simulate(rng, pi: np.ndarray, n: int, starts=None, epsilon=None, cards=None):
    """``n`` episodes at once under the flat policy ``pi`` (200 actions).

    ``epsilon`` (one per episode): act at random with that probability instead,
    the epsilon-greedy policy around ``pi``.

    ``starts``: ``None`` deals the cards (naturals included); otherwise rows
    ``(usable ace, sum, dealer card, first action)``, exploring starts whose hand is
    not a natural. ``cards``: see :func:`_card_source` (``rng`` then only drives
    exploration). Returns the decisions as flat arrays ``(episode, state, action)``
    and the reward of each episode.
    """
    draw, everyone = _card_source(rng, n, cards), np.arange(n)
    up, hole = draw(everyone), draw(everyone)
    if starts is None:
        p0, p1 = draw(everyone), draw(everyone)
        hand, ace = p0 + p1, (p0 == 1) | (p1 == 1)
        natural = ace & (hand == 11)
        low = np.flatnonzero(_values(hand, ace) < 12)
        while low.size:  # the player always hits below 12
            c = draw(low)
            hand[low] += c
            ace[low] |= c == 1
            low = low[_values(hand[low], ace[low]) < 12]
        first = None
    else:
        usable, total, up, first = (np.asarray(col) for col in np.asarray(starts).T)
        ace = usable.astype(bool)
        hand = np.where(ace, total - 10, total)
        natural = np.zeros(n, dtype=bool)
    reward = np.zeros(n)
    active = np.arange(n)
    episode, state, action, stuck = [], [], [], []
    while active.size:
        h, a = hand[active], ace[active]
        usable = a & (h <= 11)
        s = 100 * usable + 10 * (np.where(usable, h + 10, h) - 12) + up[active] - 1
        act = pi[s] if first is None or episode else first[active]
        if epsilon is not None:
            explore = rng.random(active.size) < epsilon[active]
            act = np.where(explore, rng.integers(0, 2, active.size), act)
        episode.append(active)
        state.append(s)
        action.append(act)
        stuck.append(active[act == STICK])
        hit = active[act == HIT]
        natural[hit] = False  # a natural counts only if the player sticks on it
        c = draw(hit)
        hand[hit] += c
        ace[hit] |= c == 1
        bust = hand[hit] > 21
        reward[hit[bust]] = -1.0
        active = hit[~bust]
    stuck = np.concatenate(stuck)
    d_hand, d_ace = up[stuck] + hole[stuck], (up[stuck] == 1) | (hole[stuck] == 1)
    d_natural = d_ace & (d_hand == 11)
    low = np.flatnonzero(_values(d_hand, d_ace) < 17)
    while low.size:  # the dealer hits below 17 and sticks on a soft 17
        c = draw(stuck[low])
        d_hand[low] += c
        d_ace[low] |= c == 1
        low = low[_values(d_hand[low], d_ace[low]) < 17]
    player, dealer = _values(hand[stuck], ace[stuck]), _values(d_hand, d_ace)
    r = np.where(dealer > 21, 1.0, np.sign(player - dealer))
    reward[stuck] = np.where(natural[stuck] & ~d_natural, 1.0, r)
    flat = (np.concatenate(x) for x in (episode, state, action))
    return *flat, reward


def play(pi, episodes: int, seed: int | None = None, cards=None):
    """Play ``episodes`` episodes of policy ``pi`` from the deal.

    Returns ``(episode, state, action, reward)``: one entry per decision (the flat
    state index ``100 * ace + 10 * (sum - 12) + dealer - 1``) and the final reward
    (+1, 0 or -1) of each episode; cards from ``numpy.random.default_rng(seed)``.

    ``cards`` (a test seam): integers 1 .. 10 of shape ``(episodes, k)``; episode
    ``i`` is dealt row ``i`` in order (dealer's up and hole card, the player's two
    cards, then each card drawn, the player's hits before the dealer's), as
    gymnasium's ``Blackjack-v1`` deals them. A ValueError if an episode needs more
    than ``k`` cards.
    """
    flat = np.asarray(_policy(pi)).ravel()
    episodes = _checks.positive_int("episodes", episodes)
    return _simulate(np.random.default_rng(seed), flat, episodes, cards=cards)


def _checkpoints(episodes, checkpoints) -> list[int]:
    episodes = _checks.positive_int("episodes", episodes)
    marks = sorted({episodes, *(checkpoints or ())})
    if marks[0] < 1 or marks[-1] > episodes:
        raise ValueError(f"checkpoints must lie in 1 .. {episodes}, got {checkpoints}")
    return marks


def _chunks(marks, size):
    """Batch sizes that reach every checkpoint exactly; ``(size, mark or None)``."""
    done = 0
    for mark in marks:
        while done < mark:
            step = min(size, mark - done)
            done += step
            yield step, mark if done == mark else None


def _columns(episode, state, action, reward):
    """The flat decisions of :func:`_simulate` as (T, episodes) arrays for
    :func:`rlnotes.learn.mc.visit_returns`: the states, the final reward after the
    last decision (0 before it) and the steps that have a return (all)."""
    lengths = np.bincount(episode, minlength=len(reward))
    order = np.argsort(episode, kind="stable")  # each episode's decisions in order
    t = np.empty(len(episode), dtype=int)
    t[order] = np.arange(len(episode)) - np.repeat(
        np.cumsum(lengths) - lengths, lengths
    )
    shape = (int(lengths.max()), len(reward))
    states, rewards, ok = np.zeros(shape, int), np.zeros(shape), np.zeros(shape, bool)
    states[t, episode], ok[t, episode] = state, True
    rewards[lengths - 1, np.arange(len(reward))] = reward
    return states, rewards, ok


def mc_prediction(
    pi, episodes: int, seed: int | None = None, checkpoints=()
) -> dict[int, np.ndarray]:
    """First-visit Monte Carlo prediction of ``V_pi`` with sample means.

    No state repeats within a blackjack episode, so first-visit and every-visit MC
    coincide, and every state of an episode is followed by the same return, the
    final reward (:func:`rlnotes.learn.mc.visit_returns` with ``gamma = 1``). Episodes
    are simulated 100 000 at a time (sample means do not depend on the order).
    Returns ``{n: V after n episodes}`` for each checkpoint and for ``episodes``, of
    shape (2, 10, 10); states never visited are ``nan``.
    """
    flat = np.asarray(_policy(pi)).ravel()
    marks = _checkpoints(episodes, checkpoints)
    rng = np.random.default_rng(seed)
    total, count, out = np.zeros(200), np.zeros(200), {}
    for size, mark in _chunks(marks, 100_000):
        _, s, G, _ = visit_returns(*_columns(*_simulate(rng, flat, size)), 1.0)
        total += np.bincount(s, G, minlength=200)
        count += np.bincount(s, minlength=200)
        if mark is not None:
            with np.errstate(invalid="ignore", divide="ignore"):
                out[mark] = (total / count).reshape(SHAPE)
    return out


def _improve(episodes, total, N, pi, out, mark) -> np.ndarray:
    """Add a batch of episodes to the return sums ``total`` and counts ``N`` (in
    place), and return the policy greedy in the new means (ties keep ``pi``'s
    action); at a checkpoint ``mark``, record ``(Q, pi, N)`` in ``out``."""
    ep, s, a, reward = episodes
    total += np.bincount(2 * s + a, reward[ep], minlength=400)
    N += np.bincount(2 * s + a, minlength=400)
    return _greedy(total, N, pi, out, mark)


def _greedy(total, N, pi, out, mark) -> np.ndarray:
    """The policy greedy in ``Q = total / N`` (0 where ``N = 0``; ties keep ``pi``'s
    action); at a checkpoint ``mark``, record ``(Q, pi, N)`` in ``out``."""
    Q = np.divide(total, N, out=np.zeros(400), where=N > 0).reshape(200, 2)
    pi = np.where(
        Q[:, HIT] > Q[:, STICK], HIT, np.where(Q[:, HIT] < Q[:, STICK], STICK, pi)
    )
    if mark is not None:
        out[mark] = (
            Q.reshape(SHAPE + (2,)),
            pi.reshape(SHAPE).copy(),
            N.reshape(SHAPE + (2,)).copy(),
        )
    return pi


def mc_es(
    episodes: int, seed: int | None = None, pi0=None, batch: int = 1000, checkpoints=()
) -> dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Monte Carlo with exploring starts (S&B section 5.3) on blackjack.

    Each episode starts in a state and action drawn uniformly from the 200 x 2, then
    follows the greedy policy; every pair visited moves ``Q`` to the mean of all its
    returns so far, and the policy becomes greedy in ``Q`` (a tie keeps the current
    action). S&B improve the policy after every episode; here the episodes run
    ``batch`` at a time with the policy held fixed within a batch (``batch=1`` is
    S&B's algorithm). ``pi0`` defaults to :func:`stick_on` ``(20)``. Returns
    ``{n: (Q, pi, N)}`` after ``n`` episodes for each checkpoint and for
    ``episodes``: ``Q`` and the visit counts ``N`` of shape (2, 10, 10, 2), the greedy
    policy of shape (2, 10, 10).
    """
    pi = np.asarray(_policy(stick_on(20) if pi0 is None else pi0)).ravel()
    marks = _checkpoints(episodes, checkpoints)
    batch = _checks.positive_int("batch", batch)
    rng = np.random.default_rng(seed)
    total, N, out = np.zeros(400), np.zeros(400), {}
    for size, mark in _chunks(marks, batch):
        starts = rng.integers((0, 12, 1, 0), (2, 22, 11, 2), (size, 4))
        pi = _improve(_simulate(rng, pi, size, starts), total, N, pi, out, mark)
    return out


def mc_control(
    episodes: int,
    seed: int | None = None,
    epsilon=0.1,
    batch: int = 1000,
    checkpoints=(),
) -> dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """On-policy first-visit MC control with an epsilon-greedy policy (S&B 5.4).

    Episodes start from the deal (no exploring starts) and follow the
    epsilon-greedy policy around the greedy policy in ``Q``; ``Q`` is the mean of
    the returns after each visited pair. ``epsilon`` is a number, or ``"glie"`` for
    the schedule ``epsilon_k = 1 / k`` over episodes ``k = 1, 2, ...``. As in
    :func:`mc_es`, the episodes run ``batch`` at a time with the policy fixed within
    a batch, and the result is ``{n: (Q, greedy pi, N)}``.
    """
    glie = isinstance(epsilon, str)
    if glie and epsilon != "glie":
        raise ValueError(
            f"epsilon must be a number in [0, 1] or 'glie', got {epsilon!r}"
        )
    if not glie:
        epsilon = _checks.unit_interval("epsilon", epsilon)
    marks = _checkpoints(episodes, checkpoints)
    batch = _checks.positive_int("batch", batch)
    rng = np.random.default_rng(seed)
    pi = np.asarray(stick_on(20)).ravel()
    total, N, out, done = np.zeros(400), np.zeros(400), {}, 0
    for size, mark in _chunks(marks, batch):
        k = np.arange(done + 1, done + size + 1)
        eps = 1.0 / k if glie else np.full(size, epsilon)
        batch_ = _simulate(rng, pi, size, epsilon=eps)
        done += size
        pi = _improve(batch_, total, N, pi, out, mark)
    return out


@cache
def _dealer(hand: int, ace: bool) -> tuple[float, ...]:
    """P(dealer ends on 17, 18, 19, 20, 21, bust) from a hand (hard sum, any ace)."""
    value = _value(hand, ace)
    if hand > 21:
        return (0.0,) * 5 + (1.0,)
    if value >= 17:
        return tuple(float(value == v) for v in range(17, 22)) + (0.0,)
    out = np.zeros(6)
    for c, p in _P_CARD.items():
        out += p * np.array(_dealer(hand + c, ace or c == 1))
    return tuple(out.tolist())


def _stick(player: int, up: int) -> float:
    """The expected reward of sticking on ``player`` (no natural) against ``up``."""
    final = np.zeros(6)
    for hole, p in _P_CARD.items():
        final += p * np.array(_dealer(up + hole, up == 1 or hole == 1))
    win = final[5] + sum(final[v - 17] for v in range(17, 22) if v < player)
    lose = sum(final[v - 17] for v in range(17, 22) if v > player)
    return float(win - lose)


@dataclass(frozen=True)
class Exact:
    """The exact solution: ``V`` and ``Q`` on the 200 states (no natural), the
    (greedy) policy ``pi``, and ``V_visits``: what first-visit MC averages to,
    ``V`` with the naturals dealt into (21, usable ace) mixed in."""

    V: np.ndarray
    Q: np.ndarray
    pi: np.ndarray
    V_visits: np.ndarray


def exact(pi=None) -> Exact:
    """The infinite-deck game solved by dynamic programming.

    With ``pi`` (an array of shape (2, 10, 10)): its values ``V_pi`` and ``Q_pi``;
    without: the optimal ``V_*``, ``Q_*`` and a greedy ``pi_*`` (ties: stick). Hitting
    raises the hard sum, so one backward pass over the sums is exact: first the
    hands without a usable ace from 21 down to 12, then those with one.
    """
    rules = None if pi is None else np.asarray(_policy(pi))
    Q = np.zeros(SHAPE + (2,))
    V = np.zeros(SHAPE)

    def value(hand, ace, d):  # of the hand after a hit
        if hand > 21:
            return -1.0
        return V[int(ace and hand <= 11), _value(hand, ace) - 12, d]

    for usable in (0, 1):
        for total in range(21, 11, -1):
            hand = total - 10 if usable else total
            for d in range(10):
                Q[usable, total - 12, d, STICK] = _stick(total, d + 1)
                Q[usable, total - 12, d, HIT] = sum(
                    p * value(hand + c, bool(usable) or c == 1, d)
                    for c, p in _P_CARD.items()
                )
                q = Q[usable, total - 12, d]
                if rules is None:
                    a = HIT if q[HIT] > q[STICK] else STICK
                else:
                    a = rules[usable, total - 12, d]
                V[usable, total - 12, d] = q[a]
    best = np.where(Q[..., HIT] > Q[..., STICK], HIT, STICK)
    policy = best if rules is None else rules
    return Exact(V, Q, policy, _visit_values(V, policy))


def _visit_values(V, pi) -> np.ndarray:
    """``V`` with (21, usable ace) replaced by the visit-weighted mean of naturals
    (dealt, value ``1 - P(dealer natural)``) and other arrivals (value ``V``)."""
    out = V.copy()
    for d in range(10):
        # probability mass of the player's hands (hard sum, ace) before each decision
        mass = np.zeros((32, 2))
        natural = 2 * _P_CARD[1] * _P_CARD[10]
        for c0, p0 in _P_CARD.items():
            for c1, p1 in _P_CARD.items():
                if {c0, c1} != {1, 10}:
                    mass[c0 + c1, int(c0 == 1 or c1 == 1)] += p0 * p1
        arrivals = 0.0
        for hand in range(2, 22):
            for ace in (0, 1):
                m, total = mass[hand, ace], _value(hand, bool(ace))
                if m == 0:
                    continue
                usable = int(ace and hand <= 11)
                if total == 21 and usable:
                    arrivals += m
                if total >= 12 and pi[usable, total - 12, d] == STICK:
                    continue
                for c, p in _P_CARD.items():
                    if hand + c <= 21:
                        mass[hand + c, int(ace or c == 1)] += m * p
        up_natural = _P_CARD[10] if d == 0 else _P_CARD[1] if d == 9 else 0.0
        v_natural = 1.0 - up_natural  # the player's natural wins unless the dealer's
        if pi[1, 9, d] == HIT:
            v_natural = V[1, 9, d]  # hitting a natural forfeits it
        out[1, 9, d] = (natural * v_natural + arrivals * V[1, 9, d]) / (
            natural + arrivals
        )
    return out


def gymnasium_episode(env, pi, start=None, action=None):
    """One episode of gymnasium's ``Blackjack-v1`` (``sab=True``) under ``pi``.

    ``env`` is the unwrapped environment; ``start = (ace, sum, dealer)`` with
    ``action`` is an exploring start, realised by setting the environment's hands
    (``env.player``, ``env.dealer``) after ``reset``: a usable ace with sum ``s`` is
    ``[1, s - 11]`` (``[1, 5, 5]`` for 21, not a natural), otherwise ``[10, s - 10]``
    (``[10, 9, 2]`` for 21). Below 12 the player hits. Returns what :func:`play`
    returns for one episode: the decision states and the final reward.
    """
    rules = _policy(pi)
    obs, _ = env.reset()
    if start is not None:
        usable, total, up = start
        if usable:
            env.player = [1, total - 11] if total < 21 else [1, 5, 5]
        else:
            env.player = [10, total - 10] if total < 21 else [10, 9, 2]
        env.dealer[0] = up
        obs = (total, up, usable)
    visited, reward, terminated = [], 0.0, False
    while obs[0] < 12:
        obs, reward, terminated, *_ = env.step(HIT)
    while not terminated:
        total, up, usable = obs
        visited.append((int(usable), total - 12, up - 1))
        a = action if action is not None and len(visited) == 1 else None
        a = rules[usable][total - 12][up - 1] if a is None else a
        obs, reward, terminated, *_ = env.step(a)
    return visited, int(reward)


def play_random(episodes: int, seed=None, start=None):
    """Play ``episodes`` episodes of the uniformly random policy (the behaviour
    policy of S&B Example 5.4): at every decision stick or hit with probability 1/2.

    ``start = (usable ace, sum, dealer card)``, e.g. ``(1, 13, 2)``, starts every
    episode in that state (the dealer's hole card is dealt as usual); ``None``
    deals the cards. ``seed`` is an int, ``None`` or a ``numpy.random.Generator``
    (which is used, and advanced, as it is). Returns what :func:`play` returns:
    ``(episode, state, action, reward)``, the decisions in the order of their
    round (every episode's first decision, then every second one, ...).

    >>> ep, s, a, r = play_random(3, seed=0, start=(1, 13, 2))
    >>> s[:3].tolist()  # every episode starts in 100 * 1 + 10 * (13 - 12) + 2 - 1
    [111, 111, 111]
    """
    episodes = _checks.positive_int("episodes", episodes)
    rng = np.random.default_rng(seed)
    starts = None
    if start is not None:
        try:
            usable, total, up = (int(x) for x in start)
        except (TypeError, ValueError):
            raise TypeError(
                f"start must be (usable ace, sum, dealer card), got {start!r}"
            ) from None
        if usable not in (0, 1) or not 12 <= total <= 21 or not 1 <= up <= 10:
            raise ValueError(
                "start must be (usable ace 0/1, sum 12..21, dealer card 1..10), "
                f"got {start!r}"
            )
        starts = np.tile([usable, total, up, STICK], (episodes, 1))
    pi = np.full(200, STICK)  # overridden: every action is random (epsilon = 1)
    return _simulate(rng, pi, episodes, starts, epsilon=np.ones(episodes))


def off_policy_mc_control(
    episodes: int, seed: int | None = None, batch: int = 1000, checkpoints=()
) -> dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Off-policy every-visit MC control with weighted IS (S&B section 5.7).

    The behaviour policy ``b`` hits or sticks with probability 1/2 from the deal
    (:func:`play_random`); the target policy ``pi`` is greedy in ``Q`` (a tie keeps
    the current action). Backwards through each episode, ``W`` starts at 1:
    ``C(S_t, A_t) += W``, ``Q(S_t, A_t) += W / C (G - Q)``; the loop stops after a
    step whose action is not ``pi(S_t)``; otherwise ``W *= 1 / b(A_t | S_t) = 2``.
    Episodes run ``batch`` at a time with ``pi`` fixed within a batch (its greedy
    actions and the check ``A_t = pi(S_t)``); ``Q`` is the ``C``-weighted mean of
    all weighted returns, whatever the order. Returns ``{n: (Q, pi, C)}`` as
    :func:`mc_control` does (``C`` in place of the counts).

    >>> out = off_policy_mc_control(2000, seed=0)
    >>> Q, pi, C = out[2000]
    >>> Q.shape, pi.shape, bool((C >= 0).all())
    ((2, 10, 10, 2), (2, 10, 10), True)
    """
    marks = _checkpoints(episodes, [int(c) for c in checkpoints])
    batch = _checks.positive_int("batch", batch)
    rng = np.random.default_rng(seed)
    pi = np.asarray(stick_on(20)).ravel()
    WG, C, out = np.zeros(400), np.zeros(400), {}
    for size, mark in _chunks(marks, batch):
        ep, s, a, reward = play_random(size, rng)
        order = np.argsort(ep, kind="stable")  # by episode, in time order
        ep, s, a = ep[order], s[order], a[order]
        length = np.bincount(ep, minlength=size)
        first = np.cumsum(length) - length
        t = np.arange(len(ep)) - first[ep]
        # the last step whose action pi would not take: updates stop there
        miss = np.full(size, -1)
        np.maximum.at(miss, ep, np.where(a != pi[s], t, -1))
        use = t >= miss[ep]
        W = 2.0 ** (length[ep] - 1 - t)
        key = 2 * s[use] + a[use]
        WG += np.bincount(key, W[use] * reward[ep[use]], minlength=400)
        C += np.bincount(key, W[use], minlength=400)
        pi = _greedy(WG, C, pi, out, mark)
    return out
