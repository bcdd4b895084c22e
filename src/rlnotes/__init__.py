"""rlnotes: tabular reinforcement learning for the rlnotes course book.

The core is the tabular model (``MarkovChain``, ``MRP``, ``MDP``); dynamic
programming (:mod:`rlnotes.dp`) and the classic examples (:mod:`rlnotes.examples`)
are built on it. Importing the package registers its gymnasium environments
(:mod:`rlnotes.envs`) by string entry point, e.g.
``gymnasium.make("rlnotes/Maze-5x5-v0")``; ``gymnasium.make("rlnotes:rlnotes/...")``
works even before ``import rlnotes``.

``import rlnotes`` loads the models and gymnasium's registry only; every submodule
(``rl.dp``, ``rl.plotting`` and with it matplotlib, ``rl.envs``, ...) is imported
on first use, so that the import stays fast.
"""

import importlib

from . import _registration
from .loop import run_episodes
from .models import MDP, MRP, MarkovChain, q_from_v
from .policies import (
    check_policy,
    deterministic_policy,
    greedy_policy,
    uniform_policy,
)
from .returns import discounted_return, returns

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
_LAZY = (
    "agents",
    "bandits",
    "batch",
    "blackjack",
    "chains",
    "control",
    "dp",
    "envs",
    "examples",
    "experiments",
    "fa",
    "grid",
    "helpers",
    "mc",
    "offpolicy",
    "planning",
    "plotting",
    "runs",
    "schedules",
    "td",
    "traces",
    "wrappers",
)

_registration.register_envs()


def __getattr__(name: str):
    """Import a lazy submodule (see ``_LAZY``) on first access."""
    if name in _LAZY:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
