# A small grid study for the command-line tests of `walkopt bench`'s grid
# scaling sentence: the Table 1 step (case B) on 7 and 14 nodes, the finer
# grid by grid sequencing from the coarser, and the five-link biped on one
# grid (a model with a single grid gets no sentence). Few iterations, so
# that a run takes seconds; the sentence does not depend on convergence.
name: cli_grid_study
description: "Case B on 7 and 14 nodes and the five-link biped, for the CLI tests"

model:
  preset: seed_biped

task:
  period: 0.5
  sl_guess: 0.4
  min_speed: 0.5

continuation:
  stages: 1

solver:
  max_iterations: 15

cases:
  - id: N7
    task: {num_nodes: 7, num_control_points: 5}
  - id: N14
    task: {num_nodes: 14, num_control_points: 7}
    continuation: {coarse_num_nodes: 7, coarse_num_control_points: 5}
  - id: five_link
    model: {preset: five_link_biped}
    task: {num_nodes: 7, num_control_points: 5}
