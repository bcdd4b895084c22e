# The seed lecture, IKT-441 Lecture 2 "Reinforcement Learning" by Per-Arne
# Andersen, as one deck: _build/html/slides/lecture.slides.html.
#
# Each part lists, in the seed's order, the labels of slides written in the
# chapters; tools/slides.py copies them (with their speaker notes, the book's
# text) and a "Book:" link to the section each one summarises. Nothing here is
# a copy of a slide. Where the seed has a slip, the chapter's slide shows it
# fixed and links the errata page. The seed numbers two parts "Part 3"; here
# the parts are numbered in order.
title: Reinforcement Learning
subtitle: "IKT-441: Lecture 2"
author: By Per-Arne Andersen
note: The lecture in its own order, from the slides of the rlnotes book.
notes: >-
  <p>This deck follows the original lecture part by part: an introduction to
  supervised and unsupervised learning, the applications, the theory of Markov
  decision processes, reinforcement learning in practice, and the assignment.
  Every slide comes from a chapter of the book; its notes are the book's text,
  and the link at its foot opens the section it summarises. Where the lecture
  has a slip, the slide shows it corrected and points to the errata page.</p>
parts:
  - title: Introduction
    slides:
      - s00-supervised
      - s00-boundary
      - s00-mnist
      - s00-mnist-log
      - s00-unsupervised
      - s00-kmeans-steps
      - s00-pca
  - title: Reinforcement learning applications
    slides:
      - s00-cartpole
      - s00-cartpole-state
      - s00-random-lengths
      - s00-starcraft
      - s00-locomotion
      - s00-atari
      - s00-map
  - title: Markov decision processes
    slides:
      - s01-markov-property
      - s01-markov-process
      - s01-sleep-run-icecream
      - s01-student-graph
      - s02-mrp
      - s02-student-mrp
      - s02-returns
      - s02-discounted-return
      - s02-discounting
      - s02-geometric
      - s02-not-both
      - s02-value
      - s02-recursion
      - s02-bellman
      - s02-bellman-sum
      - s02-backup
      - s03-mdp
      - s03-dynamics
      - s03-marginals
      - s03-policy
      - s03-example-policies
      - s03-state-value
      - s03-action-value
      - s03-advantage
      - s03-v-from-q
      - s03-q-from-v
      - s03-optimal-values
      - s03-bellman-optimality
      - s03-five-statements
      - s03-mdps-in-rl
      - s03-challenges
  - title: Reinforcement learning
    slides:
      - s04-interface
      - s04-dynamics
      - s00-three-kinds
      - s04-components-agent
      - s04-components-environment
      - s04-grid
      - s04-model
      - s04-transition
      - s04-agent
      - s04-epsilon-greedy
      - s04-rewards
      - s04-subgoals
      - s04-reward-fuels-learning
      - s05-model
      - s05-ipe-sweeps
      - s05-general
      - s06-returns
      - s06-mc-mean
      - s06-td-update
      - s06-td-episode
      - s07-sarsa
      - s07-q-learning
      - s04-rl-loop
      - s04-simple-loop
      - s07-maze
      - s07-bug-epsilon
      - s07-bug-results
      - s07-maze-episode
      - s07-algorithm-table
  - title: Assignment
    slides:
      - s08-tasks
      - s08-q-policy
      - s08-env-template
      - s08-agent-template
      - s08-experiment
      - s08-curves
      - s08-env-bugs
      - s08-memory-agent
      - s08-memory-bugs
      - s08-memory-fixed
