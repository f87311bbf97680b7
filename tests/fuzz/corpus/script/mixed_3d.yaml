# A 3D course that mixes everything: a turn with clothoid ramps, a climb, a climbing helix to the
# left (15 deg on an 18 m cylinder), a level-off, a vertical loop, a turn about a tilted axis (a
# banked, descending arc) and a final straight.
name: mixed_3d
start:
  position_m: [0, 0, -10]
  heading_deg: 0
defaults:
  radius_m: 15
  omega_n_1pm: 1.0
  ramp_m: 5                 # clothoid ramps into and out of every turn
commands:
  - straight: {length_m: 30}
  - turn: {angle_deg: 90}                                 # right, to the east
  - straight: {length_m: 20}
  - climb: {by_deg: 15, radius_m: 30}
  - helix: {angle_deg: -360, cylinder_radius_m: 18}       # a left-hand climbing circle
  - climb: {to_deg: 0, radius_m: 30}
  - straight: {length_m: 25}
  - turn: {angle_deg: 360, axis: [1, 0, 0], radius_m: 12, ramp_m: 0}   # vertical loop (heading east)
  - straight: {length_m: 20}
  - turn: {angle_deg: -120, axis: [0, 0.5, 1]}            # left about a tilted axis: descends
  - straight: {length_m: 30}
