# The paper's flat race track (Fig. 3, 8): two 60 m straights joined by two 180 deg turns of
# 15 m radius, flown clockwise seen from above at 10 m altitude. The lap starts halfway along
# the first straight, so both halves are identical and the path closes exactly.
name: race_track
closed: true
start:
  position_m: [0, 0, -10]   # NED: 10 m above the origin
  heading_deg: 0            # north
defaults:
  radius_m: 15
  omega_n_1pm: 1.0
commands:
  - straight: {length_m: 30}
  - turn: {angle_deg: 180}          # axis defaults to [0, 0, 1] (down): a right turn
  - straight: {length_m: 60}
  - turn: {angle_deg: 180}
  - straight: {length_m: 30}
