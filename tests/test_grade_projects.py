"""The other chapters' graded projects (``python -m rlnotes.grade PROJECT file.py``).

Every file of tests/submissions/<project>/ is graded by the real grader in its
sandbox, with its expected verdict and, for a failure, a fragment of the message
of each criterion that must fail.
"""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import rlnotes as rl
from rlnotes import grade, q_from_v
from rlnotes.grading import (
    bandit,
    dyna_q_plus,
    functions,
    gambler,
    gridworld_env,
    mc_visits,
    mountain_car,
    mrp_values,
    nstep_sarsa,
    policy_values,
    weighted_is,
    windy_king,
)
from rlnotes.grading.sandbox import Limits

SUBMISSIONS = Path(__file__).parent / "submissions"
#: A hanging submission is stopped after 3 s; every other one gets its project's
#: own limits, as a student does (a correct one must pass them on a loaded machine).
HANG_LIMITS = Limits(total=20, call=3)

# project -> file -> (passes?, {criterion: message fragment})
EXPECTED = {
    "mrp-values": {
        "solve.py": (True, {}),
        "iterate.py": (True, {}),
        "in_place.py": (True, {}),
        "ignores_gamma.py": (False, {
            "student MRP": "it matches gamma = 0.9: is gamma used?",
            "gamma < 1": "random case 2 (2 states, gamma=0): expected V = ",
            "gamma = 1": "it matches gamma = 0.9",
        }),
        "forgets_r.py": (False, {
            "student MRP": "V = 0: is R used?",
            "gamma < 1": "V = 0: is R used?",
        }),
        "transposed.py": (False, {
            "student MRP": "P is transposed",
            "gamma < 1": "P is transposed",
            "gamma = 1": "got [",
        }),
        "too_few_sweeps.py": (False, {
            "student MRP": "it equals V_20, 20 sweeps from V = 0: stopped too early",
            "gamma < 1": "random case 6 (10 states, gamma=0.99): expected V = [44.75",
            "gamma = 1": "stopped too early",
        }),
        "singular.py": (False, {
            "student MRP": "student MRP, gamma=1: mrp_values(P, R, 1): LinAlgError: "
            "Singular matrix (line 7",
            "gamma = 1": "LinAlgError",
        }),
        "student_only.py": (False, {
            "student MRP": "student MRP, gamma=0.5: expected V = [-2.9082",
            "gamma < 1": "got [0.0000",
        }),
        "uses_package.py": (False, {
            "own code": "the file uses rlnotes",
        }),
        "returns_string.py": (False, {
            "student MRP": "returned str 'V = R + gamma P V', not numbers or arrays",
        }),
        "wrong_name.py": (False, {
            "API": "function mrp_values not found (functions in the file: mrp_value)",
        }),
        "hangs.py": (False, {
            "runs": "student MRP, gamma=0.5: mrp_values(P, R, 0.5): no answer within "
            "3 s",
        }),
    },
    "policy-values": {
        "solve.py": (True, {}),
        "iterate.py": (True, {}),
        "pure_python.py": (True, {}),
        "ignores_gamma.py": (False, {
            "student MDP": "student MDP, uniform random policy, gamma=1: expected V "
            "= [-1.3077, 2.6923, 7.3846, -2.3077, 0.0000], got [-1.4845",
            "gamma < 1": "it matches gamma = 0.9: is gamma used?",
            "gamma = 1": "it matches gamma = 0.9: is gamma used?",
        }),
        "most_likely_action.py": (False, {
            "returns": "student MDP, uniform random policy, gamma=1: policy_values(P,"
            " R, 1, pi): LinAlgError: Singular matrix",
            "gamma < 1": "it is the value of pi's most likely action in each state",
            "gamma = 1": "V_pi averages over pi's actions",
            "advantage": "V must be the average of Q under pi",
        }),
        "transposed.py": (False, {
            "student MDP": "got [-1.5000, -1.6750, 5.7881, -2.1364, -15.0750]",
            "gamma < 1": "P is transposed",
            "gamma = 1": "not checked, see returns",
        }),
        "pseudo_inverse.py": (False, {
            "student MDP": "student MDP, uniform random policy, gamma=1: expected V "
            "= [-1.3077, 2.6923, 7.3846, -2.3077, 0.0000], got [-2.6000",
            "gamma = 1": "a terminal state's V is not 0: with gamma = 1 the "
            "equations leave it free",
        }),
        "max_of_q.py": (False, {
            "student MDP": "got [6.0000, 8.0000, 10.0000, 6.0000, 0.0000] (off by "
            "8.3 at state FB, tolerance 8e-06): it is V(s) = max_a Q(s, a)",
            "gamma < 1": "that is an optimality equation",
            "gamma = 1": "that is an optimality equation",
            "advantage": "sum_a pi(a|s) (Q(s, a) - V(s)) = -4 at state C2",
        }),
        "next_state_reward.py": (False, {
            "student MDP": "got [2.0000, 6.0000, 2.0000, 1.0000, 0.0000] (off by 5.4 "
            "at state C3, tolerance 8e-06): it reads the reward of the next state",
            "gamma < 1": "R[s, a] is the expected reward of taking a in s",
            "gamma = 1": "it reads the reward of the next state, R[s', a]",
        }),
        "ten_sweeps.py": (False, {
            "student MDP": "it equals V_10, 10 sweeps from V = 0: stopped too early",
            "gamma < 1": "random case 1 (1 states, 2 actions, gamma=0.5): expected V "
            "= [-1.6454], got [-1.6438]",
            "gamma = 1": "it equals V_10",
        }),
        "uses_package.py": (False, {
            "own code": "the file uses rlnotes",
        }),
        "hangs.py": (False, {
            "runs": "student MDP, uniform random policy, gamma=1: policy_values(P, R,"
            " 1, pi): no answer within 3 s",
        }),
    },
    "gridworld-env": {
        "table.py": (True, {}),
        "transition_table.py": (True, {}),
        "off_by_one_walls.py": (False, {
            "dynamics": "slip 0: step from (2, 0), down went to (3, 0) (outside the "
            "grid); the model allows (2, 0)",
        }),
        "aimed_reward.py": (False, {
            "slip": "step from (0, 2), right to (0, 2) paid 0.96, expected -0.04",
        }),
        "double_slip.py": (False, {
            "slip": "from (2, 2), up: 60.8% of 2000 steps went to (1, 2), expected "
            "80% (76.0% to 84.0%)",
        }),
        "terminated_at_limit.py": (False, {
            "time limit": "5 x left: step 5 returned terminated=True, "
            "truncated=False, expected terminated=False, truncated=True (a time "
            "limit is no terminal state)",
        }),
        "ignores_seed.py": (False, {
            "seeding": "reset(seed=11) on two instances: different episodes",
        }),
        "steps_after_end.py": (False, {
            "after the end": "to the exit: step after the episode ended returned, "
            "expected a RuntimeError",
        }),
        "step_count_kept.py": (False, {
            "time limit": "5 x left, a second episode after reset: [object 3] "
            "step(3): RuntimeError: the episode has ended: call reset()",
        }),
        "hangs.py": (False, {
            "runs": "spaces, reset(seed=0), step(0): no answer within 3 s",
        }),
    },
    "gambler": {
        "numpy_sweeps.py": (True, {}),
        "sutton_loops.py": (True, {}),
        "ties_largest.py": (True, {}),
        "bold_play.py": (False, {
            "V": "p_h=0.55, goal=40: capital 10: expected V*(10) = 0.865852, got "
            "0.302500",
            "policy": "capital 2: stake 2 has Q* = 0.303630, the best 0.330687 "
            "(stakes 1)",
            "policy value": "playing the policy from capital 10 wins with "
            "probability 0.302500",
        }),
        "ignores_p.py": (False, {
            "V": "it is V* for p_h = 0.4: is p_h used?",
        }),
        "stake_zero.py": (False, {
            "policy": "capital 1: stake 0 is not allowed, the stakes are 1..1 "
            "(stake 0 never ends the episode)",
            "policy value": "not evaluated",
        }),
        "missing_max_stake.py": (False, {
            "V": "p_h=0.25, goal=100: capital 97: expected V*(97) = 0.762972",
            "policy": "capital 2: stake 1 has Q* = 0.000228, the best 0.000291 "
            "(stakes 2)",
        }),
        "few_sweeps.py": (False, {
            "V": "p_h=0.55, goal=40: capital 9: expected V*(9) = 0.835969",
            "policy": "p_h=0.25, goal=100: 6 of 99 stakes not optimal",
            "policy value": "short by",
        }),
        "fixed_goal.py": (False, {
            "returns": "gambler(0.4, goal=64): V has shape (101,), expected (65,)",
        }),
        "v_only.py": (False, {
            "returns": "gambler(0.25) returned one value, expected a pair (V, "
            "policy)",
            "V": "not checked",
        }),
        "no_win.py": (False, {
            "V": "V = 0: is the win (reward 1 on reaching the goal) counted?",
        }),
        "hangs.py": (False, {
            "runs": "gambler(0.25): no answer within 3 s (the limit for one call)",
        }),
    },
    "mc-visits": {
        "backward.py": (True, {}),
        "numpy_returns.py": (True, {}),
        "swapped.py": (False, {
            "first-visit": "Exercise 5.5: one state, 10 steps of reward 1: expected "
            "V = [10.0000, 0.0000], got [5.5000, 0.0000]: it is the every-visit "
            "estimate: is first_visit used?",
            "unbiased": "first-visit mean 5.63 (-17.7 SE from V)",
        }),
        "last_visit.py": (False, {
            "first-visit": "got [1.0000, 0.0000]: it averages the return after the "
            "last visit of each episode",
            "unbiased": "first-visit mean 1.00 (-inf SE from V)",
        }),
        "ignores_gamma.py": (False, {
            "first-visit": "chain 1 (3 states, 5 episodes, gamma=0.9): expected V = "
            "[-0.6579",
            "every-visit": "it is the estimate with gamma = 1: is gamma used?",
        }),
        "forward_return.py": (False, {
            "every-visit": "got [10.0000, 0.0000]: it is the first-visit estimate",
            "unbiased": "every-visit 10.25 (+9.6 SE from (V + 1) / 2 = 5.5)",
        }),
        "episode_means.py": (False, {
            "every-visit": "chain 1 (3 states, 5 episodes, gamma=0.9): expected V = "
            "[-0.6425, -0.3817, -1.0010, 0.0000], got [-0.5425",
        }),
        "terminal_value.py": (False, {
            "first-visit": "got [10.0000, 10.0000]: the states with no return (1: "
            "never left, or terminal) must have value 0",
        }),
        "hangs.py": (False, {
            "runs": "mc_values(episodes, 2, 1, first_visit=True): no answer within 3 s",
        }),
        "uses_package.py": (False, {
            "own code": "the file uses rlnotes",
        }),
    },
    "bandit": {
        "numpy_agent.py": (True, {}),
        "pure_python.py": (True, {}),
        "explore_others.py": (False, {
            "exploration": "epsilon 1: the arms were drawn [233, 258, 232, 277, 0] "
            "times in 1000 pulls",
        }),
        "greedy_only.py": (False, {
            "exploration": "epsilon 0.1: 0.0% of 2000 pulls were not the greedy arm",
        }),
        "inverted.py": (False, {
            "greedy": "act() returned arm 2 11 times of 50, expected always 4",
            "exploration": "72.1% of 2000 pulls were not the greedy arm",
            "tracking": "alpha 0.1 chose the new best arm in 19.5% of the last 250",
        }),
        "ignores_alpha.py": (False, {
            "rule alpha=0.1": "it is the sample average: is alpha used?",
            "tracking": "in 7.6% of the last 250 steps",
        }),
        "always_constant.py": (False, {
            "rule 1/N(a)": "it is a constant step 0.1: alpha=None means "
            "step 1/N(a)",
        }),
        "counts_from_one.py": (False, {
            "rule 1/N(a)": "reward 1 of arm 3 moved Q[3] by (r - Q) / 2, "
            "not / 1: does N(a) start at 1?",
        }),
        "all_arms.py": (False, {
            "rule alpha=0.5": "learn(3, 2.282) changed other arms: only Q[3] may move",
        }),
        "no_q.py": (False, {
            "rule 1/N(a)": "AttributeError: 'EpsilonGreedy' object has no "
            "attribute 'Q': the grader reads the estimates from the attribute Q",
        }),
        "hangs.py": (False, {
            "runs": "step 1: learn, then act: no answer within 3 s",
        }),
    },
    "nstep-sarsa": {
        "pure_python.py": (True, {}),
        "numpy_agent.py": (True, {}),
        "one_step.py": (False, {
            "n-step return": "it matches one-step SARSA: is n used?",
            "flush": "it matches one-step SARSA: is n used?",
            "speed": "episodes 2-6 took 8",
        }),
        "off_by_one.py": (False, {
            "one-step": "it matches n + 1 rewards before the bootstrap: off by one",
            "n-step return": "expected Q[2][2] = -0.0805, got 0.0000: it matches n + 1",
            "flush": "off by one in n?",
        }),
        "no_flush.py": (False, {
            "flush": "learn(1, 1, -1.01, 0, True), the last of its episode: expected "
            "Q[1][1] = -0.4040, got 0.0000: it matches no flush at the end",
            "speed": "took 2",
        }),
        "bootstrap_terminal.py": (False, {
            "one-step": "it matches a bootstrap from Q(S_T, .) at the end",
            "flush": "after t=True nothing follows",
        }),
        "gamma_once.py": (False, {
            "n-step return": "it matches gamma (not gamma^n) on the bootstrap",
            "flush": "it matches gamma (not gamma^n) on the bootstrap",
        }),
        "undiscounted.py": (False, {
            "n-step return": "it matches rewards summed without discount",
            "flush": "it matches rewards summed without discount",
        }),
        "draw_twice.py": (False, {
            "one-step": "it matches a bootstrap from Q(0, 0), but predict(0) "
            "returned 1: draw A_(t+1) once",
            "n-step return": "draw A_(t+1) once, and take it",
            "flush": "draw A_(t+1) once, and take it",
        }),
        "hangs.py": (False, {
            "runs": "learn, predict, Q: no answer within 3 s",
        }),
    },
    "weighted-is": {
        "pure_python.py": (True, {}),
        "numpy_ratios.py": (True, {}),
        "inverted.py": (False, {
            "ordinary": "Example 5.4: 30 blackjack episodes from (usable ace, 13, "
            "dealer 2): expected V[1] = 8.0000, got 0.1250: it matches the ratios b/pi",
            "weighted": "it matches the ratios b/pi",
            "lower error": "weighted IS 0.448, of ordinary IS 0.074",
        }),
        "without_first.py": (False, {
            "ordinary": "Example 5.5: 12 episodes of the one-state MDP: expected "
            "V[0] = 0.3333, got 0.1667 (V = [0.3333, 0.0000], got [0.1667, 0.0000]): "
            "it matches rho_(t+1:T-1), without the factor of A_t",
            "weighted": "only Q(S_t, A_t) starts at t + 1",
        }),
        "count_weighted.py": (False, {
            "weighted": "it is the ordinary estimate: weighted IS divides by the sum "
            "of the ratios, not by the number of episodes",
            "lower error": "mean squared error of weighted IS 2.289, of ordinary IS "
            "2.289",
        }),
        "nonzero_ordinary.py": (False, {
            "ordinary": "Example 5.5: 12 episodes of the one-state MDP: expected "
            "V[0] = 0.3333, got 2.0000 (V = [0.3333, 0.0000], got [2.0000, 0.0000]): "
            "it divides by the number of episodes with rho > 0",
        }),
        "ignores_gamma.py": (False, {
            "ordinary": "chain 1 (3 states, 2 actions, 6 episodes, gamma=0.9): "
            "expected V[1] = -0.9162, got -0.9003",
            "weighted": "it matches gamma = 1: is gamma used?",
        }),
        "nan_weighted.py": (False, {
            "weighted": "chain 1 (3 states, 2 actions, 6 episodes, gamma=0.9): "
            "off_policy_values(episodes, pi, b, 4, 0.9, weighted=True): V = nan at "
            "state 0, whose episodes all have rho = 0: the contract's weighted "
            "estimate is 0",
            "lower error": "mean squared error of weighted IS nan",
        }),
        "uses_package.py": (False, {
            "own code": "the file uses rlnotes",
        }),
        "hangs.py": (False, {
            "runs": "off_policy_values(episodes, pi, b, 201, 1, weighted=False): no "
            "answer within 3 s",
        }),
    },
    "dyna-q-plus": {
        "pure_python.py": (True, {}),
        "numpy_agent.py": (True, {}),
        "package_agent.py": (False, {
            "own code": "the file uses rlnotes",
        }),
        "bonus_in_real.py": (False, {
            "Q-learning": "DynaQPlus(4, 3, 0.5, 0.9, 0.1, 0, 0.5): step 1 learn(2, 0, "
            "0.89, 1, False): expected Q[2][0] = 0.4450, got 0.6950: it matches the "
            "bonus added to the real update",
            "model": "expected Q[0][0] = 1.4813, got 1.5125",
        }),
        "tau_not_reset.py": (False, {
            "bonus": "step 4 of the script (s, r) = (0, 0.72), (1, 0.13), (2, 0.04), "
            "(1, 0.5), each learn(s, 0, r, 3, True): expected Q[1][0] = 0.5000, got "
            "1.2071 (Q[s][0] = r + kappa sqrt(tau), tau the steps since (s, 0) was "
            "last tried): it matches tau counted from the pair's first try",
            "shortcut": "0 of 6 runs took the shortcut",
        }),
        "kappa_tau.py": (False, {
            "bonus": "it matches the bonus kappa * tau: the bonus is kappa sqrt(tau)",
            "untried actions": "expected Q[0] = [1.8600, 1.6371], got [1.8600, 2.0000]",
        }),
        "plain_dyna_q.py": (False, {
            "bonus": "it matches planning without the bonus (plain Dyna-Q)",
            "untried actions": "it matches untried actions never planned",
            "shortcut": "0 of 6 runs took the shortcut (more than 32 goals in the "
            "last 500 steps; at least 5)",
        }),
        "first_seen.py": (False, {
            "model": "after learn(0, 0, 1.58, 1, False), learn(0, 0, 0.61, 2, True): "
            "expected Q[0][0] = 0.6645, got 1.5132 (one state, one action: every "
            "planning update is of this pair): it matches planning with the first "
            "outcome seen for the pair: the model keeps the last (r, s1)",
            "bonus": "the model keeps the last (r, s1)",
        }),
        "hangs.py": (False, {
            "runs": "DynaQPlus(3, 1, 0.5, 0.9, 0, 3, 0.5): learn, Q: no answer within "
            "3 s",
        }),
    },
    "windy-king": {
        "wind_first.py": (False, {
            "four moves": "windy_model(4, False): 14 of 280 (s, a) differ; state (0, 3)"
            ", action down: expected {(0, 3): 1}, got {(1, 3): 1}",
            "optimal length": "windy_model(8, True): the optimal episode length on "
            "your model is 11.4787 steps, expected 11.8198",
        }),
        "loops.py": (True, {}),
        "numpy_model.py": (True, {}),
        "uses_package.py": (False, {
            "own code": "the file uses rlnotes: this project asks for the "
            "computation itself",
        }),
        "destination_wind.py": (False, {
            "four moves": "windy_model(4, False): 43 of 280 (s, a) differ; state "
            "(1, 2), action right: expected {(1, 3): 1}, got {(0, 3): 1}",
            "king's moves": "the wind is that of the column the agent leaves, not "
            "the one it enters",
            "optimal length": "windy_model(4, False): the optimal episode length on "
            "your model is 17.0000 steps, expected 15.0000",
        }),
        "wraps.py": (False, {
            "four moves": "state (0, 3), action up: expected {(0, 3): 1}, got "
            "{(6, 3): 1}",
            "stay": "a move or a push off the grid wraps around",
            "optimal length": "is 8.0000 steps, expected 15.0000",
        }),
        "per_axis.py": (False, {
            "king's moves": "state (0, 0), action up-right: expected {(0, 0): 1}, "
            "got {(0, 1): 1}",
            "stochastic wind": "a diagonal move that would leave the grid is "
            "blocked as a whole (the agent stays, then the wind blows), not clipped "
            "per axis",
        }),
        "overwrites.py": (False, {
            "probabilities": "windy_model(4, True): state (0, 3), action up: P sums "
            "to 0.3333: where two pushes of the wind land on the same cell",
            "stochastic wind": "expected {(0, 3): 1}, got {(0, 3): 0.333}",
            "optimal length": "windy_model(4, True): not measured, P is not a "
            "distribution",
        }),
        "calm_gusts.py": (False, {
            "stochastic wind": "a calm column (wind 0) has no gusts",
            "optimal length": "windy_model(4, True): the optimal episode length on "
            "your model is 25.6661 steps, expected 20.6283",
        }),
        "no_stay.py": (False, {
            "returns": "windy_model(9, False): P has shape (70, 8, 70), expected "
            "(70, 9, 70): the ninth action is 'stay'",
            "stay": "the ninth action is 'stay'",
        }),
        "goal_not_absorbing.py": (False, {
            "probabilities": "state (3, 7), action up: P sums to 0: the goal is "
            "absorbing, P[goal, a, goal] = 1",
            "SARSA": "not measured: windy_model(8, False) is not a usable model",
        }),
        "hangs.py": (False, {
            "runs": "windy_model(4, False): no answer within 3 s",
        }),
    },
    "mountain-car": {
        "pure_python.py": (True, {}),
        "numpy_agent.py": (True, {}),
        "ignores_epsilon.py": (False, {
            "exploring": "predicts with one largest q(s, .) chose it (100%; uniform: "
            "1/3, at most 80%): is epsilon used?",
        }),
        "uses_package.py": (False, {
            "own code": "the file uses rlnotes",
        }),
        "all_features.py": (False, {
            "terminal rule": "q(s, 0) = -0.6400 as expected, but 96 weights are off "
            "(15 of 15 steps are wrong): it matches a step on every weight of action a",
            "SARSA target": "the gradient of q(s, a) is 1 on the active tiles of s",
            "goal": "the first episode at the goal was 0, 0, 0, 0",
        }),
        "not_divided.py": (False, {
            "terminal rule": "expected q(s, 0) = -0.6400, got -2.5600 (15 of 15 steps "
            "are wrong): it matches a step of alpha on each active weight",
            "SARSA target": "divide alpha by the number of tilings",
            "goal": "not measured",
        }),
        "bootstrap_terminal.py": (False, {
            "terminal rule": "expected q(s, 2) = -0.4000, got -0.4804: it matches a "
            "bootstrap from q(s1, .) on a terminal step",
            "episodes": "after t=True the target is r alone",
        }),
        "draw_twice.py": (False, {
            "SARSA target": "predict(s1) returned 2: expected q(s, 2) = -0.4950, got "
            "-0.6272 (17 of 30 steps are wrong): it matches a bootstrap from another "
            "action than the one predict(s1) returned: draw A' once, and take it",
            "episodes": "draw A' once",
        }),
        "q_learning.py": (False, {
            "SARSA target": "it matches Q-learning's target r + discount max_b "
            "q(s1, b)",
            "episodes": "SARSA bootstraps from q(s1, a1)",
        }),
        "no_offsets.py": (False, {
            "tiles": ".tiles([0.0772]): expected [0, 6, 13], got [0, 6, 12]: every "
            "tiling gives the same tile: are the offsets applied?",
        }),
        "hangs.py": (False, {
            "runs": "learn, predict, w: no answer within 3 s",
        }),
    },
}  # fmt: skip

