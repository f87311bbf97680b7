# A vertical loop of 8 m radius (pathsim tests): flown at 10 m/s by a low-drag vehicle, which
# must flip at the top (k V^2 = 12.5 m/s^2 > g).
name: sim_loop_8m
start: {position_m: [0, 0, -10], heading_deg: 0}
defaults: {radius_m: 8, omega_n_1pm: 1.0}
commands:
  - straight: {length_m: 40}
  - turn: {angle_deg: 360, axis: [0, 1, 0]}
  - straight: {length_m: 30}
