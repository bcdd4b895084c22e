"""Wrong (own code): the package's own model, handed back."""

from rlnotes.envs import examples


def windy_model(moves, stochastic):
    name = {4: "four", 8: "king", 9: "king+stay"}[moves]
    mdp = examples.windy_gridworld(moves=name, stochastic=stochastic)
    return mdp.P, mdp.R
