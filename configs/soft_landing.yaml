# The seed's Table 1 with the swing foot landing at rest (task.soft_landing)
# beside the seed's free landing velocity (docs/formulation.md, "Landing at rest").
# Without it the next step starts from the mirrored state after a jump that
# takes the foot's landing velocity away, which no impact map charges; at
# rest there is no jump, and the ground's reactions carry the whole weight.
#
#   walkopt run configs/soft_landing.yaml    # results/soft_landing/
name: soft_landing
description: "Table 1's cases with a free and with an at-rest landing"

model:
  preset: seed_biped

task:
  min_speed: 0.5

cases:
  - id: A
    task: {period: 0.4, sl_guess: 0.3}
  - id: B
    task: {period: 0.5, sl_guess: 0.4}
  - id: C
    task: {period: 0.6, sl_guess: 0.5}
  - id: A_soft
    task: {period: 0.4, sl_guess: 0.3, soft_landing: true}
  - id: B_soft
    task: {period: 0.5, sl_guess: 0.4, soft_landing: true}
  - id: C_soft
    task: {period: 0.6, sl_guess: 0.5, soft_landing: true}
