# A figure eight at 20 m altitude: two 270 deg turns of 15 m radius, right then left, joined by
# straights that cross at the start. The second half is the mirror image of the first, and the
# straight lengths are chosen (to 1e-12 m) so that each half returns to the crossing: the path
# closes exactly, curvature filter included.
name: figure_eight
closed: true
start:
  position_m: [0, 0, -20]
  heading_deg: 0
defaults:
  radius_m: 15
  omega_n_1pm: 2.0
commands:
  - straight: {length_m: 14.999563557110678}
  - turn: {angle_deg: 270}            # right, around the east lobe
  - straight: {length_m: 15.034442976620758}      # heading west through the crossing
  - straight: {length_m: 14.999563557110678}
  - turn: {angle_deg: -270}           # left, around the west lobe
  - straight: {length_m: 15.034442976620758}      # heading north, back to the start
