# Test vehicle of the feasibility tests (assumed values, not from the paper): a strong, low-drag
# aerobatic quadrotor for which the vertical loop of tests/data/vertical_loop.yaml is flyable
# slowly (ordinary attitudes) and again fast (a flip over the top), but not in between.
name: aerobatic
a_z_mps2: -30              # [m/s^2] specific thrust at delta_T = 1
delta_T_min: 0.1           # [-]
delta_T_max: 1.0           # [-]
c_d_1ps: 0.3               # [1/s] linear drag, eq 15
gravity_mps2: 9.80665      # [m/s^2]
body_rate_max_radps: 8     # [rad/s]
thrust_rate_max_1ps: 12    # [1/s]
motor_time_constant_s: 0.015  # [s]
rpm_max: 6000              # [rpm]
rpm_min: 3000              # [rpm]
rate_loop_omega_radps: 40  # [rad/s]
rate_loop_zeta: 1.0        # [-]
poles:
  omega_radps: 1.7         # [rad/s]
  zeta: 0.7                # [-]
  real_radps: 1.6          # [rad/s]
