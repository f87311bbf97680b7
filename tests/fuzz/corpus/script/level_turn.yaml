# A long level right turn of curvature 0.05 1/m (radius 20 m) between level straights: the turn
# settles at its curvature, so its v_max is the closed form of a level turn (README, "pathcheck").
name: level_turn
start:
  position_m: [0, 0, -10]
  heading_deg: 0
defaults:
  kmax_1pm: 0.05
  omega_n_1pm: 1.0
commands:
  - straight: {length_m: 20}
  - turn: {angle_deg: 720}
  - straight: {length_m: 20}
