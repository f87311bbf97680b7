# A race course through five gates at different heights, closed. The straights, the climbing
# legs and the turn angles are free: pathc solves them so that the path passes every gate (in
# order) and ends where and how it starts. The gates were measured on a reference lap (hence
# their decimals): rounded to 0.1 m, the set asks one equation more than these free values can
# meet (two of the climbs trade height for the same straights), and pathc says NOT SOLVED.
name: gate_course
closed: true
start:
  position_m: [0, 0, -10]
defaults:
  radius_m: 15
  omega_n_1pm: 1.0
commands:
  - straight: {length_m: {free: [2, 80], start: 8}}
  - climb: {by_deg: {free: [5, 25], start: 15}, radius_m: 30}
  - straight: {length_m: {free: [5, 60], start: 20}}      # climbing
  - climb: {to_deg: 0, radius_m: 30}
  - turn: {angle_deg: {free: [60, 160], start: 120}}
  - straight: {length_m: {free: [5, 80], start: 20}}
  - climb: {by_deg: {free: [-25, -5], start: -15}, radius_m: 30}
  - straight: {length_m: {free: [5, 60], start: 15}}      # descending
  - climb: {to_deg: 0, radius_m: 30}
  - turn: {angle_deg: {free: [20, 120], start: 60}}
  - straight: {length_m: {free: [5, 80], start: 40}}
  - climb: {by_deg: 15, radius_m: 30}
  - straight: {length_m: {free: [5, 60], start: 20}}      # climbing
  - climb: {to_deg: 0, radius_m: 30}
  - turn: {angle_deg: {free: [45, 135], start: 90}}
  - straight: {length_m: {free: [5, 80], start: 40}}
  - turn: {angle_deg: {free: [45, 135], start: 90}}
  - climb: {by_deg: -15, radius_m: 30}
  - straight: {length_m: {free: [5, 60], start: 25}}      # descending
  - climb: {to_deg: 0, radius_m: 30}
  - straight: {length_m: {free: [25, 80], start: 30}}     # long enough to settle before the lap closes
gates:
  - {position_m: [43.786508, 0.181695, -17.218033]}
  - {position_m: [28.660228, 67.088321, -11.249665]}
  - {position_m: [-36.879356, 71.806031, -12.694276]}
  - {position_m: [-77.525963, 32.185935, -18.454678]}
  - {position_m: [-36.897359, 0.000000, -12.664447]}
