"""Vectorised n-step TD, TD(lambda), the lambda-return (rlnotes.learn.traces) and
Q-learning / Double Q-learning over runs (rlnotes.learn.runs), against the scalar
code."""

import gymnasium as gym
import numpy as np
import pytest

import rlnotes as rl
from rlnotes import examples, experiments, runs, td, traces


@pytest.fixture(scope="module")
def walk19():
    mdp = examples.random_walk_chain()
    return rl.envs.MDPEnv(mdp, start=10)


@pytest.fixture(scope="module")
def walks():
    rng = np.random.default_rng(11)
    return [traces.walk_episodes(4, 19, rng) for _ in range(3)]


def replay(path):
    """The actions (0 left, 1 right) of one recorded walk, until it ends."""
    T = int(np.argmax((path == 0) | (path == 20)))
    return [int(path[t + 1] > path[t]) for t in range(T)]


def scripted(walks, run):
    actions = iter([a for w in walks for a in replay(w[run])])
    return lambda s, rng: next(actions)


def test_concatenate(walks):
    data = traces.concatenate(walks)
    assert data.pad == 21
    for run in range(4):
        k = int(data.T[run].sum())
        assert (data.episode[run, :k] >= 0).all() and (
            data.episode[run, k:] == -1
        ).all()
        assert data.last[run].sum() == 3  # one last step per episode
        ends = data.s1[run, data.last[run]]
        assert set(ends.tolist()) <= {0, 20}
        np.testing.assert_array_equal(
            data.r[run, :k] != 0, np.isin(data.s1[run, :k], [0, 20])
        )
    with pytest.raises(ValueError):
        traces.concatenate([])


@pytest.mark.parametrize("n", [1, 3, 16])
def test_n_step_sweep_equals_the_scalar_function(walk19, walks, n):
    data = traces.concatenate(walks)
    H = traces.n_step_sweep(data, [n, n], [0.4, 0.7])
    assert H.shape == (2, 4, 3, 21)
    pi = None
    for run in range(4):
        for g, alpha in enumerate((0.4, 0.7)):
            pi = scripted(walks, run)
            scalar = td.n_step_td_prediction(
                walk19, pi, 3, n=n, alpha=alpha, gamma=1.0, history=True
            )
            np.testing.assert_allclose(H[g, run], scalar, atol=1e-12)


def test_figure_7_2_sweep_equals_the_scalar_experiment(walk19):
    """Figure 7.2's means, recomputed run by run with td.n_step_td_prediction."""
    ns, alphas, n_runs, episodes, seed = (1, 4, 32), (0.2, 0.6), 3, 4, 3
    mean, se = experiments.figure_7_2_sweep(
        ns=ns, alphas=alphas, runs=n_runs, episodes=episodes, seed=seed
    )
    rng = np.random.default_rng(seed)
    walks = [traces.walk_episodes(n_runs, 19, rng) for _ in range(episodes)]
    expected = np.empty((len(ns), len(alphas)))
    for i, n in enumerate(ns):
        for j, alpha in enumerate(alphas):
            rms = []
            for run in range(n_runs):
                pi = scripted(walks, run)
                H = td.n_step_td_prediction(
                    walk19, pi, episodes, n=n, alpha=alpha, gamma=1.0, history=True
                )
                error = H[:, 1:20] - experiments.traces.TRUE_19
                rms.append(np.sqrt((error**2).mean(axis=1)).mean())
            expected[i, j] = np.mean(rms)
    np.testing.assert_allclose(mean, expected, atol=1e-12)
    assert se.shape == mean.shape and (se > 0).all() and (se < 0.2).all()


@pytest.mark.parametrize("kind", ["accumulating", "replacing"])
def test_td_lambda_runs_equals_the_scalar_function(walk19, walks, kind):
    data = traces.concatenate(walks)
    lams, alphas = [0.0, 0.5, 0.9, 1.0], [0.3, 0.2, 0.1, 0.05]
    H = traces.td_lambda_runs(data, lams, alphas, traces=kind)
    for run in range(4):
        for g, (lam, alpha) in enumerate(zip(lams, alphas, strict=True)):
            scalar = td.td_lambda_prediction(
                walk19,
                scripted(walks, run),
                3,
                lam=lam,
                alpha=alpha,
                gamma=1.0,
                traces=kind,
                history=True,
            )
            np.testing.assert_allclose(H[g, run], scalar, atol=1e-12)


