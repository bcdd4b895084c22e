"""Learning-loop speed: ``rl.run_episodes`` against hand-written code and the env.

Q-learning (alpha 0.5, gamma 1, epsilon 0.1) on gymnasium's CliffWalking-v1, three
ways, in interleaved repeats (median steps per second of each):

* **rlnotes**: ``rl.run_episodes(rl.agents.QLearningAgent(...), env, episodes)``;
* **minimal**: the 15-line numpy loop a student would write (Q an (S, A) array,
  ``np.argmax`` for the greedy action, no validation, no record);
* **floor**: ``env.step`` with pre-drawn random actions and nothing else, the
  cost of the environment itself.

The ratio rlnotes / minimal is the target of issue 8 (>= 0.9). Then the other agents
through ``run_episodes``, for comparison. This is a benchmark, not a test: the
numbers depend on the machine and its load.

Run: ``.venv/bin/python benchmarks/loop.py [--episodes 500] [--repeats 5]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import numpy as np

import rlnotes as rl

ALPHA, GAMMA, EPSILON = 0.5, 1.0, 0.1
ENV_ID = "CliffWalking-v1"


def minimal(env, episodes: int, seed: int) -> int:
    """Hand-written Q-learning; returns the number of steps taken."""
    Q = np.zeros((env.observation_space.n, env.action_space.n))
    rng = np.random.default_rng(seed)
    steps = 0
    for i in range(episodes):
        s, _ = env.reset(seed=seed if i == 0 else None)
        done = False
        while not done:
            a = int(rng.integers(4)) if rng.random() < EPSILON else int(np.argmax(Q[s]))
            s1, r, terminated, truncated, _ = env.step(a)
            target = r if terminated else r + GAMMA * Q[s1].max()
            Q[s, a] += ALPHA * (target - Q[s, a])
            s, done, steps = s1, terminated or truncated, steps + 1
    return steps


def floor(env, n_steps: int, seed: int) -> int:
    """``env.step`` only, with random actions drawn beforehand."""
    actions = np.random.default_rng(seed).integers(4, size=n_steps).tolist()
    env.reset(seed=seed)
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    return n_steps


def rlnotes_run(env, episodes: int, seed: int, cls=rl.agents.QLearningAgent, **kw):
    agent = cls(ALPHA, GAMMA, n_actions=4, epsilon=EPSILON, seed=seed, **kw)
    return int(rl.run_episodes(agent, env, episodes, seed=seed)["steps"].sum())


def timed(fn, *args, **kwargs) -> float:
    """Steps per second of one call of ``fn`` (which returns its step count)."""
    start = time.perf_counter()
    steps = fn(*args, **kwargs)
    return steps / (time.perf_counter() - start)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=500)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args(argv)
    env = gym.make(ENV_ID)
    floor_steps = 30_000
    rates: dict[str, list[float]] = {"rlnotes": [], "minimal": [], "floor": []}
    rlnotes_run(env, 2, 0)  # warm up: the first call imports pandas
    for k in range(args.repeats):  # interleaved, so drifting load hits all three
        rates["rlnotes"].append(timed(rlnotes_run, env, args.episodes, k))
        rates["minimal"].append(timed(minimal, env, args.episodes, k))
        rates["floor"].append(timed(floor, env, floor_steps, k))
    median = {name: statistics.median(r) for name, r in rates.items()}
    print(f"Q-learning on {ENV_ID}, {args.episodes} episodes, {args.repeats} repeats")
    for name, rate in median.items():
        print(f"  {name:8} {rate:9,.0f} steps/s")
    print(f"  rlnotes / minimal = {median['rlnotes'] / median['minimal']:.2f}")
    print(f"  rlnotes / floor   = {median['rlnotes'] / median['floor']:.2f}")
    others = {
        "SarsaAgent": (rl.agents.SarsaAgent, {}),
        "ExpectedSarsaAgent": (rl.agents.ExpectedSarsaAgent, {}),
        "DoubleQLearningAgent": (rl.agents.DoubleQLearningAgent, {}),
        "SarsaLambdaAgent": (rl.agents.SarsaLambdaAgent, {"lam": 0.9}),
        "WatkinsQLambdaAgent": (rl.agents.WatkinsQLambdaAgent, {"lam": 0.9}),
    }
    print("other agents through run_episodes (median steps/s):")
    for name, (cls, kw) in others.items():
        r = [
            timed(rlnotes_run, env, args.episodes, k, cls=cls, **kw)
            for k in range(args.repeats)
        ]
        print(f"  {name:21} {statistics.median(r):9,.0f}")


if __name__ == "__main__":
    main()
