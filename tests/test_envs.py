"""The gymnasium environments (rlnotes.envs) sample exactly the MDPs they wrap."""

import subprocess
import sys
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import rlnotes as rl
from catalog import GRID_EXAMPLES
from rlnotes import dp, envs, examples
from rlnotes.envs import environments

LECTURE_PRINT = """\
[[2 0 0 0 0]
 [0 1 1 1 0]
 [0 1 0 1 0]
 [0 1 0 1 0]
 [0 0 0 1 3]]
"""


def run(env, actions, seed=0):
    """Reset with ``seed`` and take ``actions``; the list of step results."""
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, r, terminated, truncated, _ = env.step(a)
        out.append((obs, r, terminated, truncated))
        if terminated or truncated:
            break
    return out


# --- gymnasium's checker ------------------------------------------------------------


@pytest.mark.parametrize("env_id", sorted(envs.ENV_IDS))
def test_registered_envs_pass_the_env_checker(env_id):
    env = gymnasium.make(env_id)
    assert env.spec.id == env_id
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # gymnasium's warnings are failures too
        check_env(env.unwrapped)  # also makes and renders every declared render mode
    env.close()


@pytest.mark.parametrize("make", GRID_EXAMPLES)
@pytest.mark.parametrize("cls", [envs.MDPEnv, envs.GridWorldEnv])
def test_envs_of_every_grid_example_pass_the_env_checker(make, cls):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(cls(make()), skip_render_check=True)  # no spec to remake from


FRESH = """
import sys
{first}
assert "rlnotes/Maze-5x5-v0" in gymnasium.registry, "not registered on import"
for heavy in ("matplotlib", "scipy", "pandas", "rlnotes.envs", "rlnotes.mdp.dp"):
    assert heavy not in sys.modules, heavy + " imported by import rlnotes"
assert not any(getattr(f, "rlnotes_hook", 0) for f in sys.meta_path), "import hook"
env = gymnasium.make("rlnotes/Maze-5x5-v0")
assert env.spec.max_episode_steps == 200
assert sorted(rlnotes.envs.ENV_IDS) == sorted(
    k for k in gymnasium.registry if k.startswith("rlnotes/")
)
print("ok")
"""


@pytest.mark.parametrize("gym_first", [False, True])
def test_import_rlnotes_registers_by_string_entry_point(gym_first):
    # A fresh interpreter: `import rlnotes` registers the ids (entry points as
    # strings: rlnotes.envs is imported only when an env is made), before or
    # after gymnasium is imported.
    order = ["import gymnasium", "import rlnotes"]
    code = FRESH.format(first="\n".join(order if gym_first else order[::-1]))
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=False
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"


