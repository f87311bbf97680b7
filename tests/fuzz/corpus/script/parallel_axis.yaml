commands:
  - turn: {angle_deg: 90, axis: [1, 0, 0]}
