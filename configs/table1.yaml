# The three cases of the seed's Table 1 (contact-prediction walking, section 4):
# one step of the default 4-link biped at T = 0.4, 0.5, 0.6 s with the initial
# half step sl_IG = 0.3, 0.4, 0.5 m and the minimum speed v_min = 0.5 m/s.
#
#   walkopt run configs/table1.yaml          # results in results/table1/
#
# Every key is documented in docs/config.md.
name: table1
description: "Seed Table 1: T = 0.4, 0.5, 0.6 s; sl_IG = 0.3, 0.4, 0.5 m; v_min = 0.5 m/s"

model:
  preset: seed_biped

task:
  min_speed: 0.5        # m/s: sl >= v_min T
  num_nodes: 19         # as deduced from Table 1 (docs/formulation.md)
  num_control_points: 9

contact:
  mu_static: 0.8
  mu_dynamic: 0.6

cases:
  - id: A
    task: {period: 0.4, sl_guess: 0.3}
  - id: B
    task: {period: 0.5, sl_guess: 0.4}
  - id: C
    task: {period: 0.6, sl_guess: 0.5}
