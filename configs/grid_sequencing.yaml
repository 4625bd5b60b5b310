# Grid sequencing (docs/formulation.md, "Grid sequencing"): the Table 1 step
# with T = 0.5 s (case B of configs/table1.yaml) on N = 19 ... 2000 nodes,
# the control points growing with N as max(9, N/2) as in
# configs/bench_grid.yaml, and the five-link biped on 50 nodes. Every case
# is one NLP at the final (a, b) (no continuation), first solved on Table
# 1's grid of 19 nodes and 9 control points, then on a grid between
# (geometric: 195 nodes and 95 control points for N = 2000), then on the
# case's own grid, each started from the last solution, resampled.
# Uncapped: about 4 minutes with --backends sqp, most of it N = 2000
# (docs/performance.md, "Grid sequencing").
#
#   walkopt run configs/grid_sequencing.yaml
#   walkopt bench configs/grid_sequencing.yaml --repeats 1 --backends sqp
name: grid_sequencing
description: "Table 1 step (T = 0.5 s) on N = 19..2000 nodes from the 19-node solution, and the five-link biped"

model:
  preset: seed_biped

task:
  period: 0.5
  sl_guess: 0.4
  min_speed: 0.5

contact:
  mu_static: 0.8
  mu_dynamic: 0.6

continuation:
  stages: 1
  coarse_num_nodes: 19
  coarse_num_control_points: 9
  grid_levels: 3

cases:
  - id: N19
    task: {num_nodes: 19, num_control_points: 9}
  - id: N50
    task: {num_nodes: 50, num_control_points: 25}
  - id: N100
    task: {num_nodes: 100, num_control_points: 50}
  - id: N200
    task: {num_nodes: 200, num_control_points: 100}
  - id: N500
    task: {num_nodes: 500, num_control_points: 250}
  - id: N1000
    task: {num_nodes: 1000, num_control_points: 500}
  - id: N2000
    task: {num_nodes: 2000, num_control_points: 1000}
  - id: five_link
    model: {preset: five_link_biped}
    task: {num_nodes: 50, num_control_points: 25}
