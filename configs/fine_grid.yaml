# Table 1 case B on a fine time grid: N = 200 nodes and 30 control points per
# joint, to check that the 19-node results are converged in the grid. Slower:
# run it alone (walkopt run configs/fine_grid.yaml --threads 1).
# Neither backend converges on it today: IPOPT ends locally infeasible,
# walkopt's SQP in a numerical failure (docs/performance.md, "The grid and
# the five-link biped").
name: fine_grid
description: "Table 1 case B with N = 200 nodes and 30 control points"

task:
  period: 0.5
  sl_guess: 0.4
  min_speed: 0.5
  num_nodes: 200
  num_control_points: 30

continuation:
  stages: 4

solver:
  max_iterations: 5000

output:
  trajectory_samples: 1001
