# The Table 1 step (v_min = 0.5 m/s, sl_IG = 0.4 m) on finer grids than the
# seed's, N = 30 ... 200 nodes with max(9, N/2) control points, at the three
# periods of Table 1, each with the default continuation: how often the
# default grid sequencing (each grid started from the solution on Table 1's
# 19 nodes) converges, and how often the same cases converge from the
# automatic initial guess (docs/formulation.md, "Grid sequencing"). About
# 1 minute, and 2 from the guess, on one thread:
#
#   walkopt run configs/grid_robustness.yaml -j1
#   walkopt run configs/grid_robustness.yaml -j1 --set continuation.coarse_num_nodes=0
name: grid_robustness
description: "T = 0.4, 0.5, 0.6 s x N = 30, 50, 100, 200 nodes, default continuation"

task:
  min_speed: 0.5
  sl_guess: 0.4

sweep:
  grid:
    task.period: [0.4, 0.5, 0.6]

cases:
  - id: N30
    task: {num_nodes: 30, num_control_points: 15}
  - id: N50
    task: {num_nodes: 50, num_control_points: 25}
  - id: N100
    task: {num_nodes: 100, num_control_points: 50}
  - id: N200
    task: {num_nodes: 200, num_control_points: 100}
