# The one step of the default biped on a grid of 5 periods x 3 initial half
# steps, every case from its own automatic initial guess (no warm start): how
# often, how fast and to which optimum each backend converges beyond the three
# Table 1 cases (docs/performance.md, "Robustness").
#
#   walkopt bench configs/robustness.yaml --repeats 1
#   walkopt bench configs/robustness.yaml --repeats 1 --set continuation.stages=1
#
# Cases case-000 (T = 0.4, sl_IG = 0.3), case-007 (0.5, 0.4) and case-014
# (0.6, 0.5) are Table 1's A, B and C. Every key is documented in
# docs/config.md.
name: robustness
description: "Grid T = 0.4 ... 0.6 s x sl_IG = 0.3, 0.4, 0.5 m; v_min = 0.5 m/s"

model:
  preset: seed_biped

task:
  min_speed: 0.5
  num_nodes: 19
  num_control_points: 9

contact:
  mu_static: 0.8
  mu_dynamic: 0.6

sweep:
  grid:
    task.period: [0.40, 0.45, 0.50, 0.55, 0.60]
    task.sl_guess: [0.3, 0.4, 0.5]
