"""Behaviour of rlnotes.dp that the mutation run (scripts/mutate.py) found unchecked."""

import numpy as np
import pytest

from rlnotes import dp, examples


@pytest.mark.parametrize(
    "solve",
    [dp.value_iteration, dp.policy_iteration, dp.modified_policy_iteration],
    ids=lambda f: f.__name__,
)
def test_results_are_read_only(solve):
    """A DPResult is frozen and so are its arrays: a caller cannot change V*, Q*
    or the policy that another cell or a cached result shares."""
    result = solve(examples.gridworld_5x5(0.9))
    for name in ("V", "Q", "policy"):
        array = getattr(result, name)
        assert not array.flags.writeable, name
        with pytest.raises(ValueError, match="read-only"):
            array[...] = np.zeros_like(array)