CASES = [(p, name) for p, files in EXPECTED.items() for name in sorted(files)]


def load(path: Path):
    """The module in the file ``path``, imported in this process (the calibration
    scripts' way, beside the sandboxed grader)."""
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _mistakes(project: str) -> dict:
    """``mistakes.json`` of a project: wrong submissions as one mistake each in
    a correct one (``base``), ``{name: {"doc": ..., "replace": [[old, new]]}}``."""
    path = SUBMISSIONS / project / "mistakes.json"
    return json.loads(path.read_text()) if path.exists() else {"mistakes": {}}


def submission_file(project: str, name: str, folder: Path) -> Path:
    """The file of a submission: in tests/submissions/<project>/, or written to
    ``folder`` from its entry in ``mistakes.json``."""
    path = SUBMISSIONS / project / name
    if path.exists():
        return path
    spec = _mistakes(project)
    text = (SUBMISSIONS / project / spec["base"]).read_text()
    mistake = spec["mistakes"][name]
    lines = text.splitlines(keepends=True)
    text = "".join([f'"""{mistake["doc"]}"""\n', *lines[1:]])
    for old, new in mistake["replace"]:
        assert text.count(old) == 1, (name, old)
        text = text.replace(old, new)
    (folder / name).write_text(text)
    return folder / name


