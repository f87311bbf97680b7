# A race course through five gates at different heights, closed. Each leg turns toward its gate
# (the angle free), climbs or descends 10 deg on a straight whose length is free, levels off and
# flies a level straight (free) through the gate. pathc solves the 17 free values so that the
# path passes every gate in order and ends where and how it starts (13 equations: 2 per gate
# across the path, less gate 1's sideways one, which holds by itself as the first leg flies
# straight north at it; 3 for the closing position, 1 for the heading; the climb closes by
# itself).
#
#   pathc paths/gate_course.yaml -o course.csv                 # solve only (radii as written)
#   pathc paths/gate_course.yaml --speed 7 -o course.csv       # fit the radii for the
#                                                              # hummingbird at 7 m/s, re-solved
name: gate_course
closed: true
start:
  position_m: [0, 0, -10]
defaults:
  radius_m: 15
  omega_n_1pm: 1.0
commands:
  # start -> gate 1: climb 3.5 m
  - climb: {by_deg: 10, radius_m: 30}
  - straight: {length_m: {free: [5, 80], start: 20}}      # climbing
  - climb: {to_deg: 0, radius_m: 30}
  - straight: {length_m: {free: [15, 90], start: 30}}     # gate 1
  # -> gate 2: climb 4 m
  - turn: {angle_deg: {free: [30, 150], start: 72}}
  - straight: {length_m: 10}
  - climb: {by_deg: 10, radius_m: 30}
  - straight: {length_m: {free: [5, 80], start: 20}}
  - climb: {to_deg: 0, radius_m: 30}
  - straight: {length_m: {free: [15, 90], start: 30}}     # gate 2
  # -> gate 3: descend 6 m
  - turn: {angle_deg: {free: [30, 150], start: 72}}
  - straight: {length_m: 10}
  - climb: {by_deg: -10, radius_m: 30}
  - straight: {length_m: {free: [5, 80], start: 25}}
  - climb: {to_deg: 0, radius_m: 30}
  - straight: {length_m: {free: [15, 90], start: 30}}     # gate 3
  # -> gate 4: climb 4.5 m
  - turn: {angle_deg: {free: [30, 150], start: 72}}
  - straight: {length_m: 10}
  - climb: {by_deg: 10, radius_m: 30}
  - straight: {length_m: {free: [5, 80], start: 15}}
  - climb: {to_deg: 0, radius_m: 30}
  - straight: {length_m: {free: [15, 90], start: 30}}     # gate 4
  # -> gate 5: descend 4 m
  - turn: {angle_deg: {free: [30, 150], start: 72}}
  - straight: {length_m: 10}
  - climb: {by_deg: -10, radius_m: 30}
  - straight: {length_m: {free: [5, 80], start: 20}}
  - climb: {to_deg: 0, radius_m: 30}
  - straight: {length_m: {free: [15, 90], start: 30}}     # gate 5
  # -> back to the start: descend 2 m
  - turn: {angle_deg: {free: [30, 150], start: 72}}
  - straight: {length_m: 10}
  - climb: {by_deg: -10, radius_m: 30}
  - straight: {length_m: {free: [5, 80], start: 10}}
  - climb: {to_deg: 0, radius_m: 30}
  - straight: {length_m: {free: [15, 90], start: 25}}
gates:
  - {position_m: [37, 0, -13.5]}
  - {position_m: [77, 61, -17.5]}
  - {position_m: [19, 127, -11.5]}
  - {position_m: [-58, 103, -16]}
  - {position_m: [-62, 26, -12]}
