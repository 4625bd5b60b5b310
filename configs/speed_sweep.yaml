# Walking speed: the period T and the initial half step sl_IG vary together
# (zip), with v_min fixed, so that the guessed speed sl_IG / T rises from
# 0.6 to 1.0 m/s. Each case warm-starts from its slower neighbour.
name: speed_sweep
description: "Period and initial half step zipped; v_min = 0.5 m/s"

model:
  preset: seed_biped

task:
  min_speed: 0.5

warm_start: true

sweep:
  zip:
    task.period:   [0.40, 0.45, 0.50, 0.55, 0.60]
    task.sl_guess: [0.24, 0.30, 0.36, 0.44, 0.60]
