"""The package's own agents, re-exported (n_actions is keyword-only there)."""

import rlnotes as rl

QLearningAgent, SarsaAgent = rl.agents.QLearningAgent, rl.agents.SarsaAgent

__all__ = ["QLearningAgent", "SarsaAgent"]
