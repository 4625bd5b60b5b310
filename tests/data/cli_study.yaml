# A small study for the command-line tests: the three cases of
# configs/table1.yaml on a coarse grid, one continuation stage and few
# iterations, so that a run takes seconds. The CLI's behaviour (layout,
# determinism, shards, resume, exit codes) does not depend on convergence.
name: cli_study
description: "Table 1 cases on a coarse grid, for the CLI tests"

model:
  preset: seed_biped

task:
  min_speed: 0.5
  num_nodes: 7
  num_control_points: 5

continuation:
  stages: 1

solver:
  max_iterations: 25

cases:
  - id: A
    task: {period: 0.4, sl_guess: 0.3}
  - id: B
    task: {period: 0.5, sl_guess: 0.4}
  - id: C
    task: {period: 0.6, sl_guess: 0.5}