@pytest.mark.parametrize("project", sorted(EXPECTED))
def test_every_submission_has_an_expectation(project):
    files = [p.name for p in (SUBMISSIONS / project).glob("*.py")]
    assert sorted(EXPECTED[project]) == sorted(
        files + list(_mistakes(project)["mistakes"])
    )


@pytest.mark.parametrize(("project", "name"), CASES)
def test_submission_verdict_and_message(project, name, tmp_path):
    passes, messages = EXPECTED[project][name]
    limits = HANG_LIMITS if name.startswith("hangs") else None
    report = functions.grade(
        grade.PROJECTS[project], submission_file(project, name, tmp_path), limits=limits
    )
    text = report.text()
    assert report.passed is passes, text
    found = {c.name: c for c in report.criteria}
    for key, fragment in messages.items():
        assert key in found and not found[key].passed, text
        assert fragment in " ".join([found[key].detail, *found[key].notes]), text
    assert all(c.detail for c in report.criteria if not c.passed)


def test_the_command_line_runs_a_project_and_lists_them(capsys):
    path = SUBMISSIONS / "mrp-values" / "solve.py"
    assert grade.main(["mrp-values", str(path)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("rlnotes.grade mrp-values: solve.py")
    assert out.rstrip().endswith("RESULT: PASS (all 6 criteria)")
    with pytest.raises(SystemExit):
        grade.main(["--help"])
    help_text = capsys.readouterr().out
    for name, project in grade.PROJECTS.items():
        assert name in help_text and project.function in help_text
    with pytest.raises(SystemExit):
        grade.main(["mrp-values", "--help"])
    help_text = capsys.readouterr().out
    for words in ["mrp_values(P, R, gamma)", "row-stochastic", "absorbing",
                  f"{mrp_values.TOLERANCE:g} * (1 + max |V*|)", "student MRP",
                  "own code", "nobody"]:  # fmt: skip
        assert words in help_text, words


def test_a_file_alone_is_still_chapter_8s_assignment():
    done = subprocess.run(
        [sys.executable, "-m", "rlnotes.grade", str(SUBMISSIONS / "correct.py"),
         "--rules-only", "--agent", "SarsaAgent"],
        capture_output=True, text=True, check=False, timeout=60,
    )  # fmt: skip
    assert done.returncode == 0, done.stdout
    assert "chapter 8: SARSA and Q-learning" in done.stdout


def test_only_plain_data_crosses_the_pipe(tmp_path):
    path = tmp_path / "odd.py"
    path.write_text(
        "import numpy as np\n\n\ndef mrp_values(P, R, gamma):\n"
        "    assert type(P) is np.ndarray and P.dtype == float\n"
        "    return [np.float32(1.0), object()]\n"
    )
    report = functions.grade(grade.PROJECTS["mrp-values"], path)
    found = {c.name: c for c in report.criteria}
    assert "returned object <object object" in found["student MRP"].notes[0]


def test_the_hidden_cases_are_fixed_and_solvable():
    first, again = mrp_values.cases(), mrp_values.cases()
    for group, rows in first.items():
        for (name, P, R, gamma, _), (_, P2, R2, _, _) in zip(
            rows, again[group], strict=True
        ):
            assert np.array_equal(P, P2) and np.array_equal(R, R2), name
            assert np.allclose(P.sum(axis=1), 1.0) and 0 <= gamma <= 1, name
    assert sum(map(len, first.values())) == 15


def test_the_policy_values_cases_are_fixed_and_solvable():
    """The hidden cases are the same on every call, each pi a policy of its MDP,
    and with gamma = 1 every state reaches a terminal one (the package solves
    them); the student MDP's first case is the chapter's printed V_pi."""
    first, again = policy_values.cases(), policy_values.cases()
    for group, rows in first.items():
        for case, other in zip(rows, again[group], strict=True):
            name, P, R, gamma, pi, allowed, _ = case
            same = zip(case[1:6], other[1:6], strict=True)
            assert all(np.array_equal(x, y) for x, y in same), name
            assert np.allclose(P.sum(axis=2)[allowed], 1.0), name
            assert np.allclose(pi.sum(axis=1), 1.0) and (pi[~allowed] == 0).all()
            assert 0.5 <= gamma <= 1, name
            V, Q = policy_values.expected(P, R, gamma, pi, allowed)
            assert np.isfinite(V).all() and np.isfinite(Q[allowed]).all(), name
    assert sum(map(len, first.values())) == 16
    student = first["student MDP"][0]
    V, _ = policy_values.expected(*student[1:6])
    assert np.round(V, 1).tolist() == [-1.3, 2.7, 7.4, -2.3, 0.0]


def test_the_policy_values_tolerance_separates_sweeps_from_solves():
    """On every hidden case the exact answer passes with its advantage, and 10
    sweeps from V = 0 and the answer of each known mistake fail unless they are
    exact there (the diligent policy's episodes end within 3 steps); 10 sweeps
    are recognised as such (benchmarks/grade_policy_values.py: other seeds)."""
    for rows in policy_values.cases().values():
        for case in rows:
            V, Q = policy_values.expected(*case[1:6])
            assert policy_values.check_case(case, V, Q) == ""
            assert policy_values.advantage(case, V, Q) == ""
            _, P, R, gamma, pi, _, _ = case
            W = np.zeros_like(V)
            for _ in range(10):
                W = (pi * (R + gamma * P @ W)).sum(axis=1)
            message = policy_values.check_case(case, W, R + gamma * P @ W)
            exact = np.abs(W - V).max() < 1e-12  # episodes of at most 10 steps
            assert exact or "stopped too early" in message, message
            for _, wrong in policy_values.mistakes(gamma):
                other = wrong(*case[1:6])
                if other is not None and np.abs(other - V).max() > 1e-12:
                    assert policy_values.check_case(case, other, Q, explain=False)


def test_the_gridworld_grader_reads_types_spaces_and_keywords(tmp_path):
    """Through the sandbox the grader sees what gymnasium's env checker looks at:
    a list observation and an int flag fail *returns*, a Box space fails
    *spaces*; what crosses the pipe is plain data, so the dynamics still pass."""
    source = (SUBMISSIONS / "gridworld-env" / "table.py").read_text()
    odd = source.replace("return self.cell, {}", "return list(self.cell), {}")
    odd = odd.replace(
        "return self.cell, reward, terminated, truncated, {}",
        "return self.cell, reward, int(terminated), truncated, {}",
    )
    odd = odd.replace("self.action_space = spaces.Discrete(4)",
                      "self.action_space = spaces.Box(0, 3, (1,))")  # fmt: skip
    assert odd.count("list(self.cell)") == 1 and "Box" in odd and "int(term" in odd
    path = tmp_path / "odd.py"
    path.write_text(odd)
    report = functions.grade(grade.PROJECTS["gridworld-env"], path)
    found = {c.name: c for c in report.criteria}
    assert (
        "action_space is Box(0.0, 3.0, (1,), float32), expected Discrete(4)"
        in (found["spaces"].notes[0])
    )
    notes = " ".join(found["returns"].notes)
    assert "reset(seed=0) returned tuple[list[int, int], dict]" in notes
    assert "step(0) returned tuple[tuple[int, int], float, int, bool, dict]" in notes
    assert found["dynamics"].passed and found["seeding"].passed, report.text()


def test_a_notebook_class_on_a_library_base_brings_its_own_cells(tmp_path):
    """A class defined in a notebook (a module without a file) is graded from the
    cells of its methods; a base from a library (gymnasium.Env) is not copied."""
    import linecache
    import types

    from rlnotes.grading.source import source_file

    code = (
        "import gymnasium\n\n\nclass Env4(gymnasium.Env):\n"
        "    def step(self, action):\n        return action\n"
    )
    cell = "<notebook cell 1>"
    linecache.cache[cell] = (len(code), None, code.splitlines(True), cell)
    module = types.ModuleType("notebook")
    exec(compile(code, cell, "exec"), module.__dict__)  # noqa: S102 - a notebook cell
    assert source_file(module, ["Env4"], tmp_path).read_text() == code + "\n"


def test_the_slip_bounds_fail_a_correct_environment_rarely():
    """Each outcome's share is binomial: outside slip_bounds with probability
    below 1e-5 per outcome (exact binomial tails), so a correct environment fails
    *slip* (6 outcomes) with probability below 1e-4; a slip to each side of
    0.2 (the double_slip submission) puts the intended share 22 sd away."""
    from scipy.stats import binom

    n, total = gridworld_env.SAMPLES, 0.0
    for p in (0.8, 0.1, 0.1):
        low, high = gridworld_env.slip_bounds(p)
        tail = binom.cdf(np.ceil(low * n) - 1, n, p) + binom.sf(
            np.floor(high * n), n, p
        )
        assert tail < 1e-5, (p, tail)
        total += 2 * tail
    assert total < 1e-4
    low, high = gridworld_env.slip_bounds(0.8)
    assert (
        binom.cdf(np.floor(high * n), n, 0.6) - binom.cdf(np.ceil(low * n) - 1, n, 0.6)
        < 1e-50
    )


def _greedy(p_h, goal, V, last):
    """Stakes greedy on ``V`` with ties within gambler.TIE, the first or the last."""
    s, stakes = np.arange(1, goal)[:, None], np.arange(1, goal // 2 + 1)[None, :]
    W = V.copy()
    W[goal] = 1.0
    win, lose = W[np.minimum(s + stakes, goal)], W[np.maximum(s - stakes, 0)]
    allowed = stakes <= np.minimum(s, goal - s)
    Q = np.where(allowed, p_h * win + (1 - p_h) * lose, -np.inf)
    near = Q >= Q.max(axis=1, keepdims=True) - gambler.TIE * (1 - 1e-9)
    pick = near.shape[1] - 1 - near[:, ::-1].argmax(axis=1) if last else near.argmax(1)
    return np.concatenate([[0], pick + 1, [0]])


@pytest.mark.parametrize(("p_h", "goal"), gambler.CASES)
def test_a_v_within_tolerance_and_its_greedy_stakes_pass(p_h, goal):
    """The policy tolerance, 2 TOLERANCE_V + TIE, is what a correct submission
    needs: V* moved by up to TOLERANCE_V (random and one-sided), with ties within
    TIE broken either way, passes V, policy and policy value."""
    goal = goal or 100
    _, star, _ = gambler.solution(p_h, goal)
    rng = np.random.default_rng(7)
    shifts = [rng.choice([-1.0, 1.0], size=goal + 1) for _ in range(20)]
    shifts += [rng.uniform(-1, 1, size=goal + 1) for _ in range(20)]
    shifts += [np.ones(goal + 1), -np.ones(goal + 1), (-1.0) ** np.arange(goal + 1)]
    for shift in shifts:
        V = star + gambler.TOLERANCE_V * (1 - 1e-9) * shift
        assert gambler.check_v(p_h, goal, V) == ""
        for last in (False, True):
            policy = _greedy(p_h, goal, V, last)
            assert gambler.check_policy(p_h, goal, policy) == ""
            assert gambler.check_value(p_h, goal, policy) == ""


def _worst_accepted(mdp, star, Q, goal):
    """The least value of a policy made of stakes the policy criterion accepts."""
    ok = Q >= Q.max(axis=1, keepdims=True) - gambler.TOLERANCE_Q
    W = star.copy()
    for _ in range(100_000):
        new = np.where(ok, q_from_v(mdp, W), np.inf)[1:goal].min(axis=1)
        change = np.abs(new - W[1:goal]).max()
        W[1:goal] = new
        if change < 1e-15:
            return W
    raise AssertionError("no convergence")


@pytest.mark.parametrize(("p_h", "goal"), gambler.CASES)
def test_accepted_stakes_are_ties_and_wrong_ones_are_far(p_h, goal):
    """On the hidden cases the stakes within TOLERANCE_Q of the best are exact ties
    (no policy of accepted stakes loses more than 1e-15, far below TOLERANCE_PI:
    the policy and policy value criteria agree), and the smallest gap of a stake
    that is not optimal is 1.97e-5 (at p_h = 0.55), 1.6 x TOLERANCE_Q."""
    goal = goal or 100
    mdp, star, Q = gambler.solution(p_h, goal)
    gap = (Q.max(axis=1, keepdims=True) - Q)[1:goal]
    gap = gap[np.isfinite(gap)]
    assert not ((gap > 1e-12) & (gap <= gambler.TOLERANCE_Q)).any()
    assert gap[gap > 1e-12].min() > 1.6 * gambler.TOLERANCE_Q
    worst = _worst_accepted(mdp, star, Q, goal)
    assert (star - worst).max() < 1e-15 < gambler.TOLERANCE_PI


def test_the_bandit_grader_measures_locally_what_it_measures_in_the_sandbox():
    """benchmarks/grade_bandit.py calibrates with LocalObjects: the same agents,
    seeded alike, give the shares the sandboxed grader reports."""
    path = SUBMISSIONS / "bandit" / "pure_python.py"
    report = functions.grade(grade.PROJECTS["bandit"], path)
    found = {c.name: c.detail for c in report.criteria}
    module = load(path)
    share = bandit.track(functions.LocalObjects(module.EpsilonGreedy))
    assert f"in {share['constant']:.1%} of the last" in found["tracking"]
    assert f"sample averages in {share['sample']:.1%}" in found["tracking"]
    assert share["constant"] >= bandit.TRACKING > share["sample"]


def test_a_class_project_reports_a_missing_class_and_bad_methods(tmp_path):
    path = tmp_path / "odd.py"
    path.write_text(
        "class Greedy:\n    pass\n\n\nclass EpsilonGreedy:\n"
        "    def __init__(self, k):\n        pass\n\n"
        "    @staticmethod\n    def act():\n        return 0\n"
    )
    report = functions.grade(grade.PROJECTS["bandit"], path)
    api = {c.name: c for c in report.criteria}["API"]
    assert not api.passed
    for words in ["EpsilonGreedy(k) cannot be called as EpsilonGreedy(k, epsilon, "
                  "alpha=..., seed=...)", "act must be a plain method",
                  "learn(self, a, r) is not defined"]:  # fmt: skip
        assert words in api.detail, api.detail
    path.write_text("class Greedy:\n    pass\n")
    report = functions.grade(grade.PROJECTS["bandit"], path)
    assert "class EpsilonGreedy not found (classes in the file: Greedy)" in (
        report.criteria[-1].detail
    )


def test_first_visit_is_unbiased_on_the_graders_own_episodes():
    """The verdict of *unbiased* is not random (fixed episodes): the reference
    answers pass it with a wide margin, and the two estimates swapped fail."""

    def reference(episodes, n, gamma, first_visit, what):
        return mc_visits.expected(episodes, n, gamma, first_visit)

    def swapped(episodes, n, gamma, first_visit, what):
        return mc_visits.expected(episodes, n, gamma, not first_visit)

    V = 1 / (1 - mc_visits.STAY)
    m1, se1, m2, se2 = mc_visits.biased_means(reference)
    assert abs(m1 - V) < 1.5 * se1 and abs(m2 - (V + 1) / 2) < 1.5 * se2
    m1, se1, m2, se2 = mc_visits.biased_means(swapped)
    assert abs(m1 - V) > 10 * se1 and abs(m2 - (V + 1) / 2) > 5 * se2
    # every-visit's estimate from an episode of k steps is (k + 1) / 2
    for k in (1, 2, 7):
        episode = [[0, 1.0, 0]] * (k - 1) + [[0, 1.0, 1]]
        assert mc_visits.expected([episode], 2, 1.0, False)[0] == (k + 1) / 2


def test_the_nstep_graders_replay_is_the_packages_n_step_sarsa():
    """The grader's own replay of n-step SARSA (the expected Q of its rule
    checks) ends where rlnotes.offpolicy.n_step_sarsa, on-policy, ends on the
    same episodes of the random walk; and the replay's mistakes differ from it."""
    walk = rl.examples.random_walk()
    b = rl.uniform_policy(walk)
    streams = rl.offpolicy.behaviour_streams(walk, b, 1, 15, start=3, seed=4)
    s, a, r, s1, done, length = (x[0] for x in streams.astuple())
    steps = [
        (int(s[i]), int(a[i]), float(r[i]), int(s1[i]), bool(done[i]),
         None if done[i] else int(a[i + 1]))
        for i in range(int(length))
    ]  # fmt: skip
    shape = (walk.n_states, walk.n_actions)
    for n, lr in ((1, 0.5), (2, 0.3), (4, 0.2)):
        ours = nstep_sarsa.replay(steps, n, lr, walk.gamma, shape=shape)[-1]
        package = rl.offpolicy.n_step_sarsa(walk, streams, b, b, n, lr)[0]
        np.testing.assert_allclose(ours, package, atol=1e-12)
        for mistake in ("n + 1", "no flush", "one-step") if n > 1 else ("n + 1",):
            wrong = nstep_sarsa.replay(steps, n, lr, walk.gamma, mistake, shape=shape)
            assert np.abs(wrong[-1] - package).max() > 1e-3


def test_the_nstep_grader_measures_locally_what_it_measures_in_the_sandbox():
    """benchmarks/grade_nstep.py calibrates with LocalObjects: the same agents,
    seeded alike, give the speed the sandboxed grader reports."""
    path = SUBMISSIONS / "nstep-sarsa" / "pure_python.py"
    report = functions.grade(grade.PROJECTS["nstep-sarsa"], path)
    found = {c.name: c.detail for c in report.criteria}
    module = load(path)
    speed = nstep_sarsa.corridor_speed(functions.LocalObjects(module.NStepSarsa))
    assert f"took {speed:.1f} steps on average" in found["speed"]
    assert speed <= nstep_sarsa.SPEED


def test_the_weighted_is_cases_hold_what_the_contract_names():
    """The hidden cases have rho = 0 episodes and a state that only such episodes
    visit (weighted IS: 0 there), and every mistake the grader names changes the
    answer of some case, each way it applies to."""
    rows = weighted_is.cases()
    assert [r[0] for r in rows] == [r[0] for r in weighted_is.cases()]
    zero = [weighted_is.expected(*r[1:], True)[weighted_is.zero_weight_states(*r[1:5])]
            for r in rows]  # fmt: skip
    assert sum(z.size for z in zero) >= 3 and all((z == 0).all() for z in zero)
    assert weighted_is.zero_weight_states(*rows[-1][1:5]).tolist() == [0, 0, 1, 0, 0]
    for mistake in weighted_is.MISTAKES:
        for weighted in (False, True):
            if mistake in ("nonzero", "weighted") and weighted:
                continue
            if mistake == "ordinary" and not weighted:
                continue
            moved = [
                np.abs(weighted_is.expected(*r[1:], weighted, mistake)
                       - weighted_is.expected(*r[1:], weighted)).max() > 1e-6
                for r in rows
            ]  # fmt: skip
            assert any(moved), (mistake, weighted)


def test_weighted_is_has_the_lower_error_on_the_graders_own_episodes():
    """*lower error* is not random (fixed episodes): the package's estimators pass
    it by a factor of 5; ordinary IS under both names fails it; and the grader's
    mean squared errors are the ones rlnotes.offpolicy computes from the same
    episodes' ratios and returns."""

    def reference(episodes, pi, b, n, gamma, weighted, what):
        return weighted_is.expected(episodes, pi, b, n, gamma, weighted)

    def ordinary(episodes, pi, b, n, gamma, weighted, what):
        return weighted_is.expected(episodes, pi, b, n, gamma, False)

    m_o, m_w = weighted_is.mse(reference)
    assert m_w < m_o / 5
    same = weighted_is.mse(ordinary)
    assert same[0] == same[1] == m_o
    rng = np.random.default_rng(weighted_is.SEED + 1)
    pi, b = weighted_is.example_5_4_policies()
    rho, G = [], []
    for _ in range(weighted_is.RUNS):
        batch = weighted_is.blackjack_case(weighted_is.EPISODES, rng)
        rho.append(
            [
                weighted_is.episode_ratio(
                    pi, b, np.array([x[0] for x in e]), np.array([x[1] for x in e])
                )
                for e in batch
            ]
        )
        G.append([e[-1][2] for e in batch])  # fmt: skip
    v = rl.experiments.example_5_4_value()
    op = rl.offpolicy
    for estimate, m in ((op.ordinary_is, m_o), (op.weighted_is, m_w)):
        assert np.isclose(((estimate(rho, G)[:, -1] - v) ** 2).mean(), m, rtol=1e-12)


class _PackageDynaQPlus:
    """rlnotes.planning.DynaQPlusAgent behind the project's API (Q as rows)."""

    def __init__(self, n_states, n_actions, lr, discount, epsilon, n, kappa, seed=None):
        self.agent = rl.planning.DynaQPlusAgent(
            lr, discount, n_actions=n_actions, epsilon=epsilon, planning_steps=n,
            kappa=kappa, seed=seed,
        )  # fmt: skip
        self.n_states = n_states

    @property
    def Q(self):
        return [self.agent.Q.peek(s).tolist() for s in range(self.n_states)]

    def predict(self, s):
        return self.agent.predict(s)

    def learn(self, s, a, r, s1, t):
        self.agent.learn(s, a, r, s1, t)


def test_the_dyna_q_plus_rules_are_the_packages_agent():
    """The grader's expected Q (its replays and closed forms) are what
    rl.planning.DynaQPlusAgent computes: every rule criterion passes for it."""
    found = list(dyna_q_plus.criteria(functions.LocalObjects(_PackageDynaQPlus)))
    rules = [o for o in found if o.name != "shortcut"]
    assert [o.name for o in rules] == [
        "Q-learning",
        "model",
        "bonus",
        "untried actions",
    ]
    assert all(o.passed for o in found), [o.notes for o in found if not o.passed]


def test_the_dyna_q_plus_mistakes_differ_from_the_rule():
    """Every wrong variant the grader names changes a scripted answer."""
    rng = np.random.default_rng(0)
    script = dyna_q_plus.model_script(rng)
    right = dyna_q_plus.model_values(script, 3, 0.5, 0.9)
    assert dyna_q_plus.model_values(script, 3, 0.5, 0.9, "first seen") != right
    script = dyna_q_plus.bonus_script(rng)
    right = dyna_q_plus.bonus_values(script, 0.5)
    for mistake in ("no bonus", "kappa tau", "tau since first try", "tau since start",
                    "first seen"):  # fmt: skip
        wrong = dyna_q_plus.bonus_values(script, 0.5, mistake)
        assert any(
            np.abs(w - g).max() > 1e-3 for w, g in zip(wrong, right, strict=True)
        ), mistake
    for mistake in ("untried not planned", "untried terminal", "untried no bonus"):
        assert dyna_q_plus.untried_value(3, 1.0, 0.5, 0.5, mistake) != (
            dyna_q_plus.untried_value(3, 1.0, 0.5, 0.5)
        )


def test_the_dyna_q_plus_grader_measures_locally_what_it_measures_in_the_sandbox():
    """benchmarks/grade_dyna_q_plus.py calibrates with LocalObjects: the same
    agents, seeded alike, reach the goals the sandboxed grader reports."""
    path = SUBMISSIONS / "dyna-q-plus" / "pure_python.py"
    report = functions.grade(grade.PROJECTS["dyna-q-plus"], path)
    found = {c.name: c.detail for c in report.criteria}
    spec = importlib.util.spec_from_file_location("pure_python", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    result = dyna_q_plus.shortcut(functions.LocalObjects(module.DynaQPlus))
    assert f"goals {result['goals']}" in found["shortcut"]
    assert sum(g > dyna_q_plus.MOST for g in result["goals"]) >= dyna_q_plus.NEED


def test_the_windy_grader_accepts_the_packages_model_and_its_dp_lengths():
    # the exact criteria pass on the package's own arrays, and the DP lengths are
    # the exercises' answers: 15 steps, 7 with king's moves (S&B), 7 with "stay"
    for name, moves, stochastic in windy_king.CASES:
        mdp = windy_king.expected(moves, stochastic)
        assert windy_king.check_model(name, moves, stochastic, mdp.P, mdp.R) == ""
    lengths = [windy_king.optimal_length(windy_king.expected(m, False))
               for m in (4, 8, 9)]  # fmt: skip
    assert lengths == [15.0, 7.0, 7.0]
    # the grader's SARSA runs on the correct model, with their margin
    runs = windy_king.sarsa_lengths(windy_king.expected(8, False))
    assert max(runs) <= windy_king.MAX_LENGTH / 1.5, runs


def test_the_mountain_car_graders_step_is_the_packages_linear_sarsa():
    """The grader's one step of semi-gradient SARSA (its rule checks' expected w)
    is rlnotes.fa.LinearSarsaAgent's update with lr = alpha / tilings, on
    episodes of 7 steps at epsilon 0.5; the steps of two of its mistakes differ."""
    box = ([-1.0, 0.0], [1.0, 10.0])
    coder = rl.fa.TileCoder(*box, tiles=4, tilings=4)
    agent = rl.fa.LinearSarsaAgent(coder, 3, 0.5 / 4, 0.9, epsilon=0.5, seed=3)
    rng = np.random.default_rng(0)
    s = rng.uniform(*box)
    a = agent.predict(s)
    for k in range(42):
        w = agent.w.copy()
        s1, r, t = rng.uniform(*box), float(rng.normal()), k % 7 == 6
        agent.learn(s, a, r, s1, t)
        a1 = None if t else agent.predict(s1)
        args = (w, coder(s), coder(s1), a, r, t, a1, 0.5, 0.9)
        np.testing.assert_allclose(agent.w, mountain_car.step(*args), atol=1e-12)
        for mistake in ("not divided", "all features"):
            assert np.abs(mountain_car.step(*args, mistake) - agent.w).max() > 1e-6
        s, a = (rng.uniform(*box), None) if t else (s1, a1)
        a = agent.predict(s) if a is None else a


def benchmark_calibration():
    """benchmarks/calibration.py, the loader the calibration scripts share."""
    return load(Path(__file__).parents[1] / "benchmarks" / "calibration.py")


def test_the_package_built_mountain_car_agent_fails_only_own_code():
    path = SUBMISSIONS / "mountain-car" / "uses_package.py"
    report = functions.grade(grade.PROJECTS["mountain-car"], path)
    assert [c.name for c in report.criteria if not c.passed] == ["own code"]


def test_the_mountain_car_grader_measures_locally_what_it_measures_in_the_sandbox():
    """benchmarks/grade_mountain_car.py checks its replica with LocalObjects: the
    same agents, seeded alike, give the episodes the sandboxed grader reports."""
    path = SUBMISSIONS / "mountain-car" / "numpy_agent.py"
    report = functions.grade(grade.PROJECTS["mountain-car"], path)
    found = {c.name: c.detail for c in report.criteria}
    cls = benchmark_calibration().submitted_class(path.parent, path.stem, "TileSarsa")
    runs = mountain_car.mountain_car(functions.LocalObjects(cls))
    first = ", ".join(map(str, runs.first_goal))
    assert f"the first episode at the goal was {first} (" in found["goal"]
    assert f"took {runs.mean_steps():.0f} steps on average" in found["steps"]
    assert runs.mean_steps() <= mountain_car.STEPS
