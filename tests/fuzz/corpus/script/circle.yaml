# A full circle of 20 m radius that starts already inside the steady turn (start.settled), so the
# curvature is constant and the path closes exactly: a holding pattern to fly lap after lap.
name: circle
closed: true
start:
  position_m: [0, 0, -10]
  heading_deg: 0
  settled: true
defaults:
  radius_m: 20
commands:
  - turn: {angle_deg: 360}
