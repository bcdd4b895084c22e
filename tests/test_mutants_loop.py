"""Behaviour of rlnotes.loop that the mutation run (scripts/mutate.py) found
unchecked, and the env check added for scripts/badinput.py."""

import gymnasium as gym
import pytest

import rlnotes as rl

from test_loop import RIGHT, Scripted


class ResetOnly:
    def reset(self, seed=None):
        return 0, {}


class StepOnly:
    def step(self, action):
        return 0, 0.0, True, False, {}


@pytest.mark.parametrize("env", [object(), ResetOnly(), StepOnly(), None])
def test_run_episodes_names_an_env_without_reset_and_step(env):
    with pytest.raises(TypeError, match=r"env must be a gymnasium environment"):
        rl.run_episodes(Scripted(RIGHT), env, 1)


def test_run_episodes_takes_any_env_with_reset_and_step():
    class Both(ResetOnly, StepOnly):
        pass

    frame = rl.run_episodes(Scripted(0), Both(), 2)
    assert frame["steps"].tolist() == [1, 1] and frame["terminated"].all()
    walk = gym.make("rlnotes/RandomWalk-v0")
    assert rl.run_episodes(Scripted(RIGHT), walk, 1)["steps"][0] == 3
