# A tight vertical loop of 2.5 m radius: with the paper's drag (c_d = 2) only a loop this tight
# lets k V^2 exceed g at the top (the vehicle flips) while the bottom stays (nearly) feasible.
# Its v_max for the hummingbird is 2.43 m/s: at 6 m/s over the top the tilt rate it needs is 44 %
# more than the vehicle has. pathsim --speed 6 flies it 0.97 m off the path; with --preview,
# which slows down before the loop, 0.03 m.
name: flip_loop
start: {position_m: [0, 0, -10], heading_deg: 0}
defaults: {radius_m: 2.5, omega_n_1pm: 1.0}
commands:
  - straight: {length_m: 40}
  - turn: {angle_deg: 360, axis: [0, 1, 0]}
  - straight: {length_m: 30}
