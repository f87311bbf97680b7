# A vertical loop of 10 m radius (pathsim tests: flown slowly with ordinary attitudes).
name: sim_loop_slow
start: {position_m: [0, 0, -10], heading_deg: 0}
defaults: {radius_m: 10, omega_n_1pm: 2.0}
commands:
  - straight: {length_m: 30}
  - turn: {angle_deg: 360, axis: [0, 1, 0]}   # about east: pitch up
  - straight: {length_m: 30}
