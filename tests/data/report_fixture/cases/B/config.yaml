# fixture case B: the keys that set it apart
name: table1
task:
  period: 0.5
  sl_guess: 0.4
  min_speed: 0.5
cases:
  - id: B
