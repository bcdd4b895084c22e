"""Behaviour checks: train agents on grid worlds, then walk greedily and judge.

A :class:`Task` is a grid (a :class:`~rlnotes.envs.grid.GridMDP`), its start cells,
the training settings and a test of the greedy walks. :func:`run` trains one agent
per seed and walks greedily (``epsilon = 0``, no learning) from every start cell.
The agents live in a *pool*: :class:`LocalPool` holds agent objects (for the
calibration), :class:`~rlnotes.grading.assignment` a pool whose agents live in the
sandbox. All seeds run in lockstep, so that one message to the sandbox carries one
step of every seed's agent; each agent sees exactly the calls that
:func:`rlnotes.run_episodes` would make (``learn`` after every step, with
``t = terminated``; ``end_episode()`` after a time limit).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from numbers import Integral

import numpy as np

from ..envs import examples, grid
from ..envs.environments import GridWorldEnv
from ..mdp import dp

__all__ = [
    "CLIFF_MAP",
    "SECOND_MAP",
    "IllegalAction",
    "LocalPool",
    "Task",
    "Walk",
    "assignment_tasks",
    "run",
]

Cell = tuple[int, int]
#: Step limit of a greedy walk (the longest optimal path of the tasks is 15).
EVAL_STEPS = 100


class IllegalAction(Exception):
    """``predict`` returned something that is not an action index."""


@dataclass(frozen=True)
class Walk:
    """One greedy episode from ``start``: its cells, the return and how it ended."""

    start: Cell
    cells: tuple[Cell, ...]
    G: float
    goal: bool  # ended on a goal cell (G)

    def __str__(self) -> str:
        end = self.cells[-1]
        ending = f"goal {end}" if self.goal else "no goal"
        if not self.goal and len(self.cells) > 1 and self.terminal:
            ending = f"obstacle {end}"
        steps = len(self.cells) - 1
        return f"from {self.start}: {steps} steps, {ending}, G = {self.G:.3f}"

    terminal: bool = False


@dataclass(frozen=True)
class Task:
    """A grid, where episodes start, how to train, and what a greedy walk must do.

    ``judge(task, walk)`` returns ``""`` if the walk is good, else why not.
    """

    name: str
    mdp: grid.GridMDP
    starts: tuple[Cell, ...]
    episodes: int
    max_steps: int
    lr: float
    discount: float
    epsilon: float
    judge: Callable[[Task, Walk], str]
    describe: str

    @property
    def V(self) -> np.ndarray:
        return dp.value_iteration(self.mdp).V


class LocalPool:
    """Agents in this process, built by ``factory(task, seed)`` (the calibration)."""

    def __init__(self, factory):
        self.factory = factory
        self.agents = []

    def new(self, task: Task, seed: int) -> int:
        self.agents.append(self.factory(task, seed))
        return len(self.agents) - 1

    def steps(self, calls) -> list:
        out = []
        for key, learns, s in calls:
            agent = self.agents[key]
            for call in learns:
                if call is None:
                    end = getattr(agent, "end_episode", None)
                    if callable(end):
                        end()
                else:
                    agent.learn(*call)
            out.append(None if s is None else agent.predict(s))
        return out

    def greedy(self, keys) -> None:
        for key in keys:
            self.agents[key].epsilon = 0.0


def _check(a, s, n_actions: int) -> int:
    if (
        isinstance(a, dict)
        or isinstance(a, bool | np.bool_)
        or not isinstance(a, Integral)
    ):
        shown = a["illegal"] if isinstance(a, dict) else repr(a)
        raise IllegalAction(f"predict({s!r}) returned {shown}, not an integer")
    if not 0 <= a < n_actions:
        raise IllegalAction(
            f"predict({s!r}) returned {a}, not an action 0..{n_actions - 1}"
        )
    return int(a)


def run(pool, jobs: Sequence[tuple[Task, int]]) -> list[list[Walk]]:
    """Train one agent per ``(task, seed)`` job, then walk greedily from every start.

    Returns, per job, one :class:`Walk` per start cell of its task. Training
    episodes start in a cell drawn uniformly from ``task.starts`` by the
    environment's generator (``reset(seed=seed)`` on the first episode). All jobs
    run in lockstep: one ``pool.steps`` call per step carries every job's agent.
    """
    n = len(jobs)
    if not n:
        return []
    envs = []
    for task, _ in jobs:
        mdp = task.mdp
        mu = np.zeros(mdp.n_states)
        mu[[mdp.index(c) for c in task.starts]] = 1.0 / len(task.starts)
        envs.append(GridWorldEnv(mdp, start=mu))
    keys = [pool.new(task, seed) for task, seed in jobs]
    state = [env.reset(seed=seed)[0] for env, (_, seed) in zip(envs, jobs, strict=True)]
    pending = [[] for _ in jobs]
    steps, episode = [0] * n, [0] * n
    active = list(range(n))
    while active:
        actions = pool.steps([(keys[i], pending[i], state[i]) for i in active])
        still, done = [], []
        for i, a in zip(active, actions, strict=True):
            task = jobs[i][0]
            a = _check(a, state[i], task.mdp.n_actions)
            s1, r, terminated, _, _ = envs[i].step(a)
            steps[i] += 1
            pending[i] = [[state[i], a, float(r), s1, bool(terminated)]]
            if terminated or steps[i] >= task.max_steps:
                if not terminated:
                    pending[i].append(None)  # a time limit: end_episode()
                episode[i] += 1
                steps[i] = 0
                if episode[i] == task.episodes:
                    done.append(i)
                    continue
                state[i] = envs[i].reset()[0]
            else:
                state[i] = s1
            still.append(i)
        if done:  # the last learn of the jobs that are done
            pool.steps([(keys[i], pending[i], None) for i in done])
        active = still
    pool.greedy(keys)
    return _walks(pool, jobs, keys)


def _walks(pool, jobs, keys) -> list[list[Walk]]:
    result = [[] for _ in keys]
    rounds = max(len(task.starts) for task, _ in jobs)
    for k in range(rounds):
        members = [i for i, (task, _) in enumerate(jobs) if k < len(task.starts)]
        envs, state, cells = {}, {}, {}
        for i in members:
            task = jobs[i][0]
            envs[i] = GridWorldEnv(task.mdp, start=task.starts[k])
            state[i] = envs[i].reset(seed=0)[0]
            cells[i] = [state[i]]
        G = dict.fromkeys(members, 0.0)
        ended = dict.fromkeys(members)
        active, t = members, 0
        while active:
            actions = pool.steps([(keys[i], [], state[i]) for i in active])
            still = []
            for i, a in zip(active, actions, strict=True):
                task = jobs[i][0]
                a = _check(a, state[i], task.mdp.n_actions)
                s1, r, terminated, _, _ = envs[i].step(a)
                G[i] += task.discount**t * r
                cells[i].append(s1)
                state[i] = s1
                if terminated:
                    ended[i] = task.mdp.layout.char(s1)
                elif t + 1 < EVAL_STEPS:
                    still.append(i)
            active = still
            t += 1
        for i in members:
            task = jobs[i][0]
            result[i].append(
                Walk(
                    task.starts[k],
                    tuple(cells[i]),
                    G[i],
                    ended[i] == "G",
                    ended[i] is not None,
                )
            )
    return result


# -- the assignment's tasks ------------------------------------------------------


def _near_optimal(tolerance: float):
    def judge(task: Task, walk: Walk) -> str:
        V = task.V[task.mdp.index(walk.start)]
        if not walk.goal:
            return str(walk)
        if walk.G < V - tolerance:
            return f"{walk} < V* - {tolerance:g} = {V - tolerance:.3f}"
        return ""

    return judge


#: The assignment grid mirrored left-right, with a wall (#) on the straight path
#: from the start (0, 9) down to the near goal (2, 7): a walk that goes along the
#: rows first, then the columns, runs into it.
SECOND_MAP = "\n".join(
    row[::-1] if i != 2 else (row[::-1][:8] + "#" + row[::-1][9:])
    for i, row in enumerate(examples.ASSIGNMENT_MAP.splitlines())
).replace("S", ".")

#: A small cliff (Sutton & Barto's Example 6.6, 4 x 7): start S, goal G, every
#: step pays -1 and a step into the cliff (C) pays -100 and ends the episode.
CLIFF_MAP = """
.......
.......
.......
SCCCCCG
"""


#: SARSA's greedy path on the cliff may touch at most this many edge cells.
SAFE_EDGE = 2


def _cliff_judge(kind: str):
    def judge(task: Task, walk: Walk) -> str:
        layout = task.mdp.layout
        n_rows, n_cols = layout.shape
        edge = [c for c in walk.cells if c[0] == n_rows - 2 and 0 < c[1] < n_cols - 1]
        if not walk.goal:
            return str(walk)
        if kind == "sarsa" and len(edge) > SAFE_EDGE:
            return (
                f"{walk}: {len(edge)} cells on the cliff's edge (row {n_rows - 2}), "
                f"more than {SAFE_EDGE}: Q-learning's path, not SARSA's"
            )
        shortest = round(-task.V[task.mdp.index(walk.start)])
        if kind == "q" and len(walk.cells) - 1 != shortest:
            return (
                f"{walk}: not the shortest path along the edge ({shortest} steps): "
                "SARSA's safe path, not Q-learning's?"
            )
        return ""

    return judge


def assignment_tasks(
    kind: str, lr: float = 0.1, discount: float = 0.95, tolerance: float = 0.1
) -> list[Task]:
    """The three behaviour tasks for ``kind`` ``"sarsa"`` or ``"q"`` (chapter 8).

    The assignment grid from (0, 0), (0, 5) and (5, 0); the second map from
    (0, 9), (0, 4) and (5, 9): 200 episodes of at most 200 steps, ``lr``,
    ``discount``, epsilon 0.1; a greedy walk from each start must reach a goal
    with a discounted return within ``tolerance`` of ``V*(start)``. The cliff:
    200 episodes, lr 0.5, gamma 1, epsilon 0.1; SARSA's greedy walk must reach
    the goal with at most :data:`SAFE_EDGE` cells on the edge, Q-learning's must
    be the shortest path, along the edge.
    """
    if kind not in ("sarsa", "q"):
        raise ValueError(f"kind must be 'sarsa' or 'q', got {kind!r}")
    first = examples.assignment_grid(gamma=discount)
    second = grid.build(SECOND_MAP, terminals={"G": 1.0, "X": -1.0}, gamma=discount)
    cliff = grid.build(
        CLIFF_MAP, step_reward=-1.0, terminals={"C": -100.0, "G": -1.0}, gamma=1.0
    )
    near = _near_optimal(tolerance)
    return [
        Task("assignment", first, ((0, 0), (0, 5), (5, 0)), 200, 200, lr, discount,
             0.1, near, "the assignment grid"),
        Task("second map", second, ((0, 9), (0, 4), (5, 9)), 200, 200, lr, discount,
             0.1, near, "the assignment grid mirrored, a wall on the straight path"),
        Task("cliff", cliff, ((3, 0),), 200, 200, 0.5, 1.0, 0.1, _cliff_judge(kind),
             "a 4 x 7 cliff, gamma 1"),
    ]  # fmt: skip