def test_gymnasium_imports_the_package_for_a_module_qualified_id():
    # gymnasium's own "module:id" form registers without `import rlnotes` first.
    code = (
        "import gymnasium\n"
        "assert 'rlnotes/Maze-5x5-v0' not in gymnasium.registry\n"
        "env = gymnasium.make('rlnotes:rlnotes/Maze-5x5-v0')\n"
        "print(env.spec.id, env.spec.max_episode_steps)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=False
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "rlnotes/Maze-5x5-v0 200"


def test_registration_is_idempotent():
    envs.register_envs()
    envs.register_envs()
    for env_id in envs.ENV_IDS:
        assert env_id in gymnasium.registry
    assert gymnasium.spec("rlnotes/Maze-5x5-v0").max_episode_steps == 200
    assert gymnasium.spec("rlnotes/Assignment-v0").max_episode_steps == 200
    assert gymnasium.spec("rlnotes/WindyGridworld-v0").max_episode_steps == 10_000
    assert gymnasium.spec("rlnotes/RandomWalk-v0").max_episode_steps == 1_000
    assert gymnasium.spec("rlnotes/GridWorld4x3-v0").max_episode_steps == 1_000


# --- sampling is the MDP ------------------------------------------------------------


def test_transition_frequencies_match_P():
    mdp = examples.russell_norvig_4x3()
    s, a = mdp.index((1, 2)), mdp.action_index("up")
    env = envs.MDPEnv(mdp, start=(1, 2))
    env.reset(seed=2024)
    n = 20_000
    counts = np.zeros(mdp.n_states)
    rewards = {}
    for _ in range(n):
        env.reset()
        s1, r, terminated, _, info = env.step(a)
        counts[s1] += 1
        rewards.setdefault(s1, set()).add(r)
        assert info["prob"] == mdp.P[s, a, s1]
        assert terminated == bool(mdp.terminal[s1])
    p = mdp.P[s, a]
    stderr = np.sqrt(p * (1 - p) / n)
    assert np.all(np.abs(counts / n - p) <= 4 * stderr)
    assert {mdp.states[t] for t in np.flatnonzero(counts)} == {(0, 2), (1, 2), (1, 3)}
    # The reward of each sampled transition is r(s, a, s'): -0.04, or -1.04 into -1.
    assert {mdp.states[t]: sorted(r) for t, r in rewards.items()} == {
        (0, 2): [pytest.approx(-0.04)],
        (1, 2): [pytest.approx(-0.04)],
        (1, 3): [pytest.approx(-1.04)],
    }


def test_default_start_is_uniform_over_non_terminal_states():
    mdp = examples.gridworld_4x4()
    env = envs.MDPEnv(mdp)
    env.reset(seed=7)
    starts = np.bincount([env.reset()[0] for _ in range(14_000)], minlength=16)
    assert starts[0] == starts[15] == 0
    p = 1 / 14
    assert np.all(
        np.abs(starts[1:15] / 14_000 - p) <= 4 * np.sqrt(p * (1 - p) / 14_000)
    )


def test_start_distribution():
    mdp = examples.random_walk()
    mu = [0, 0.5, 0, 0, 0, 0.5, 0]
    env = envs.MDPEnv(mdp, start=mu)
    env.reset(seed=1)
    starts = {env.reset()[0] for _ in range(200)}
    assert starts == {1, 5}
    obs, info = env.reset()
    assert info == {"prob": 0.5}


def test_reset_with_a_seed_is_reproducible():
    env = envs.MDPEnv(examples.russell_norvig_4x3(), start=(2, 0))
    actions = [0, 0, 2, 2, 2, 0, 0, 3, 1] * 3
    assert run(env, actions, seed=5) == run(env, actions, seed=5)
    different = [run(env, actions, seed=seed) for seed in range(10)]
    assert len({str(x) for x in different}) > 1
    grid = envs.MDPEnv(examples.gridworld_5x5())
    assert len({grid.reset(seed=seed)[0] for seed in range(50)}) > 10


def test_random_walk_env():
    env = gymnasium.make("rlnotes/RandomWalk-v0")
    assert env.observation_space == gymnasium.spaces.Discrete(7)
    assert env.action_space == gymnasium.spaces.Discrete(2)
    obs, info = env.reset(seed=0)
    assert obs == 3 and info == {"prob": 1.0}  # C
    assert run(env, [1, 1, 1]) == [
        3,
        (4, 0.0, False, False),
        (5, 0.0, False, False),
        (6, 1.0, True, False),
    ]
    assert run(env, [0, 0, 0]) == [
        3,
        (2, 0.0, False, False),
        (1, 0.0, False, False),
        (0, 0.0, True, False),
    ]


def test_windy_gridworld_optimal_episode_takes_15_steps():
    mdp = examples.windy_gridworld()
    pi = np.argmax(dp.value_iteration(mdp).policy, axis=1)
    env = gymnasium.make("rlnotes/WindyGridworld-v0")
    obs, _ = env.reset(seed=0)
    assert obs == (3, 0)
    G, steps, terminated = 0.0, 0, False
    while not terminated:
        obs, r, terminated, truncated, _ = env.step(int(pi[mdp.index(obs)]))
        G, steps = G + r, steps + 1
    assert (obs, steps, G) == ((3, 7), 15, -15.0)


def test_maze_truncates_after_200_steps():
    env = gymnasium.make("rlnotes/Maze-5x5-v0")
    env.reset(seed=0)
    for t in range(1, 201):
        obs, r, terminated, truncated, _ = env.step(0)  # up, into the edge
        assert (obs, r, terminated) == ((0, 0), -0.1, False)
        assert truncated == (t == 200)


def test_maze_reaches_the_target():
    env = gymnasium.make("rlnotes/Maze-5x5-v0")
    down, right = 1, 2
    steps = run(env, [right] * 4 + [down] * 4)
    assert steps[-1] == ((4, 4), 1.0, True, False)
    assert [x[1] for x in steps[1:-1]] == [-0.1] * 7


def test_assignment_env():
    env = gymnasium.make("rlnotes/Assignment-v0")
    assert env.observation_space == gymnasium.spaces.Tuple(
        (gymnasium.spaces.Discrete(10), gymnasium.spaces.Discrete(10))
    )
    down, right = 1, 2
    assert run(env, [right, down]) == [
        (0, 0),
        ((0, 1), 0.0, False, False),
        ((1, 1), -1.0, True, False),
    ]
    assert run(env, [right, right, down, down])[-1] == ((2, 2), 1.0, True, False)


def test_observation_index_option():
    env = gymnasium.make("rlnotes/Maze-5x5-v0", observation="index")
    assert env.observation_space == gymnasium.spaces.Discrete(17)
    obs, _ = env.reset(seed=0)
    assert obs == 0 and isinstance(obs, int)
    with pytest.raises(ValueError, match="observation must be 'cell' or 'index'"):
        envs.MazeEnv(observation="xy")


def test_4x3_env_reward_argument():
    env = gymnasium.make("rlnotes/GridWorld4x3-v0", reward=-0.5)
    assert env.unwrapped.mdp.R[0, 0] == pytest.approx(-0.5)
    assert env.reset(seed=0)[0] == (2, 0)


def test_mdp_env_works_for_gymnasium_mdps_too():
    mdp = rl.MDP.from_gymnasium(gymnasium.make("FrozenLake-v1"), 0.99)
    env = envs.MDPEnv(mdp, start=0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, skip_render_check=True)


# --- rendering ----------------------------------------------------------------------


def test_maze_renders_as_the_lecture_prints_it():
    env = gymnasium.make("rlnotes/Maze-5x5-v0", render_mode="ansi")
    env.reset(seed=0)
    assert env.render() == LECTURE_PRINT
    env.step(1)  # down
    assert env.render().splitlines()[:2] == ["[[0 0 0 0 0]", " [2 1 1 1 0]"]


def test_grid_ansi_render():
    env = envs.GridWorldEnv(examples.russell_norvig_4x3(), render_mode="ansi")
    env.reset(seed=0)
    assert env.render() == "...+\n.#.-\n@...\n"
    env.step(0)
    assert env.render().splitlines()[0] == "(up)"


def test_mdp_env_ansi_render():
    env = envs.MDPEnv(examples.student_mdp(), start="C1", render_mode="ansi")
    env.reset(seed=0)
    assert env.render() == "state 'C1'\n"
    env.step(0)
    assert env.render() == "state 'C2' (after 'Study')\n"


def test_rgb_array_render():
    env = gymnasium.make("rlnotes/Maze-5x5-v0", render_mode="rgb_array")
    env.reset(seed=0)
    image = env.render()
    k = environments.CELL_PIXELS
    assert image.shape == (5 * k, 5 * k, 3) and image.dtype == np.uint8
    centre, colours = k // 2, environments._COLOURS
    assert tuple(image[centre, centre]) == colours["agent"]  # agent at (0, 0)
    assert tuple(image[k + centre, k + centre]) == colours["wall"]  # (1, 1)
    assert tuple(image[4 * k + centre, 4 * k + centre]) == colours["positive"]
    assert tuple(image[4 * k + 2, 2 * k + 2]) == colours["free"]


def test_render_without_mode_warns():
    env = envs.MDPEnv(examples.random_walk(), start="C")
    env.reset(seed=0)
    with pytest.warns(UserWarning, match="without a render_mode"):
        assert env.render() is None


# --- bad use ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("action", "error", "match"),
    [
        (4, ValueError, r"action 4 is out of range; the actions are 0..3"),
        (-1, ValueError, "action -1 is out of range"),
        (1.0, TypeError, "the action must be an integer index"),
        ("up", TypeError, "the action must be an integer index"),
        (True, TypeError, "the action must be an integer index"),
        (None, TypeError, "the action must be an integer index"),
    ],
)
def test_bad_actions_raise(action, error, match):
    env = envs.GridWorldEnv(examples.lecture_maze())
    env.reset(seed=0)
    with pytest.raises(error, match=match):
        env.step(action)


