# A climbing helix: pitch up to a 10 deg climb, two full right-hand turns about the vertical on a
# cylinder of 20 m radius at exactly that climb (255 m of helix, 44 m of climb), level off and fly
# out straight.
name: helix
start:
  position_m: [0, 0, -5]
  heading_deg: 90           # east
defaults:
  radius_m: 25              # for the climb transitions
  omega_n_1pm: 1.0
commands:
  - straight: {length_m: 20}
  - climb: {by_deg: 10}
  - helix: {angle_deg: 720, cylinder_radius_m: 20}   # axis defaults to [0, 0, 1]
  - climb: {to_deg: 0}
  - straight: {length_m: 20}
