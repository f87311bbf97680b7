# The figure eight of figure_eight.yaml with its straights left free: pathc solves their lengths
# so that the lap closes (position and direction). Compare with figure_eight.yaml, whose
# straights were found once by hand.
name: figure_eight_free
closed: true
start:
  position_m: [0, 0, -20]
defaults:
  radius_m: 15
  omega_n_1pm: 2.0
commands:
  - straight: {length_m: {free: [1, 40], start: 10}}
  - turn: {angle_deg: 270}
  - straight: {length_m: {free: [1, 40], start: 20}}
  - straight: {length_m: {free: [1, 40], start: 10}}
  - turn: {angle_deg: -270}
  - straight: {length_m: {free: [1, 40], start: 20}}
