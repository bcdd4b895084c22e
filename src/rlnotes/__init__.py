"""rlnotes: tabular reinforcement learning for the rlnotes course book.

The core is the tabular model (``MarkovChain``, ``MRP``, ``MDP``); dynamic
programming and the classic examples are built on it. The subpackages are layers,
each importing only from those before it:

- :mod:`rlnotes.mdp`: models, chains, policies, returns, dp;
- :mod:`rlnotes.envs`: grid worlds, the book's examples, gymnasium environments;
- :mod:`rlnotes.learn`: the agent loop, agents, control rules, MC, TD, traces,
  batch, vectorised runs, off-policy, planning, function approximation;
- :mod:`rlnotes.games`: the k-armed testbed, blackjack;
- :mod:`rlnotes.experiments`: the drivers of the book's figures;
- :mod:`rlnotes.plotting`, :mod:`rlnotes.grading` and :mod:`rlnotes.grade`.

The chapters' names stay short: ``rl.dp`` is :mod:`rlnotes.mdp.dp`, ``rl.agents``
is :mod:`rlnotes.learn.agents`, and so on (``_LAZY`` below). Importing the package
registers its gymnasium environments by string entry point, e.g.
``gymnasium.make("rlnotes/Maze-5x5-v0")``; ``gymnasium.make("rlnotes:rlnotes/...")``
works even before ``import rlnotes``.

``import rlnotes`` loads the models and gymnasium's registry only; every submodule
(``rl.dp``, ``rl.plotting`` and with it matplotlib, ``rl.envs``, ...) is imported
on first use, so that the import stays fast.
"""

import importlib

from . import _registration
from .learn.loop import run_episodes
from .mdp.models import MDP, MRP, MarkovChain, q_from_v
from .mdp.policies import (
    check_policy,
    deterministic_policy,
    greedy_policy,
    uniform_policy,
)
from .mdp.returns import discounted_return, returns

__all__ = [
    "MDP",
    "MRP",
    "MarkovChain",
    "agents",
    "bandits",
    "batch",
    "blackjack",
    "check_policy",
    "control",
    "deterministic_policy",
    "discounted_return",
    "dp",
    "envs",
    "examples",
    "experiments",
    "fa",
    "greedy_policy",
    "grid",
    "helpers",
    "loop",
    "mc",
    "offpolicy",
    "planning",
    "plotting",
    "q_from_v",
    "returns",
    "run_episodes",
    "runs",
    "schedules",
    "td",
    "traces",
    "uniform_policy",
    "wrappers",
]

__version__ = "0.1.0"

#: Submodules imported on first access (``rl.dp``, ``from rlnotes import envs``),
#: so that ``import rlnotes`` loads only the models and what they need.
_LAZY = {
    "agents": "learn.agents",
    "bandits": "games.bandits",
    "batch": "learn.batch",
    "blackjack": "games.blackjack",
    "chains": "mdp.chains",
    "control": "learn.control",
    "dp": "mdp.dp",
    "envs": "envs",
    "examples": "envs.examples",
    "experiments": "experiments",
    "fa": "learn.fa",
    "grid": "envs.grid",
    "helpers": "learn.helpers",
    "loop": "learn.loop",
    "mc": "learn.mc",
    "models": "mdp.models",
    "offpolicy": "learn.offpolicy",
    "planning": "learn.planning",
    "plotting": "plotting",
    "policies": "mdp.policies",
    "returns": "mdp.returns",
    "runs": "learn.runs",
    "schedules": "learn.schedules",
    "td": "learn.td",
    "traces": "learn.traces",
    "wrappers": "learn.wrappers",
}

_registration.register_envs()


def __getattr__(name: str):
    """Import a lazy submodule (see ``_LAZY``) on first access."""
    if name in _LAZY:
        return importlib.import_module(f".{_LAZY[name]}", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
