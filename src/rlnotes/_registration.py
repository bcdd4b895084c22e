"""The package's gymnasium ids, registered by string entry point.

gymnasium keeps its ids in a plain dict filled by ``gymnasium.register``; since
1.0 it loads no third-party ids from entry points, so a package registers by
calling ``register`` itself. ``import rlnotes`` does that (:func:`register_envs`),
with entry points as strings (``"rlnotes.envs:MazeEnv"``), so gymnasium imports
:mod:`rlnotes.envs` only when an env is made. gymnasium's own ``"module:id"``
form, ``gymnasium.make("rlnotes:rlnotes/Maze-5x5-v0")``, imports the package
first and so works in a fresh interpreter without ``import rlnotes``.
"""

from __future__ import annotations

#: id -> (entry point, max_episode_steps): every id has a step limit.
ENV_IDS = {
    "rlnotes/Maze-5x5-v0": ("rlnotes.envs:MazeEnv", 200),  # the lecture's MAX_STEPS
    "rlnotes/Assignment-v0": ("rlnotes.envs:AssignmentEnv", 200),
    "rlnotes/WindyGridworld-v0": ("rlnotes.envs:WindyGridworldEnv", 10_000),
    "rlnotes/RandomWalk-v0": ("rlnotes.envs:RandomWalkEnv", 1_000),
    "rlnotes/GridWorld4x3-v0": ("rlnotes.envs:GridWorld4x3Env", 1_000),
}


def register_envs() -> None:
    """Register the ids of ``ENV_IDS`` with gymnasium (once; safe to call again)."""
    import gymnasium

    for env_id, (entry_point, max_steps) in ENV_IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(
                id=env_id, entry_point=entry_point, max_episode_steps=max_steps
            )
