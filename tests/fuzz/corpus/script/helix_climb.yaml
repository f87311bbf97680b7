start: {settled: true}
defaults: {omega_n_1pm: 3}
commands:
  - helix: {angle_deg: 90, cylinder_radius_m: 2, axis: [0.2, 0, 1]}
  - climb: {to_deg: 30, ramp_m: 1}
