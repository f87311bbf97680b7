# A vertical loop of 10 m radius inside straight and level flight heading north at 15 m altitude:
# the loop pitches up (right-handed about east), goes over the top inverted and comes back to the
# same straight line. Flown slowly it needs only ordinary attitudes; fast enough that
# k V^2 > g at the top, the vehicle must flip (the paper's flight tests did both).
name: vertical_loop
start:
  position_m: [0, 0, -15]
  heading_deg: 0
defaults:
  radius_m: 10
  omega_n_1pm: 1.5
commands:
  - straight: {length_m: 40}
  - turn: {angle_deg: 360, axis: [0, 1, 0]}   # about east: pitch up, over the top
  - straight: {length_m: 40}