def lambda_return_by_definition(states, rewards, V, lam):
    """G^lambda_t = (1 - lam) sum_n lam^(n-1) G_t:t+n + lam^(T-t-1) G_t, gamma 1."""
    T = len(rewards)
    G = []
    for t in range(T):
        total, weight = 0.0, 1.0
        for n in range(1, T - t):
            G_n = sum(rewards[t : t + n]) + V[states[t + n]]
            total += (1 - lam) * weight * G_n
            weight *= lam
        G.append(total + weight * sum(rewards[t:]))
    return G


def test_lambda_return_runs_follows_the_definition(walks):
    data = traces.concatenate(walks)
    lams, alphas = np.array([0.0, 0.6, 1.0]), np.array([0.5, 0.3, 0.2])
    H = traces.lambda_return_runs(data, lams, alphas)
    for run in range(2):
        for g in range(3):
            V = np.zeros(21)
            for e, w in enumerate(walks):
                T = int(np.argmax((w[run] == 0) | (w[run] == 20)))
                states = w[run, : T + 1].tolist()
                rewards = [
                    (-1.0 if s == 0 else 1.0 if s == 20 else 0.0) for s in states[1:]
                ]
                targets = lambda_return_by_definition(
                    states, rewards, V.copy(), lams[g]
                )
                for t in range(T):
                    V[states[t]] += alphas[g] * (targets[t] - V[states[t]])
                np.testing.assert_allclose(H[g, run, e], V, atol=1e-12)


def test_lambda_figures_match_the_book():
    lams, alphas = (0.0, 0.8, 1.0), (0.1, 0.4, 0.8)
    acc, _ = experiments.figure_12_6(lams, alphas, runs=30)
    rep, _ = experiments.figure_12_6(lams, alphas, runs=30, traces="replacing")
    off, _ = experiments.figure_12_3(lams, alphas, runs=30)
    # lambda = 0: TD(0) either way; intermediate lambda beats both ends
    np.testing.assert_allclose(acc[0], rep[0], atol=1e-12)
    assert acc[1].min() < acc[0].min() - 0.03 and acc[1].min() < 0.35
    assert off[1].min() < off[0].min() - 0.03
    # accumulating traces with lambda = 1 and alpha 0.8 diverge; replacing do not
    assert acc[2, 2] == np.inf and np.isfinite(rep[2]).all()


