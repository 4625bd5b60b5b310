# Table 1 case B on a fine time grid: N = 200 nodes and 30 control points per
# joint, to check that the 19-node results are converged in the grid. From
# the automatic initial guess neither backend converges on it; grid
# sequencing does: one NLP (no continuation) solved first on Table 1's 19
# nodes, then on this grid from that solution, resampled (docs/formulation.md,
# "Grid sequencing"). About 5 s.
name: fine_grid
description: "Table 1 case B with N = 200 nodes and 30 control points"

task:
  period: 0.5
  sl_guess: 0.4
  min_speed: 0.5
  num_nodes: 200
  num_control_points: 30

continuation:
  stages: 1
  coarse_num_nodes: 19
  coarse_num_control_points: 9

solver:
  max_iterations: 5000

output:
  trajectory_samples: 1001
