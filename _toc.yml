# Table of contents (jb-book format). Paths are relative to the repo root,
# without file extension.
format: jb-book
root: book/index
# Chapters and their sections are numbered (chapter 5, section 5.2); the
# chapter number is the file prefix (tools/sphinx_offline.py), and pages
# without one (references) stay unnumbered.
options:
  numbered: 2
chapters:
  - file: book/00_introduction
  - file: book/01_markov_processes
  - file: book/02_markov_reward_processes
  - file: book/03_markov_decision_processes
  - file: book/04_agents_and_environments
  - file: book/05_dynamic_programming
  - file: book/06_monte_carlo_and_td
  - file: book/07_td_control
  - file: book/08_assignment
  - file: book/09_nstep_and_traces
  - file: book/10_exploration_bandits
  - file: book/11_off_policy_learning
  - file: book/12_planning_and_learning
  - file: book/13_function_approximation
  - file: book/notation
  - file: book/glossary
  - file: book/errata
  - file: book/references
