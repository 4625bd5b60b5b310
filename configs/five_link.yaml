# The 5-link biped: the seed's legs plus RABBIT's trunk at the hip
# (model.preset five_link_biped, docs/model.md), on the Table 1 periods.
# The trunk link is named "trunk"; its mass can be swept as
# model.links.trunk.mass.
name: five_link
description: "5-link (trunk) biped, T = 0.4, 0.5, 0.6 s"

model:
  preset: five_link_biped

task:
  min_speed: 0.5

cases:
  - id: T0.4
    task: {period: 0.4, sl_guess: 0.3}
  - id: T0.5
    task: {period: 0.5, sl_guess: 0.4}
  - id: T0.6
    task: {period: 0.6, sl_guess: 0.5}
