"""Bad input to agents, schedules, the episode loop, MC and TD prediction: each
malformed call is refused with a ValueError or TypeError naming the problem
(tests/badinput.py: how a case is judged)."""

import gymnasium
import numpy as np
import pytest

import rlnotes as rl
from badinput import (
    Catalogue,
    agent,
    assert_refused,
    env2,
)
from rlnotes import schedules

CASES = Catalogue()
add = CASES.add

# --- agents and schedules -------------------------------------------------------------

G = "agents"
for cls in (
    "QLearningAgent",
    "SarsaAgent",
    "ExpectedSarsaAgent",
    "DoubleQLearningAgent",
):
    add(G, f"{cls}: lr 0", lambda c=cls: agent(c, lr=0.0), "lr")
    add(G, f"{cls}: lr 1.5", lambda c=cls: agent(c, lr=1.5), "lr")
    add(G, f"{cls}: lr '0.1'", lambda c=cls: agent(c, lr="0.1"), "lr")
    add(G, f"{cls}: discount -0.1", lambda c=cls: agent(c, discount=-0.1), "discount")
    add(G, f"{cls}: discount True", lambda c=cls: agent(c, discount=True), "discount")
    add(G, f"{cls}: epsilon 1.1", lambda c=cls: agent(c, epsilon=1.1), "epsilon")
    add(G, f"{cls}: epsilon NaN", lambda c=cls: agent(c, epsilon=np.nan), "epsilon")
    add(G, f"{cls}: n_actions 0", lambda c=cls: agent(c, n_actions=0), "n_actions")
    add(G, f"{cls}: n_actions 2.0", lambda c=cls: agent(c, n_actions=2.0), "n_actions")
add(G, "epsilon: a lambda", lambda: agent(epsilon=lambda t: 0.1), "epsilon")
add(G, "epsilon: string", lambda: agent(epsilon="0.1"), "epsilon")
add(G, "epsilon: complex", lambda: agent(epsilon=0.1 + 0j), "epsilon")
add(G, "initial_value: string", lambda: agent(initial_value="1"), "initial_value")
add(G, "initial_value: NaN", lambda: agent(initial_value=np.nan), "initial_value")
add(G, "initial_value: array", lambda: agent(initial_value=[1.0, 2.0]), "initial_value")
add(G, "epsilon setter: 2", lambda: setattr(agent(), "epsilon", 2.0), "epsilon")
add(
    G,
    "SarsaLambdaAgent: lambda 1.5",
    lambda: rl.agents.SarsaLambdaAgent(0.5, 0.9, n_actions=2, lam=1.5),
    "lam",
)
add(
    G,
    "SarsaLambdaAgent: lambda string",
    lambda: rl.agents.SarsaLambdaAgent(0.5, 0.9, n_actions=2, lam="0.9"),
    "lam",
)
add(
    G,
    "learn: action out of range",
    lambda: agent().learn(0, 5, 0.0, 1, False),
    "action",
)
add(
    G, "learn: reward NaN", lambda: agent().learn(0, 0, np.nan, 1, False), "r", "reward"
)
add(
    G, "learn: reward string", lambda: agent().learn(0, 0, "1", 1, False), "r", "reward"
)
add(G, "learn: action a float", lambda: agent().learn(0, 0.5, 0.0, 1, False), "action")

G = "schedules"


add(G, "Constant(1.5)", lambda: schedules.Constant(1.5), "epsilon")
add(G, "Constant('0.1')", lambda: schedules.Constant("0.1"), "epsilon")
add(G, "Constant(True)", lambda: schedules.Constant(True), "epsilon")
add(G, "Constant(NaN)", lambda: schedules.Constant(np.nan), "epsilon")
add(G, "LinearDecay: start 2", lambda: schedules.LinearDecay(2.0, 0.1, 10), "start")
add(G, "LinearDecay: end -1", lambda: schedules.LinearDecay(1.0, -1.0, 10), "end")
add(G, "LinearDecay: steps 0", lambda: schedules.LinearDecay(1.0, 0.1, 0), "steps")
add(G, "LinearDecay: steps 2.5", lambda: schedules.LinearDecay(1.0, 0.1, 2.5), "steps")
add(
    G,
    "ExponentialDecay: decay 0",
    lambda: schedules.ExponentialDecay(1.0, 0.0),
    "decay",
)
add(
    G,
    "ExponentialDecay: decay 1.5",
    lambda: schedules.ExponentialDecay(1.0, 1.5),
    "decay",
)
add(
    G,
    "ExponentialDecay: start string",
    lambda: schedules.ExponentialDecay("1", 0.9),
    "start",
)
add(
    G,
    "as_schedule: a function",
    lambda: schedules.as_schedule(lambda t: 0.1),
    "epsilon",
)

