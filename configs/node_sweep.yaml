# walkopt's SQP and IPOPT on the Table 1 step (T = 0.5 s, case B of
# configs/table1.yaml) for N = 19 ... 45 nodes, uncapped (the default 3000
# iterations per stage), the control points growing as max(9, N/2) as in
# configs/bench_grid.yaml. It shows on which grids each backend converges
# (docs/performance.md, "The grid and the five-link biped"). A few minutes
# per backend on two threads:
#
#   walkopt run configs/node_sweep.yaml
#   walkopt run configs/node_sweep.yaml --set solver.backend=ipopt
name: node_sweep
description: "Table 1 step (T = 0.5 s) on N = 19..45 nodes, uncapped"

model:
  preset: seed_biped

task:
  period: 0.5
  sl_guess: 0.4
  min_speed: 0.5

contact:
  mu_static: 0.8
  mu_dynamic: 0.6

# Every grid from the automatic initial guess: no grid sequencing (its
# default starts each grid from the 19-node solution).
continuation:
  coarse_num_nodes: 0

cases:
  - id: N19
    task: {num_nodes: 19, num_control_points: 9}
  - id: N21
    task: {num_nodes: 21, num_control_points: 10}
  - id: N25
    task: {num_nodes: 25, num_control_points: 12}
  - id: N30
    task: {num_nodes: 30, num_control_points: 15}
  - id: N35
    task: {num_nodes: 35, num_control_points: 17}
  - id: N40
    task: {num_nodes: 40, num_control_points: 20}
  - id: N45
    task: {num_nodes: 45, num_control_points: 22}
