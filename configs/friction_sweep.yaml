# Friction: the static and dynamic coefficients on a grid (mu_D <= mu_S is
# checked for every case), at the Table 1 case B step (T = 0.5 s).
name: friction_sweep
description: "mu_S x mu_D grid at T = 0.5 s, sl_IG = 0.4 m"

task:
  period: 0.5
  sl_guess: 0.4
  min_speed: 0.5

sweep:
  grid:
    contact.mu_static: [0.6, 0.8, 1.0]
    contact.mu_dynamic: [0.3, 0.5]