# --- loop, mc, td ---------------------------------------------------------------------

G = "loop/mc/td"


def run_ep(**kw):
    args = {"episodes": 2, "seed": 0}
    args.update(kw)
    return rl.run_episodes(agent(), env2(), **args)


def mc(**kw):
    args = {"episodes": 2, "gamma": 0.9, "seed": 0}
    args.update(kw)
    return rl.mc.mc_prediction(env2(), args.pop("policy", [[0.5, 0.5], [1, 0]]), **args)


def td0(**kw):
    args = {"episodes": 2, "alpha": 0.1, "gamma": 0.9, "seed": 0}
    args.update(kw)
    return rl.td.td0_prediction(
        env2(), args.pop("policy", [[0.5, 0.5], [1, 0]]), **args
    )


add(G, "run_episodes: episodes -1", lambda: run_ep(episodes=-1), "episodes")
add(G, "run_episodes: episodes 2.5", lambda: run_ep(episodes=2.5), "episodes")
add(G, "run_episodes: episodes '2'", lambda: run_ep(episodes="2"), "episodes")
add(G, "run_episodes: max_steps 0", lambda: run_ep(max_steps=0), "max_steps")
add(G, "run_episodes: max_steps -5", lambda: run_ep(max_steps=-5), "max_steps")
add(G, "run_episodes: max_steps 10.5", lambda: run_ep(max_steps=10.5), "max_steps")
add(
    G,
    "run_episodes: agent without predict",
    lambda: rl.run_episodes(object(), env2(), 1),
    "agent",
    "predict",
)
add(
    G,
    "run_episodes: env not an env",
    lambda: rl.run_episodes(agent(), object(), 1),
    "env",
    "reset",
)
for fn, name in ((mc, "mc_prediction"), (td0, "td0_prediction")):
    add(G, f"{name}: episodes 0", lambda f=fn: f(episodes=0), "episodes")
    add(G, f"{name}: gamma 1.5", lambda f=fn: f(gamma=1.5), "gamma")
    add(G, f"{name}: gamma '0.9'", lambda f=fn: f(gamma="0.9"), "gamma")
    add(G, f"{name}: alpha 0", lambda f=fn: f(alpha=0.0), "alpha")
    add(G, f"{name}: alpha 2", lambda f=fn: f(alpha=2.0), "alpha")
    add(G, f"{name}: max_steps 0", lambda f=fn: f(max_steps=0), "max_steps")
    add(
        G,
        f"{name}: policy of wrong shape",
        lambda f=fn: f(policy=np.ones((3, 2)) / 2),
        "polic*",
    )
    add(
        G,
        f"{name}: policy rows not summing to 1",
        lambda f=fn: f(policy=np.ones((2, 2))),
        "polic*",
    )
    add(
        G,
        f"{name}: policy strings",
        lambda f=fn: f(policy=[["1", "0"], ["1", "0"]]),
        "polic*",
    )
    add(G, f"{name}: V0 of wrong length", lambda f=fn: f(V0=[0.0, 0.0, 0.0]), "V0")
    add(G, f"{name}: V0 NaN", lambda f=fn: f(V0=np.nan), "V0")
    add(G, f"{name}: V0 string", lambda f=fn: f(V0="0"), "V0")
    add(
        G,
        f"{name}: Box observation env",
        lambda f=fn, n=name: getattr(
            rl, n[:2] if n.startswith("mc") else "td"
        ).__dict__[n](
            gymnasium.make("CartPole-v1"),
            lambda s, rng: 0,
            1,
            **({} if n.startswith("mc") else {"alpha": 0.1}),
            gamma=0.9,
        ),
        "Discrete",
    )


@pytest.mark.parametrize("case", CASES)
def test_bad_input_is_refused(case):
    assert_refused(case)
