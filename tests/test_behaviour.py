"""Behaviour that, before these tests, only a notebook's printed output checked.

Issue 10 lists code mutants that survived every unit test. Each test below names the
mutant it kills; each was applied by hand and seen to fail the test.
"""

import gymnasium as gym
import numpy as np
import pytest

import rlnotes as rl
from rlnotes import agents as A
from rlnotes.learn.mc import mc_prediction
from rlnotes.learn.td import td0_prediction
from rlnotes.mdp.policies import greedy_actions

# --------------------------------------------------------------------------------
# Seeding in mc_prediction / td0_prediction (and run_episodes, same contract):
# env.reset(seed=seed) on the first episode only, so every later episode continues
# the environment's seeded stream.


class RecordResets(gym.Wrapper):
    """Records the ``seed`` of every ``reset`` and the start state it returned."""

    def __init__(self, env):
        super().__init__(env)
        self.seeds, self.starts = [], []

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        self.seeds.append(seed)
        self.starts.append(obs)
        return obs, info


def random_start_walk():
    """The random walk, started uniformly in A..E: the env itself is random."""
    return rl.envs.MDPEnv(rl.examples.random_walk())


RIGHT = np.tile([0.0, 1.0], (7, 1))  # deterministic: all randomness is the env's
UNIFORM = np.full((7, 2), 0.5)


def run(method, env, policy, episodes, seed):
    if method == "mc":
        return mc_prediction(env, policy, episodes, gamma=1.0, seed=seed, history=True)
    if method == "td":
        return td0_prediction(
            env, policy, episodes, alpha=0.1, gamma=1.0, seed=seed, history=True
        )
    agent = A.QLearningAgent(0.1, 1.0, n_actions=2, epsilon=0.5, seed=seed)
    return rl.run_episodes(agent, env, episodes, seed=seed).to_numpy()


@pytest.mark.parametrize("method", ["mc", "td", "run_episodes"])
def test_only_the_first_reset_is_seeded_and_the_stream_continues(method):
    # Kills `seed if i == 0 else None` -> `seed` (every episode re-seeded: all
    # episodes start alike), -> `None` and -> `seed if i == 1 else None`.
    env = RecordResets(random_start_walk())
    run(method, env, RIGHT, 40, seed=7)
    assert env.seeds == [7] + [None] * 39
    assert len(set(env.starts)) == 5  # the later episodes draw new starts


@pytest.mark.parametrize("method", ["mc", "td", "run_episodes"])
def test_a_seeded_run_does_not_depend_on_the_envs_past(method):
    # Kills the mutants where the first episode is not seeded (`seed` -> `None`,
    # `i == 0` -> `i != 0`/`i == 1`): the result would then depend on where the
    # environment's generator was left by earlier use.
    env = random_start_walk()
    first = run(method, env, UNIFORM, 30, seed=11)
    env.reset(seed=999)
    for _ in range(3):
        env.reset()  # each draws from the env's generator
    again = run(method, env, UNIFORM, 30, seed=11)
    np.testing.assert_array_equal(first, again)
    fresh = run(method, random_start_walk(), UNIFORM, 30, seed=11)
    np.testing.assert_array_equal(first, fresh)
    assert not np.array_equal(first, run(method, env, UNIFORM, 30, seed=12))


# --------------------------------------------------------------------------------
# dp.policy_iteration: exactly max_iterations evaluations are allowed


def stay_or_go(gamma=0.9):
    """A: "stay" (reward 1, V = 10 at gamma 0.9) or "go" to the terminal B (reward 5).

    From the uniform policy, V(A) = 3 / 0.55 ~ 5.45 makes "stay" (5.9) beat "go" (5);
    evaluating "stay" then gives a stable policy: two evaluations in all.
    """
    P = np.zeros((2, 2, 2))
    P[0, 0, 0] = P[0, 1, 1] = 1.0
    P[1, :, 1] = 1.0
    return rl.MDP(
        P, [[1.0, 5.0], [0.0, 0.0]], gamma, ["A", "B"], ["stay", "go"],
        terminal=[False, True],
    )  # fmt: skip


def test_policy_iteration_max_iterations_boundary():
    # Kills `range(1, max_iterations + 1)` -> `range(1, max_iterations)` (the last
    # allowed evaluation lost) and -> `range(1, max_iterations + 2)` (one too many),
    # and `range(1, ...)` -> `range(0, ...)` (iterations miscounted).
    mdp = stay_or_go()
    result = rl.dp.policy_iteration(mdp)
    assert result.iterations == 2
    np.testing.assert_allclose(result.V, [10.0, 0.0])
    exact = rl.dp.policy_iteration(mdp, max_iterations=2)
    assert exact.iterations == 2
    np.testing.assert_array_equal(exact.policy, [[1.0, 0.0], [1.0, 0.0]])
    with pytest.raises(ValueError, match="did not stabilise in 1 steps"):
        rl.dp.policy_iteration(mdp, max_iterations=1)
    # Starting from the optimal policy one evaluation suffices.
    stay = rl.deterministic_policy(mdp, ["stay", "stay"])
    assert rl.dp.policy_iteration(mdp, stay, max_iterations=1).iterations == 1
    with pytest.raises(ValueError, match="max_iterations"):
        rl.dp.policy_iteration(mdp, max_iterations=0)


