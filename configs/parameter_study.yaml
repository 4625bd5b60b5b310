# Which modelling choices move which Table 1 trend (docs/formulation.md,
# "Parameter study"). Every variant is solved at the three Table 1 periods
# with their initial half steps, v_min = 0.5 m/s; everything else is the
# default model (RABBIT's legs) and the default contact parameters.
#
#   walkopt run configs/parameter_study.yaml      # results/parameter_study/
name: parameter_study
description: "Table 1 periods x model, friction, smoothing and clearance variants"

model:
  preset: seed_biped

task:
  min_speed: 0.5

cases:
  - id: base
  # Leg masses nearer the hip: thigh mass 0.10 m below the hip, shank mass
  # 0.05 m below the knee (instead of 0.163 and 0.128 m). A stance link's
  # mass_position counts from its lower end, a swing link's from its upper.
  - id: mass_up
    model:
      links:
        - {name: right_shank, mass_position: 0.35}
        - {name: right_thigh, mass_position: 0.30}
        - {name: left_thigh, mass_position: 0.10}
        - {name: left_shank, mass_position: 0.05}
  # Heavier shanks (6.0 kg instead of 3.2 kg).
  - id: heavy_shank
    model:
      links:
        - {name: right_shank, mass: 6.0}
        - {name: left_shank, mass: 6.0}
  # Longer legs (0.5 m links instead of 0.4 m), the masses as far below the
  # hip (0.163 m) and the knee (0.128 m) as before, on both legs.
  - id: long_legs
    model:
      links:
        - {name: right_shank, length: 0.5, mass_position: 0.372}
        - {name: right_thigh, length: 0.5, mass_position: 0.337}
        - {name: left_thigh, length: 0.5}
        - {name: left_shank, length: 0.5}
  - id: low_friction
    contact: {mu_static: 0.5, mu_dynamic: 0.4}
  - id: mild_smoothing
    contact: {contact_sharpness: 1.0e4, sliding_sharpness: 30}
  - id: clearance
    task: {clearance_height: 0.02}

sweep:
  zip:
    task.period: [0.4, 0.5, 0.6]
    task.sl_guess: [0.3, 0.4, 0.5]
