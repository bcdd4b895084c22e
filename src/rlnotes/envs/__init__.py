"""Views of the tabular core: grid worlds, the book's examples, gymnasium envs.

:mod:`~rlnotes.envs.grid` and :mod:`~rlnotes.envs.examples` build models;
:mod:`~rlnotes.envs.environments` wraps them as gymnasium environments, whose names
this package re-exports (``rl.envs.MDPEnv``, ``rl.envs.GridWorldEnv``, ...).
"""

from . import environments
from .environments import *  # noqa: F403  (the envs, as rl.envs.X)

__all__ = list(environments.__all__)