# --------------------------------------------------------------------------------
# dp._proper_greedy: with gamma < 1 ties go to the lowest action index


def tie_towards_terminal(gamma):
    """From S, "detour" (index 0) reaches the terminal T via D, "direct" (1) at once;
    both pay 1 on leaving S and nothing after, so Q(S, .) ties for every gamma."""
    P = np.zeros((3, 2, 3))
    P[0, 0, 1] = 1.0  # S, detour -> D
    P[0, 1, 2] = 1.0  # S, direct -> T
    P[1, :, 2] = 1.0  # D -> T
    P[2, :, 2] = 1.0  # T absorbing
    R = [[1.0, 1.0], [0.0, 0.0], [0.0, 0.0]]
    return rl.MDP(
        P, R, gamma, ["S", "D", "T"], ["detour", "direct"],
        terminal=[False, False, True],
    )  # fmt: skip


def test_ties_with_gamma_below_one_go_to_the_lowest_index():
    # Kills removing `if mdp.gamma < 1.0: return pi` in _proper_greedy (or `<` ->
    # `>`/`!=`): the terminal-seeking tie-break is for gamma = 1 only; with gamma < 1
    # a greedy policy ties to the lowest index, as policy_improvement documents.
    # (policy_iteration returns its own stable policy, not _proper_greedy's.)
    solve = rl.dp.value_iteration
    low = solve(tie_towards_terminal(0.9))
    np.testing.assert_allclose(low.Q[0], [1.0, 1.0])
    assert low.policy[0].tolist() == [1.0, 0.0]  # "detour", the lowest index
    # With gamma = 1 the same tie is broken towards the terminal state.
    one = solve(tie_towards_terminal(1.0))
    assert one.policy[0].tolist() == [0.0, 1.0]


# --------------------------------------------------------------------------------
# ShortestPathMemoryAgent when dcol == 0


def test_shortest_path_agent_on_the_goal_column_and_at_the_goal():
    # Kills `if dcol:` -> `if True:`/`if dcol >= 0`/`if dcol <= 0` (dcol == 0 would
    # return RIGHT or LEFT) and -> `if not dcol`.
    agent = A.ShortestPathMemoryAgent(seed=0)
    agent.learn((2, 1), A.RIGHT, 1.0, (2, 2), True)
    assert agent.predict((2, 1)) == A.RIGHT  # same row: along the columns
    assert agent.predict((2, 4)) == A.LEFT
    assert agent.predict((0, 2)) == A.DOWN  # same column, goal below
    assert agent.predict((4, 2)) == A.UP
    # On the goal itself (drow == dcol == 0) it has nowhere to go: a random action,
    # drawn from its own generator.
    at_goal = [agent.predict((2, 2)) for _ in range(40)]
    assert set(at_goal) == {A.UP, A.DOWN, A.RIGHT, A.LEFT}
    again = A.ShortestPathMemoryAgent(seed=0)
    again.learn((2, 1), A.RIGHT, 1.0, (2, 2), True)
    for s in [(2, 1), (2, 4), (0, 2), (4, 2)]:
        again.predict(s)
    assert [again.predict((2, 2)) for _ in range(40)] == at_goal


# --------------------------------------------------------------------------------
# policies.greedy_actions: ties within 1e-9 relative to the largest |Q|


def two_by_two():
    P = np.zeros((2, 2, 2))
    P[:, :, 0] = 1.0
    return rl.MDP(P, np.zeros((2, 2)), 0.9)


def test_greedy_ties_are_relative_at_large_magnitude():
    # Kills `1e-9 * max(1.0, |best|.max())` -> `1e-9` (absolute tolerance only),
    # -> `max(1.0, best.max())` (sign lost), and a changed constant (1e-8, 1e-10).
    mdp = two_by_two()
    big = 1e6  # tolerance 1e-9 * 1e6 = 1e-3
    ties = greedy_actions(mdp, [[big, big - 5e-4], [0.5, 0.5 - 5e-4]])
    assert ties.tolist() == [[True, True], [True, True]]
    apart = greedy_actions(mdp, [[big, big - 2e-3], [0.5, 0.5 - 2e-3]])
    assert apart.tolist() == [[True, False], [True, False]]
    negative = greedy_actions(mdp, [[-big, -big - 5e-4], [-big - 2e-3, -big]])
    assert negative.tolist() == [[True, True], [False, True]]
    # At magnitude <= 1 the tolerance is 1e-9 absolute.
    small = greedy_actions(mdp, [[0.5, 0.5 - 5e-10], [0.5, 0.5 - 5e-9]])
    assert small.tolist() == [[True, True], [True, False]]
    # Exactly equal values always tie (`>=`, not `>`).
    assert greedy_actions(mdp, [[3.0, 3.0], [0.0, 0.0]]).all()
    pi = rl.policies.greedy_from_q(mdp, [[big - 5e-4, big], [0.0, 1.0]])
    assert pi.tolist() == [[1.0, 0.0], [0.0, 1.0]]  # tie -> lowest index
