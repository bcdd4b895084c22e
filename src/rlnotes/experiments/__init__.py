"""The experiment drivers of the book's figures: one function per figure or example
of Sutton & Barto (2018), named after it, deterministic for a seed, headless.

The library modules (:mod:`rlnotes.games.bandits`, :mod:`rlnotes.learn.td`,
:mod:`rlnotes.learn.offpolicy`, ...) hold the algorithms; a driver here only composes
them into the runs, the averages and the errors a figure plots. By topic:

- :mod:`rlnotes.experiments.bandits` (chapter 10): Figures 2.2-2.6 and
  Exercise 2.5 on the k-armed testbed;
- :mod:`rlnotes.experiments.prediction` (chapter 6): Example 6.2, TD(0) against
  constant-alpha MC on the random walk;
- :mod:`rlnotes.experiments.control` (chapters 7 and 9): Figure 6.3, SARSA,
  Expected SARSA and Q-learning on cliff walking, Figure 6.5, Q-learning against
  Double Q-learning, and Figure 7.4, the action values one episode of n-step SARSA
  changes;
- :mod:`rlnotes.experiments.traces` (chapter 9): Figures 7.2, 12.3 and 12.6 on
  the 19-state walk;
- :mod:`rlnotes.experiments.offpolicy` (chapter 11): Examples 5.4 and 5.5,
  Figures 5.3 and 5.4, and the n-step off-policy study;
- :mod:`rlnotes.experiments.planning` (chapter 12): Figures 8.2, 8.4 and 8.5,
  Dyna-Q and Dyna-Q+ on S&B's mazes.

Every driver is also a name of this package: ``rl.experiments.figure_2_2(...)``.

>>> import rlnotes as rl
>>> curves = rl.experiments.figure_2_2(runs=50, steps=20, seed=0)
>>> sorted(curves), curves[0.1].average_reward.shape
([0.0, 0.01, 0.1], (20,))
"""

from . import bandits, control, offpolicy, planning, prediction, traces
from .bandits import *  # noqa: F403  (every driver is a name of the package)
from .control import *  # noqa: F403
from .offpolicy import *  # noqa: F403
from .planning import *  # noqa: F403
from .prediction import *  # noqa: F403
from .traces import *  # noqa: F403

__all__ = [
    *bandits.__all__,
    *control.__all__,
    *offpolicy.__all__,
    *planning.__all__,
    *prediction.__all__,
    *traces.__all__,
]
