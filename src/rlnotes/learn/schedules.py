"""Exploration schedules: epsilon as a function of the number of finished episodes.

A schedule is a callable ``schedule(episode) -> epsilon`` where ``episode`` counts the
episodes the agent has finished (0 during the first one). The agents advance it once
per episode, when ``learn`` sees a terminal transition or the run loop reports a
truncation through ``end_episode()``; evaluation (``learn=False``) does not advance it.

The lecture's maze code meant a linear decay ``epsilon = 1 - 0.01 * episode`` but
wrote ``if (e_dec * steps) > random.uniform(0, 1)`` with ``e_dec = -0.01``: the left
side is never positive, so the agent never explores (and ``e_start`` is unused).
``LinearDecay(start=1.0, end=0.0, steps=100)`` is what it meant.
"""

from __future__ import annotations

from dataclasses import dataclass
from numbers import Real

from .. import _checks


def _probability(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, Real):
        raise TypeError(f"{name} must be a real number, got {value!r}")
    if not 0.0 <= value <= 1.0:
        raise ValueError(f"{name} must be in [0, 1], got {value}")
    return float(value)


@dataclass(frozen=True)
class Constant:
    """``epsilon = value`` in every episode."""

    value: float

    def __post_init__(self):
        object.__setattr__(self, "value", _probability("epsilon", self.value))

    def __call__(self, episode: int) -> float:
        return self.value


@dataclass(frozen=True)
class LinearDecay:
    """From ``start`` to ``end`` linearly over ``steps`` episodes, then ``end``."""

    start: float
    end: float
    steps: int

    def __post_init__(self):
        object.__setattr__(self, "start", _probability("start", self.start))
        object.__setattr__(self, "end", _probability("end", self.end))
        object.__setattr__(self, "steps", _checks.positive_int("steps", self.steps))

    def __call__(self, episode: int) -> float:
        fraction = min(episode / self.steps, 1.0)
        return self.start + fraction * (self.end - self.start)


@dataclass(frozen=True)
class ExponentialDecay:
    """``epsilon = max(end, start * decay**episode)``."""

    start: float
    decay: float
    end: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "start", _probability("start", self.start))
        object.__setattr__(self, "end", _probability("end", self.end))
        decay = _probability("decay", self.decay)
        if decay == 0.0:
            raise ValueError("decay must be in (0, 1], got 0.0")
        object.__setattr__(self, "decay", decay)

    def __call__(self, episode: int) -> float:
        return max(self.end, self.start * self.decay**episode)


def as_schedule(epsilon) -> Constant | LinearDecay | ExponentialDecay:
    """A number becomes ``Constant(epsilon)``; a schedule is returned as it is."""
    if isinstance(epsilon, Constant | LinearDecay | ExponentialDecay):
        return epsilon
    if callable(epsilon):
        raise TypeError(
            "epsilon must be a number in [0, 1] or a schedule from "
            "rlnotes.learn.schedules "
            f"(Constant, LinearDecay, ExponentialDecay), got {epsilon!r}"
        )
    return Constant(epsilon)
