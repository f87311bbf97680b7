# A tight vertical loop of 2.5 m radius (pathsim tests): with the paper's drag (c_d = 2) only a
# loop this tight lets k V^2 exceed g at the top while the bottom stays (nearly) feasible.
name: sim_loop_tight
start: {position_m: [0, 0, -10], heading_deg: 0}
defaults: {radius_m: 2.5, omega_n_1pm: 1.0}
commands:
  - straight: {length_m: 40}
  - turn: {angle_deg: 360, axis: [0, 1, 0]}
  - straight: {length_m: 30}
