commands:
  - turn: {angle_deg: 20, radius_m: 5, ramp_m: 9}
