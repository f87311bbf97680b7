#pragma once
// Dryden turbulence (MIL-F-8785C section 3.7, as MIL-HDBK-1797 restates it): the scale lengths and
// intensities by altitude and severity, the one-sided velocity spectra, and the three forming
// filters of a frozen field, advanced exactly over the distance flown in each step.
//
// Spectra (one-sided, omega in rad/s, integral over [0, inf) = sigma^2), in MIL-F-8785C's form:
//   Phi_u(omega) = sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u omega / V)^2)
//   Phi_v(omega) = sigma_v^2 (L_v / (pi V)) (1 + 3 (L_v omega / V)^2) / (1 + (L_v omega / V)^2)^2
//   Phi_w: Phi_v with L_w and sigma_w.
// MIL-HDBK-1797 writes the transverse ones as sigma^2 (2 L'/(pi V)) (1 + 12 (L' omega/V)^2) /
// (1 + 4 (L' omega/V)^2)^2 with its own L'_v = L_v / 2 and L'_w = L_w / 2: the same spectra. The
// lengths here are MIL-F-8785C's (L_w = h at low altitude, 1750 ft above 2000 ft).
//
// All quantities are SI; feet and knots appear only in the constants of the standard's formulas.

#include <cstdint>
#include <optional>

#include <Eigen/Core>

namespace qpath::sim {

class RandomGenerator;

//! The standard's three severities: W20 of 15, 30 and 45 kt at low altitude, and the exceedance
//! probabilities 1e-2, 1e-3 and 1e-5 of the high-altitude table.
enum class TurbulenceSeverity { light, moderate, severe };

//! Dryden turbulence parameters. The altitude is fixed for the flight (not the vehicle's height).
struct DrydenTurbulence {
  TurbulenceSeverity severity = TurbulenceSeverity::moderate;  //!< sets W20 and the table's row
  //! The wind speed at 20 ft (6.096 m) above ground [m/s], replacing the severity's W20 in the
  //! low-altitude intensities (below 2000 ft); unset: 15, 30 or 45 kt by severity.
  std::optional<double> wind_at_20ft_mps;
  double altitude_m = 10.0;       //!< height above ground, >= 0 [m] (clamped to >= 10 ft)
  double min_airspeed_mps = 1.0;  //!< V_min, > 0: the filters run at max(airspeed, V_min) [m/s]
};

//! Scale lengths and intensities (standard deviations) of the three components.
struct DrydenScales {
  double length_u_m = 0.0, length_v_m = 0.0, length_w_m = 0.0;     //!< L_u, L_v, L_w [m]
  double sigma_u_mps = 0.0, sigma_v_mps = 0.0, sigma_w_mps = 0.0;  //!< sigma_u, v, w [m/s]
};

//! The largest W20 accepted [m/s] (sigma_u at 10 ft is about 0.2 W20).
constexpr double kMaxDrydenW20Mps = 150.0;
//! The top of MIL-F-8785C's high-altitude intensity table, 80,000 ft [m].
constexpr double kMaxDrydenAltitudeM = 80000.0 * 0.3048;

//! Throws InputError unless W20 (if set) is in [0, kMaxDrydenW20Mps] m/s, the altitude in
//! [0, kMaxDrydenAltitudeM] m and V_min finite and > 0 m/s.
void check_dryden(const DrydenTurbulence& parameters);

//! W20 of a severity: 15, 30 or 45 kt [m/s].
double wind_at_20ft_mps(TurbulenceSeverity severity);

//! The low-altitude model (h <= 1000 ft) at altitude_m for a wind W20 [m/s]: L_w = h,
//! L_u = L_v = h / (0.177 + 0.000823 h)^1.2, sigma_w = 0.1 W20,
//! sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4 (h in ft, clamped to [10, 1000] ft).
DrydenScales dryden_low_altitude(double altitude_m, double wind_at_20ft_mps);

//! The medium/high-altitude intensity [m/s] at altitude_m: MIL-F-8785C figure 7 / MIL-HDBK-1797
//! probability-of-exceedance curve of the severity, linear in altitude between its points (held
//! below 500 ft and above 80000 ft).
double dryden_high_altitude_sigma_mps(TurbulenceSeverity severity, double altitude_m);

//! Scale lengths and intensities of the parameters: the low-altitude model below 1000 ft, the
//! high-altitude one (L = 1750 ft, sigma from the table) from 2000 ft, and linear in altitude
//! between the two models' values at 1000 and 2000 ft.
DrydenScales dryden_scales(const DrydenTurbulence& parameters);

//! Phi_u(omega) [(m/s)^2 / (rad/s)], one-sided, of sigma [m/s], L [m], V > 0 [m/s], omega
//! [rad/s].
double dryden_psd_longitudinal(double sigma_mps, double length_m, double airspeed_mps,
                               double omega_radps);

//! Phi_v(omega) or Phi_w(omega) [(m/s)^2 / (rad/s)], one-sided, in the same units.
double dryden_psd_transverse(double sigma_mps, double length_m, double airspeed_mps,
                             double omega_radps);

//! One exact step of the unit-variance transverse filter over a distance of d = V dt / L scale
//! lengths: z' = A z + B n (d/d(x/L)), A = [0 1; -1 -2], B = [0; 2], n unit white noise, whose
//! stationary covariance is the identity. z_next = transition z + noise_factor * (n1, n2) with
//! noise_factor the lower Cholesky factor of noise_covariance.
struct DrydenTransverseStep {
  Eigen::Matrix2d transition = Eigen::Matrix2d::Identity();    //!< exp(A d)
  Eigen::Matrix2d noise_covariance = Eigen::Matrix2d::Zero();  //!< int_0^d e^(A s) B B' e^(A' s)
  Eigen::Matrix2d noise_factor = Eigen::Matrix2d::Zero();      //!< lower Cholesky factor
};

//! The step of the transverse filter over d >= 0 scale lengths, accurate for small d as well.
DrydenTransverseStep dryden_transverse_step(double scale_lengths);

//! The three forming filters of a frozen Dryden field. The states are in units of the scale
//! lengths flown, so the field is a function of the distance flown alone and a change of airspeed
//! changes only how fast it is crossed. u is longitudinal (first order), v and w transverse
//! (second order); each output has the stationary standard deviation of its component.
class DrydenFilter {
 public:
  //! A filter for the parameters (checked with check_dryden), started from a draw of the
  //! stationary distribution (five normals: u, v1, v2, w1, w2).
  DrydenFilter(const DrydenTurbulence& parameters, RandomGenerator& rng);
  //! Advances the field over dt_s > 0 [s] at V = max(airspeed_mps, V_min), drawing five normals
  //! (u, v1, v2, w1, w2); the coefficients are recomputed when dt or V change. dt_s <= 0: nothing.
  void advance(double dt_s, double airspeed_mps, RandomGenerator& rng);
  //! (u, v, w) [m/s] along the filter's axes.
  Eigen::Vector3d uvw_mps() const;
  //! The scale lengths and intensities in use.
  const DrydenScales& scales() const { return scales_; }

 private:
  DrydenScales scales_;
  double min_airspeed_mps_;
  double x_u_ = 0.0;                               // unit variance
  Eigen::Vector2d z_v_ = Eigen::Vector2d::Zero();  // covariance I
  Eigen::Vector2d z_w_ = Eigen::Vector2d::Zero();
  // The coefficients of the last (dt, V).
  double step_dt_s_ = -1.0, step_airspeed_mps_ = -1.0;
  double a_u_ = 1.0, b_u_ = 0.0;
  DrydenTransverseStep step_v_, step_w_;
};

}  // namespace qpath::sim