def test_sweep_arguments():
    data = traces.concatenate([traces.walk_episodes(2, 19, 0)])
    with pytest.raises(ValueError, match="n must be"):
        traces.n_step_sweep(data, 0, 0.1)
    with pytest.raises(ValueError, match="lam must be"):
        traces.td_lambda_runs(data, 1.5, 0.1)
    with pytest.raises(ValueError, match="alpha must be"):
        traces.lambda_return_runs(data, 0.5, 1.2)
    with pytest.raises(ValueError, match="same length"):
        traces.td_lambda_runs(data, [0.1, 0.2], [0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match="traces"):
        traces.td_lambda_runs(data, 0.5, 0.1, traces="dutch")
    with pytest.raises(ValueError, match="alphas"):
        experiments.figure_12_6(lams=(0.1, 0.2), alphas=[[0.1], [0.2], [0.3]], runs=2)


# --- SARSA(lambda)'s traces after one episode ------------------------------------


class Recording(rl.agents.SarsaLambdaAgent):
    def predict(self, s):
        a = super().predict(s)
        self.path.append((tuple(s), a))
        return a


@pytest.mark.parametrize("kind", ["accumulating", "replacing"])
def test_episode_traces(kind):
    env = gym.make("rlnotes/Maze-5x5-v0")
    agent = Recording(0.5, 0.95, n_actions=4, lam=0.9, trace=kind, seed=3)
    agent.path = []
    E, steps = traces.episode_traces(agent, env, seed=0)
    assert steps == len(agent.path) and agent.E == {}  # the agent cleared them
    decay = 0.95 * 0.9
    expected = {}
    for k, (s, a) in enumerate(agent.path):
        age = decay ** (steps - 1 - k)
        row = expected.setdefault(s, np.zeros(4))
        row[a] = row[a] + age if kind == "accumulating" else age
    assert set(E) == set(expected)
    for s, row in expected.items():
        np.testing.assert_allclose(E[s], row, atol=1e-12)
    assert E[agent.path[-1][0]][agent.path[-1][1]] >= 1.0
    with pytest.raises(TypeError):
        traces.episode_traces(rl.agents.QLearningAgent(0.5, 0.9, n_actions=4), env)


# --- Figure 6.5: Q-learning and Double Q-learning over runs ----------------------


def test_q_learning_runs_one_episode_exactly():
    mdp = examples.maximization_bias(4)
    A, B = mdp.index("A"), mdp.index("B")
    for double, step in ((False, -0.01), (True, -0.005)):
        out = runs.q_learning_runs(
            mdp, 200, 1, 0.1, 0.0, double=double, start=A, seed=1
        )
        left = out.first_action[:, 0] == 0
        assert 0.35 < left.mean() < 0.65  # ties at random
        np.testing.assert_array_equal(out.steps[:, 0], np.where(left, 2, 1))
        assert (out.Q[:, A] == 0).all()  # both targets are 0 in the first episode
        QB = out.Q[left][:, B, :4]
        np.testing.assert_allclose(np.sort(QB, axis=1)[:, 0], step)  # one B action
        assert (np.count_nonzero(QB, axis=1) == 1).all()
        assert (out.Q[~left][:, B] == 0).all()


def agent_left_fraction(cls, n_runs, episodes, n_b):
    mdp = examples.maximization_bias(n_b)
    std = np.zeros((mdp.n_states, mdp.n_actions))
    std[mdp.index("B")] = 1.0
    left = np.zeros((n_runs, episodes))
    for i in range(n_runs):
        env = rl.wrappers.RewardNoise(rl.envs.MDPEnv(mdp, start="A"), std, seed=i)
        agent = rl.wrappers.AllowedActions(
            cls(0.1, 1.0, n_actions=mdp.n_actions, epsilon=0.1, seed=i), mdp.allowed
        )
        for k in range(episodes):
            s, _ = env.reset(seed=i if k == 0 else None)
            first = True
            while True:
                a = agent.predict(s)
                if first:
                    left[i, k], first = a == 0, False
                s1, r, terminated, _, _ = env.step(a)
                agent.learn(s, a, float(r), s1, terminated)
                s = s1
                if terminated:
                    break
    return left


@pytest.mark.parametrize(
    "cls, double",
    [(rl.agents.QLearningAgent, False), (rl.agents.DoubleQLearningAgent, True)],
)
def test_q_learning_runs_agrees_with_the_agents(cls, double):
    n_runs, episodes = 300, 25
    slow = agent_left_fraction(cls, n_runs, episodes, 10)[:, 3:].mean(axis=1)
    mdp = examples.maximization_bias(10)
    std = np.zeros((4, 10))
    std[mdp.index("B")] = 1.0
    fast = (
        runs.q_learning_runs(
            mdp,
            3000,
            episodes,
            double=double,
            start=mdp.index("A"),
            reward_std=std,
            seed=0,
        ).first_action[:, 3:]
        == 0
    )
    fast = fast.mean(axis=1)
    se = np.sqrt(slow.var() / n_runs + fast.var() / 3000)
    assert abs(slow.mean() - fast.mean()) < 4 * se


def test_figure_6_5():
    out = experiments.figure_6_5(runs=2000, episodes=100)
    q, se_q = out["Q-learning"]
    dq, _ = out["Double Q-learning"]
    assert q.shape == dq.shape == (100,)
    assert abs(q[0] - 50) < 5 and abs(dq[0] - 50) < 5  # ties at random
    assert q[5:20].mean() > 70  # maximisation bias: mostly left early on
    assert dq[5:20].mean() < q[5:20].mean() - 20
    assert dq[-20:].mean() < 12 and q[-20:].mean() > dq[-20:].mean()
    assert (se_q > 0).all() and (se_q < 1.2).all()


def test_q_learning_runs_arguments():
    mdp = examples.maximization_bias()
    with pytest.raises(TypeError):
        runs.q_learning_runs("mdp", 2, 2)
    with pytest.raises(ValueError, match="start"):
        runs.q_learning_runs(mdp, 2, 2, start=0)  # L is terminal
    with pytest.raises(ValueError, match="reward_std"):
        runs.q_learning_runs(mdp, 2, 2, start=2, reward_std=-1.0)
    with pytest.raises(ValueError):
        runs.q_learning_runs(mdp, 2, 2, alpha=0.0, start=2)
