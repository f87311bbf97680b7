#include "qpath/sim/dryden.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "qpath/sim/wind.hpp"
#include "qpath/source_location.hpp"

namespace qpath::sim {

namespace {

constexpr double kFootM = 0.3048;
constexpr double kKnotMps = 1852.0 / 3600.0;
constexpr double kLowTopFt = 1000.0;    // the low-altitude model holds below
constexpr double kHighBaseFt = 2000.0;  // the high-altitude model holds from
constexpr double kHighLengthFt = 1750.0;
constexpr double kMinAltitudeFt = 10.0;

// MIL-F-8785C figure 7 (MIL-HDBK-1797's probability-of-exceedance chart): sigma [ft/s] against
// altitude [ft] for the exceedance probabilities 1e-2 (light), 1e-3 (moderate), 1e-5 (severe).
constexpr std::array<double, 12> kTableAltitudeFt = {500.0,   1750.0,  3750.0,  7500.0,
                                                     15000.0, 25000.0, 35000.0, 45000.0,
                                                     55000.0, 65000.0, 75000.0, 80000.0};
static_assert(kTableAltitudeFt.back() * kFootM == kMaxDrydenAltitudeM,
              "the accepted altitudes end where the table does");
constexpr std::array<double, 12> kTableLightFps = {6.6, 6.9, 7.4, 6.7, 4.6, 2.7,
                                                   0.4, 0.0, 0.0, 0.0, 0.0, 0.0};
constexpr std::array<double, 12> kTableModerateFps = {8.6, 9.6, 10.6, 10.1, 8.0, 6.6,
                                                      5.0, 4.2, 2.7,  0.0,  0.0, 0.0};
constexpr std::array<double, 12> kTableSevereFps = {15.6, 17.6, 23.0, 23.6, 22.1, 20.0,
                                                    16.0, 15.1, 12.1, 7.9,  6.2,  5.1};

double lerp(double a, double b, double f) {
  return a + f * (b - a);
}

// int_0^d s^n e^(-2 s) ds for n = 0, 1, 2: a series for small d (no cancellation), else closed.
std::array<double, 3> exponential_moments(double d) {
  std::array<double, 3> m{};
  if (2.0 * d < 1.0) {
    // sum_k (-2)^k d^(n+k+1) / (k! (n+k+1)); the terms fall at least as fast as 1/k!.
    for (int n = 0; n < 3; ++n) {
      double power = std::pow(d, n + 1);  // (-2)^k d^(n+k+1) / k!
      double sum = 0.0;
      for (int k = 0; k < 40; ++k) {
        const double term = power / (n + k + 1);
        sum += term;
        if (std::abs(term) <= 1e-18 * std::abs(sum)) break;
        power *= -2.0 * d / (k + 1);
      }
      m[n] = sum;
    }
    return m;
  }
  const double e = std::exp(-2.0 * d);
  m[0] = 0.5 * (1.0 - e);
  m[1] = 0.25 - e * (0.5 * d + 0.25);
  m[2] = 0.25 - e * (0.5 * d * d + 0.5 * d + 0.25);
  return m;
}

double transverse_output(double sigma_mps, const Eigen::Vector2d& z) {
  // (1 + sqrt(3) p) / (1 + p)^2 of the states z1 = 2 n / (1 + p)^2, z2 = p z1.
  return 0.5 * sigma_mps * (z[0] + std::numbers::sqrt3 * z[1]);
}

}  // namespace

double wind_at_20ft_mps(TurbulenceSeverity severity) {
  switch (severity) {
    case TurbulenceSeverity::light:
      return 15.0 * kKnotMps;
    case TurbulenceSeverity::moderate:
      return 30.0 * kKnotMps;
    case TurbulenceSeverity::severe:
      return 45.0 * kKnotMps;
  }
  return 30.0 * kKnotMps;
}

DrydenScales dryden_low_altitude(double altitude_m, double wind_at_20ft_mps) {
  const double h_ft = std::clamp(altitude_m / kFootM, kMinAltitudeFt, kLowTopFt);
  const double base = 0.177 + 0.000823 * h_ft;
  DrydenScales s;
  s.length_w_m = h_ft * kFootM;
  s.length_u_m = s.length_v_m = h_ft / std::pow(base, 1.2) * kFootM;
  s.sigma_w_mps = 0.1 * wind_at_20ft_mps;
  s.sigma_u_mps = s.sigma_v_mps = s.sigma_w_mps / std::pow(base, 0.4);
  return s;
}

double dryden_high_altitude_sigma_mps(TurbulenceSeverity severity, double altitude_m) {
  const std::array<double, 12>& row = severity == TurbulenceSeverity::light      ? kTableLightFps
                                      : severity == TurbulenceSeverity::moderate ? kTableModerateFps
                                                                                 : kTableSevereFps;
  const double h_ft =
      std::clamp(altitude_m / kFootM, kTableAltitudeFt.front(), kTableAltitudeFt.back());
  std::size_t i = 1;
  while (i + 1 < kTableAltitudeFt.size() && h_ft > kTableAltitudeFt[i]) ++i;
  const double f =
      (h_ft - kTableAltitudeFt[i - 1]) / (kTableAltitudeFt[i] - kTableAltitudeFt[i - 1]);
  return lerp(row[i - 1], row[i], f) * kFootM;
}

DrydenScales dryden_scales(const DrydenTurbulence& p) {
  const double w20_mps = p.wind_at_20ft_mps.value_or(wind_at_20ft_mps(p.severity));
  const double h_ft = std::max(p.altitude_m / kFootM, kMinAltitudeFt);
  if (h_ft <= kLowTopFt) return dryden_low_altitude(p.altitude_m, w20_mps);
  const auto high = [&](double altitude_m) {
    DrydenScales s;
    s.length_u_m = s.length_v_m = s.length_w_m = kHighLengthFt * kFootM;
    s.sigma_u_mps = s.sigma_v_mps = s.sigma_w_mps =
        dryden_high_altitude_sigma_mps(p.severity, altitude_m);
    return s;
  };
  if (h_ft >= kHighBaseFt) return high(p.altitude_m);
  // Between the low model at 1000 ft and the high one at 2000 ft.
  const DrydenScales a = dryden_low_altitude(kLowTopFt * kFootM, w20_mps);
  const DrydenScales b = high(kHighBaseFt * kFootM);
  const double f = (h_ft - kLowTopFt) / (kHighBaseFt - kLowTopFt);
  return {lerp(a.length_u_m, b.length_u_m, f),   lerp(a.length_v_m, b.length_v_m, f),
          lerp(a.length_w_m, b.length_w_m, f),   lerp(a.sigma_u_mps, b.sigma_u_mps, f),
          lerp(a.sigma_v_mps, b.sigma_v_mps, f), lerp(a.sigma_w_mps, b.sigma_w_mps, f)};
}

double dryden_psd_longitudinal(double sigma_mps, double length_m, double airspeed_mps,
                               double omega_radps) {
  const double x = length_m * omega_radps / airspeed_mps;
  return sigma_mps * sigma_mps * 2.0 * length_m / (std::numbers::pi * airspeed_mps) / (1.0 + x * x);
}

double dryden_psd_transverse(double sigma_mps, double length_m, double airspeed_mps,
                             double omega_radps) {
  const double x2 = std::pow(length_m * omega_radps / airspeed_mps, 2);
  return sigma_mps * sigma_mps * length_m / (std::numbers::pi * airspeed_mps) * (1.0 + 3.0 * x2) /
         ((1.0 + x2) * (1.0 + x2));
}

DrydenTransverseStep dryden_transverse_step(double d) {
  DrydenTransverseStep step;
  if (!(d > 0.0)) return step;  // no distance: the identity, no noise
  d = std::min(d, 1e3);         // beyond, exp(-d) is 0 and the step the same
  // A = -I + N with N^2 = 0: exp(A s) = e^(-s) (I + N s), exp(A s) B = 2 e^(-s) (s, 1 - s).
  const double e = std::exp(-d);
  step.transition << e * (1.0 + d), e * d, -e * d, e * (1.0 - d);
  const std::array<double, 3> m = exponential_moments(d);
  step.noise_covariance << 4.0 * m[2], 4.0 * (m[1] - m[2]), 4.0 * (m[1] - m[2]),
      4.0 * (m[0] - 2.0 * m[1] + m[2]);
  const double l11 = std::sqrt(step.noise_covariance(0, 0));
  const double l21 = l11 > 0.0 ? step.noise_covariance(1, 0) / l11 : 0.0;
  const double l22 = std::sqrt(std::max(0.0, step.noise_covariance(1, 1) - l21 * l21));
  step.noise_factor << l11, 0.0, l21, l22;
  return step;
}

void check_dryden(const DrydenTurbulence& p) {
  const bool w20_ok =
      !p.wind_at_20ft_mps || (std::isfinite(*p.wind_at_20ft_mps) && *p.wind_at_20ft_mps >= 0.0 &&
                              *p.wind_at_20ft_mps <= kMaxDrydenW20Mps);
  if (!w20_ok || !(p.altitude_m >= 0.0 && p.altitude_m <= kMaxDrydenAltitudeM) ||
      !std::isfinite(p.min_airspeed_mps) || !(p.min_airspeed_mps > 0.0)) {
    throw InputError(fmt::format(
        "Dryden turbulence needs W20 in [0, {:g}] m/s, an altitude in [0, {:g}] m and V_min > 0 "
        "m/s",
        kMaxDrydenW20Mps, kMaxDrydenAltitudeM));
  }
}

DrydenFilter::DrydenFilter(const DrydenTurbulence& parameters, RandomGenerator& rng)
    : scales_(dryden_scales(parameters)), min_airspeed_mps_(parameters.min_airspeed_mps) {
  check_dryden(parameters);
  // The stationary distribution: every state of unit variance, independent.
  x_u_ = rng.normal();
  z_v_[0] = rng.normal();
  z_v_[1] = rng.normal();
  z_w_[0] = rng.normal();
  z_w_[1] = rng.normal();
}

void DrydenFilter::advance(double dt_s, double airspeed_mps, RandomGenerator& rng) {
  if (!(dt_s > 0.0)) return;
  const double v_mps = airspeed_mps > min_airspeed_mps_ ? airspeed_mps : min_airspeed_mps_;
  if (dt_s != step_dt_s_ || v_mps != step_airspeed_mps_) {
    step_dt_s_ = dt_s;
    step_airspeed_mps_ = v_mps;
    const double distance_m = v_mps * dt_s;
    a_u_ = std::exp(-distance_m / scales_.length_u_m);
    b_u_ = std::sqrt(-std::expm1(-2.0 * distance_m / scales_.length_u_m));
    step_v_ = dryden_transverse_step(distance_m / scales_.length_v_m);
    step_w_ = dryden_transverse_step(distance_m / scales_.length_w_m);
  }
  x_u_ = a_u_ * x_u_ + b_u_ * rng.normal();
  const auto transverse = [&rng](const DrydenTransverseStep& step, Eigen::Vector2d& z) {
    const double n1 = rng.normal();
    const double n2 = rng.normal();
    z = (step.transition * z + step.noise_factor * Eigen::Vector2d(n1, n2)).eval();
  };
  transverse(step_v_, z_v_);
  transverse(step_w_, z_w_);
}

Eigen::Vector3d DrydenFilter::uvw_mps() const {
  return {scales_.sigma_u_mps * x_u_, transverse_output(scales_.sigma_v_mps, z_v_),
          transverse_output(scales_.sigma_w_mps, z_w_)};
}

}  // namespace qpath::sim