def test_numpy_integer_actions_are_fine():
    env = envs.GridWorldEnv(examples.lecture_maze())
    env.reset(seed=0)
    assert env.step(np.int64(2))[0] == (0, 1)


def test_unavailable_action_raises():
    env = envs.MDPEnv(examples.student_mdp(), start="C1")
    env.reset(seed=0)
    with pytest.raises(
        ValueError, match=r"action 3 \('Sleep'\) is not allowed in state 'C1'"
    ):
        env.step(3)


def test_step_before_reset_and_after_the_end_raise():
    env = envs.MDPEnv(examples.random_walk(), start="A")
    with pytest.raises(RuntimeError, match=r"call reset\(\) before step\(\)"):
        env.step(0)
    env.reset(seed=0)
    assert env.step(0)[2] is True
    with pytest.raises(RuntimeError, match="the episode has ended"):
        env.step(0)
    env.reset()
    assert env.step(1)[0] == 2


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"mdp": examples.student_mrp()}, TypeError, "expected an MDP, got MRP"),
        ({"start": "Nowhere"}, ValueError, "unknown state 'Nowhere'"),
        ({"start": "L"}, ValueError, r"probability on terminal \['L'\]"),
        ({"start": [0.5, 0.5, 0, 0, 0, 0, 0]}, ValueError, "terminal"),
        ({"start": [0, 0.5, 0, 0, 0, 0, 0]}, ValueError, "sums to 0.5"),
        ({"render_mode": "human"}, ValueError, "render_mode must be None or one of"),
        ({"reward": np.zeros((7, 2, 7))}, ValueError, "reward does not average to R"),
        (
            {"reward": np.zeros((7, 2))},
            ValueError,
            r"reward must have shape \(7, 2, 7\)",
        ),
    ],
)
def test_mdp_env_rejects_bad_arguments(kwargs, error, match):
    kwargs = {"mdp": examples.random_walk(), **kwargs}
    with pytest.raises(error, match=match):
        envs.MDPEnv(**kwargs)


def test_grid_world_env_needs_a_grid_mdp():
    with pytest.raises(TypeError, match="GridWorldEnv needs a GridMDP"):
        envs.GridWorldEnv(examples.random_walk())


def test_a_consistent_reward_table_is_used():
    # Same expected reward, paid only on the move into R: r(E, right, R) = 1.
    mdp = examples.random_walk()
    r = np.zeros((7, 2, 7))
    r[5, 1, 6] = 1.0
    env = envs.MDPEnv(mdp, start="E", reward=r)
    env.reset(seed=0)
    assert env.step(1)[1] == 1.0
