"""The example models, grouped for parametrized tests (one list, many test files)."""

from rlnotes import examples

GRID_EXAMPLES = [
    examples.gridworld_4x4,
    examples.gridworld_5x5,
    examples.russell_norvig_4x3,
    examples.lecture_maze,
    examples.assignment_grid,
    examples.windy_gridworld,
]
MDP_EXAMPLES = [examples.student_mdp, examples.random_walk, *GRID_EXAMPLES]
ALL_EXAMPLES = [
    examples.sleep_run_icecream,
    examples.student_chain,
    examples.student_mrp,
    *MDP_EXAMPLES,
]
