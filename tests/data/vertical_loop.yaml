# A vertical loop of 10 m radius between level straights heading north (test input of the
# feasibility tests): flyable slowly, not around V = g / c_d where the descending side would need
# less than the minimum thrust, flyable again faster, up to the thrust limit at the bottom.
name: vertical_loop_test
start:
  position_m: [0, 0, -15]
  heading_deg: 0
defaults:
  radius_m: 10
  omega_n_1pm: 1.5
commands:
  - straight: {length_m: 30}
  - turn: {angle_deg: 360, axis: [0, 1, 0]}
  - straight: {length_m: 30}
