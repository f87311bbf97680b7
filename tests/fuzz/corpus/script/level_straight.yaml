# Straight and level flight north (test input): v_max = sqrt((delta_T_max a_z)^2 - g^2) / c_d.
name: level_straight
start:
  position_m: [0, 0, -10]
  heading_deg: 0
commands:
  - straight: {length_m: 50}
