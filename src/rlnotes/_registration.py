"""The package's gymnasium ids, registered without importing gymnasium first.

gymnasium keeps its ids in a plain dict filled by ``gymnasium.register``; since
1.0 it no longer loads third-party ids from entry points, so a package registers
by calling ``register`` itself. Importing gymnasium costs about as much as the
rest of ``import rlnotes``, and most uses of the package (the models, dynamic
programming) never need it. So :func:`register_when_imported` registers the ids
at once if gymnasium is already imported, and otherwise installs a one-shot
import hook that registers them right after gymnasium's own ``__init__`` has
run. Either way ``import rlnotes`` followed by
``gymnasium.make("rlnotes/Maze-5x5-v0")`` works, in any order of imports.
"""

from __future__ import annotations

import sys

#: id -> (entry point, max_episode_steps): every id has a step limit.
ENV_IDS = {
    "rlnotes/Maze-5x5-v0": ("rlnotes.envs:MazeEnv", 200),  # the lecture's MAX_STEPS
    "rlnotes/Assignment-v0": ("rlnotes.envs:AssignmentEnv", 200),
    "rlnotes/WindyGridworld-v0": ("rlnotes.envs:WindyGridworldEnv", 10_000),
    "rlnotes/RandomWalk-v0": ("rlnotes.envs:RandomWalkEnv", 1_000),
    "rlnotes/GridWorld4x3-v0": ("rlnotes.envs:GridWorld4x3Env", 1_000),
}


def register_envs(gymnasium=None) -> None:
    """Register the ids of ``ENV_IDS`` with gymnasium (once; safe to call again)."""
    if gymnasium is None:
        import gymnasium

    for env_id, (entry_point, max_steps) in ENV_IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(
                id=env_id, entry_point=entry_point, max_episode_steps=max_steps
            )


class _RegisterAfterImport:
    """A ``sys.meta_path`` finder that finds nothing itself: when ``gymnasium``
    is being imported it lets the other finders locate it and wraps that loader's
    ``exec_module`` so that :func:`register_envs` runs once the module is ready."""

    rlnotes_hook = True

    def find_spec(self, name, path=None, target=None):
        if name != "gymnasium":
            return None
        for finder in sys.meta_path:
            find = getattr(finder, "find_spec", None)
            if finder is self or find is None:
                continue
            spec = find(name, path, target)
            if spec is not None:
                break
        else:
            return None
        loader = spec.loader
        if isinstance(loader, type) or not hasattr(loader, "__dict__"):
            return spec  # not a per-module loader object: leave it alone
        exec_module = loader.exec_module

        def exec_then_register(module):
            try:
                exec_module(module)
            finally:
                loader.__dict__.pop("exec_module", None)
            _uninstall()
            register_envs(module)

        loader.exec_module = exec_then_register
        return spec


def _uninstall() -> None:
    sys.meta_path[:] = [f for f in sys.meta_path if not getattr(f, "rlnotes_hook", 0)]


def register_when_imported() -> None:
    """Register now if gymnasium is imported, else as soon as it is."""
    if "gymnasium" in sys.modules:
        register_envs()
    elif not any(getattr(f, "rlnotes_hook", False) for f in sys.meta_path):
        sys.meta_path.insert(0, _RegisterAfterImport())
