# fixture case A: the keys that set it apart
name: table1
task:
  period: 0.4
  sl_guess: 0.3
  min_speed: 0.5
cases:
  - id: A
