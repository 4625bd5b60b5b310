# fixture case B
name: table1
cases:
  - id: B
