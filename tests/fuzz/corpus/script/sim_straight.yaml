# A long level straight heading north (pathsim tests: hover, level flight, position offsets).
name: sim_straight
start: {position_m: [0, 0, -10], heading_deg: 0}
commands:
  - straight: {length_m: 1000}
