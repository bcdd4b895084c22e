"""Behaviour of rlnotes.schedules that the mutation run (scripts/mutate.py) found
unchecked: the closed interval [0, 1] of every probability, bools refused, the
default end of an exponential decay, decay = 1 allowed, and what as_schedule keeps."""

import numpy as np
import pytest

from rlnotes import schedules as S


@pytest.mark.parametrize("value", [0.0, 1.0, 0.5, np.float64(0.25), 1])
def test_probabilities_take_the_closed_unit_interval(value):
    assert S.Constant(value)(0) == float(value)
    assert isinstance(S.Constant(value).value, float)
    linear = S.LinearDecay(start=value, end=value, steps=1)
    assert linear(0) == float(value)


@pytest.mark.parametrize("value", [-1e-12, 1.0 + 1e-12, 1.5, 2.0, -1.0])
def test_probabilities_outside_the_unit_interval_are_refused(value):
    # Anchored: each message starts with the argument's own name.
    with pytest.raises(ValueError, match=r"^epsilon must be in \[0, 1\]"):
        S.Constant(value)
    with pytest.raises(ValueError, match=r"^start must be in \[0, 1\]"):
        S.LinearDecay(start=value, end=0.5, steps=3)
    with pytest.raises(ValueError, match=r"^end must be in \[0, 1\]"):
        S.LinearDecay(start=0.5, end=value, steps=3)
    with pytest.raises(ValueError, match=r"^start must be in \[0, 1\]"):
        S.ExponentialDecay(start=value, decay=0.5)
    with pytest.raises(ValueError, match=r"^end must be in \[0, 1\]"):
        S.ExponentialDecay(start=0.5, decay=0.5, end=value)
    with pytest.raises(ValueError, match=r"^decay must be in \[0, 1\]"):
        S.ExponentialDecay(start=0.5, decay=value + 1.0 if value > 0 else value)


def test_steps_message_names_steps():
    with pytest.raises(ValueError, match=r"^steps must be >= 1"):
        S.LinearDecay(start=0.5, end=0.1, steps=0)


def test_fields_are_stored_converted():
    """The checked values are what the schedule keeps: floats (and an int steps),
    whatever numeric type was given."""
    c = S.Constant(1)
    assert type(c.value) is float
    linear = S.LinearDecay(start=1, end=0, steps=np.int64(4))
    assert (type(linear.start), type(linear.end), type(linear.steps)) == (
        float,
        float,
        int,
    )
    exp = S.ExponentialDecay(start=1, decay=np.float32(0.5), end=0)
    assert (type(exp.start), type(exp.end), type(exp.decay)) == (float, float, float)


@pytest.mark.parametrize("value", [True, False, np.True_])
def test_bools_are_not_probabilities(value):
    with pytest.raises(TypeError, match="epsilon must be a real number"):
        S.Constant(value)


def test_exponential_decay_defaults_to_end_zero_and_allows_decay_one():
    assert S.ExponentialDecay(start=1.0, decay=0.5)(10) == 0.5**10
    assert S.ExponentialDecay(start=0.3, decay=1.0)(1000) == 0.3
    with pytest.raises(ValueError, match=r"decay must be in \[0, 1\]"):
        S.ExponentialDecay(start=1.0, decay=1.5)


def test_linear_decay_between_and_after_its_steps():
    linear = S.LinearDecay(start=0.9, end=0.1, steps=4)
    assert [linear(k) for k in range(6)] == pytest.approx(
        [0.9, 0.7, 0.5, 0.3, 0.1, 0.1]
    )
    rising = S.LinearDecay(start=0.0, end=1.0, steps=2)
    assert [rising(k) for k in (0, 1, 2, 3)] == [0.0, 0.5, 1.0, 1.0]


def test_as_schedule_returns_schedules_as_they_are_and_wraps_numbers():
    for schedule in (
        S.Constant(0.2),
        S.LinearDecay(1.0, 0.0, 10),
        S.ExponentialDecay(1.0, 0.9),
    ):
        assert S.as_schedule(schedule) is schedule
    wrapped = S.as_schedule(0.3)
    assert isinstance(wrapped, S.Constant) and wrapped(7) == 0.3
    with pytest.raises(TypeError, match="schedule from rlnotes.schedules"):
        S.as_schedule(lambda k: 0.1)
    with pytest.raises(TypeError, match="epsilon must be a real number"):
        S.as_schedule("0.1")
