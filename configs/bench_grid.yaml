# walkopt bench's grid study (docs/performance.md): the Table 1 step with
# T = 0.5 s (case B of configs/table1.yaml) on N = 19 ... 2000 nodes, the
# control points growing with N as max(9, N/2) (so each control point spans
# about two nodes, as 9 do on 19), and the five-link biped of
# configs/five_link.yaml on the same step.
#
#   walkopt bench configs/bench_grid.yaml --repeats 1   # hours: see below
#   walkopt bench configs/bench_grid.yaml --repeats 1 --backends sqp
#
# solver.max_iterations caps every continuation stage at 100 iterations so
# that the grid runs in bounded time: with --repeats 1 and both backends
# more than 2.5 hours on one core, most of it N = 1000 and 2000 (IPOPT's
# N = 2000 solve alone more than an hour; 5 repeats take five times as
# long); with --backends sqp 25 minutes. Within the cap most cases
# do not converge; time per iteration, the time split and memory are
# meaningful either way.
# One case without the cap (the default 3000), e.g. N = 50:
#   walkopt run configs/bench_grid.yaml --shard 2/8 --set solver.max_iterations=3000
name: bench_grid
description: "Table 1 step (T = 0.5 s) on N = 19..2000 nodes, and the five-link biped"

model:
  preset: seed_biped

task:
  period: 0.5
  sl_guess: 0.4
  min_speed: 0.5

contact:
  mu_static: 0.8
  mu_dynamic: 0.6

solver:
  max_iterations: 100

# Every grid from the automatic initial guess, its own continuation: no grid
# sequencing (configs/grid_sequencing.yaml has it).
continuation:
  coarse_num_nodes: 0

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
    task: {num_nodes: 19, num_control_points: 9}
