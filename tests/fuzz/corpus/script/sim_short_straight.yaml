# A 40 m level straight heading east (pathsim tests: the reference stops at the end).
name: sim_short_straight
start: {position_m: [0, 0, -10], heading_deg: 90}
commands:
  - straight: {length_m: 40}
