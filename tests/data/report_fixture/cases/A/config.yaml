# fixture case A
name: table1
cases:
  - id: A
