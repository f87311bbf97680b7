// Dryden turbulence (qpath/sim/dryden.hpp): the spectra and their variance, the scale lengths and
// intensities against hand-computed values, the exact filter step, Welch estimates of long seeded
// runs against the model spectra, variances, the frozen field, V_min, the axes, determinism, the
// unchanged Gauss-Markov model and the text spec.

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "qpath/sim/dryden.hpp"
#include "qpath/sim/wind.hpp"
#include "qpath/sim/wind_spec.hpp"
#include "qpath/source_location.hpp"

using namespace qpath::sim;

namespace {

constexpr double kFt = 0.3048;

WindConfig dryden_config(TurbulenceSeverity severity, double altitude_m, std::uint64_t seed) {
  WindConfig c;
  Turbulence t;
  t.model = TurbulenceModel::dryden;
  t.dryden.severity = severity;
  t.dryden.altitude_m = altitude_m;
  t.seed = seed;
  c.turbulence = t;
  return c;
}

// In-place radix-2 FFT (x.size() a power of two).
void fft(std::vector<std::complex<double>>& x) {
  const std::size_t n = x.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(x[i], x[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = -2.0 * std::numbers::pi / static_cast<double>(len);
    const std::complex<double> w_len(std::cos(angle), std::sin(angle));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0, 0.0);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> a = x[i + k], b = x[i + k + len / 2] * w;
        x[i + k] = a + b;
        x[i + k + len / 2] = a - b;
        w *= w_len;
      }
    }
  }
}

// Welch's one-sided PSD [units^2 / Hz] at the bins k fs / m, k = 0 .. m/2, with periodic Hann
// windows of m samples overlapping by half, no detrending.
std::vector<double> welch(const std::vector<double>& x, std::size_t m, double fs_hz) {
  std::vector<double> window(m);
  double window_power = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    window[i] = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * i / static_cast<double>(m)));
    window_power += window[i] * window[i];
  }
  std::vector<double> psd(m / 2 + 1, 0.0);
  std::size_t segments = 0;
  std::vector<std::complex<double>> buffer(m);
  for (std::size_t start = 0; start + m <= x.size(); start += m / 2, ++segments) {
    for (std::size_t i = 0; i < m; ++i) buffer[i] = x[start + i] * window[i];
    fft(buffer);
    for (std::size_t k = 0; k <= m / 2; ++k) psd[k] += std::norm(buffer[k]);
  }
  for (std::size_t k = 0; k <= m / 2; ++k) {
    const double one_sided = (k == 0 || k == m / 2) ? 1.0 : 2.0;
    psd[k] *= one_sided / (fs_hz * window_power * static_cast<double>(segments));
  }
  return psd;
}

// The integral of f over [0, pi/2] by Simpson's rule with n (even) intervals.
template <class F>
double simpson(F f, int n) {
  const double h = 0.5 * std::numbers::pi / n;
  double sum = f(0.0) + f(0.5 * std::numbers::pi);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(i * h);
  return sum * h / 3.0;
}

}  // namespace

TEST_CASE("Dryden spectra: each integrates to sigma^2; the transverse one is MIL-HDBK-1797's",
          "[dryden]") {
  for (const double sigma : {0.3, 1.0, 2.5}) {
    for (const double length : {3.0, 50.0, 533.4}) {
      for (const double v : {1.0, 7.0, 20.0}) {
        // omega = (V / L) tan(theta): the integrands are smooth on [0, pi/2].
        const double c = v / length;
        const auto u = [&](double th) {
          const double t = std::tan(th), sec2 = 1.0 + t * t;
          return dryden_psd_longitudinal(sigma, length, v, c * t) * c * sec2;
        };
        const auto tr = [&](double th) {
          if (th >= 0.5 * std::numbers::pi) return 3.0 * sigma * sigma / std::numbers::pi;
          const double t = std::tan(th), sec2 = 1.0 + t * t;
          return dryden_psd_transverse(sigma, length, v, c * t) * c * sec2;
        };
        CHECK(simpson(u, 2000) == Approx(sigma * sigma).epsilon(1e-9));
        CHECK(simpson(tr, 2000) == Approx(sigma * sigma).epsilon(1e-9));
        // MIL-HDBK-1797: sigma^2 (2 L'/(pi V)) (1 + 12 (L' w/V)^2) / (1 + 4 (L' w/V)^2)^2, L' =
        // L/2.
        for (const double omega : {0.0, 0.1 * c, c, 3.0 * c, 40.0 * c}) {
          const double lh = 0.5 * length;
          const double x2 = std::pow(lh * omega / v, 2);
          const double hdbk = sigma * sigma * 2.0 * lh / (std::numbers::pi * v) *
                              (1.0 + 12.0 * x2) / std::pow(1.0 + 4.0 * x2, 2);
          CHECK(dryden_psd_transverse(sigma, length, v, omega) == Approx(hdbk).epsilon(1e-12));
        }
        // The low-frequency levels: 2 L sigma^2 / (pi V) and L sigma^2 / (pi V).
        CHECK(dryden_psd_longitudinal(sigma, length, v, 0.0) ==
              Approx(2.0 * length * sigma * sigma / (std::numbers::pi * v)));
        CHECK(dryden_psd_transverse(sigma, length, v, 0.0) ==
              Approx(length * sigma * sigma / (std::numbers::pi * v)));
      }
    }
  }
}

TEST_CASE("Dryden scales: lengths and intensities by altitude and severity", "[dryden]") {
  CHECK(wind_at_20ft_mps(TurbulenceSeverity::light) == Approx(7.716667).epsilon(1e-6));
  CHECK(wind_at_20ft_mps(TurbulenceSeverity::moderate) == Approx(15.433333).epsilon(1e-6));
  CHECK(wind_at_20ft_mps(TurbulenceSeverity::severe) == Approx(23.15).epsilon(1e-6));
  const auto scales = [](TurbulenceSeverity s, double altitude_m) {
    DrydenTurbulence p;
    p.severity = s;
    p.altitude_m = altitude_m;
    return dryden_scales(p);
  };
  struct Case {
    TurbulenceSeverity severity;
    double altitude_m, length_u_m, length_w_m, sigma_u_mps, sigma_w_mps;
  };
  // By hand (h in ft, W20 in kt): L_u = h / (0.177 + 0.000823 h)^1.2, sigma_u = 0.1 W20 /
  // (0.177 + 0.000823 h)^0.4; between 1000 and 2000 ft linear from (1000 ft, 0.1 W20) to
  // (1750 ft, table at 2000 ft); the table between its points.
  const Case cases[] = {
      // Low altitude.
      {TurbulenceSeverity::light, 50 * kFt, 94.728074, 15.24, 1.4188211, 0.77166667},
      {TurbulenceSeverity::moderate, 500 * kFt, 287.93152, 152.4, 1.9079243, 1.5433333},
      {TurbulenceSeverity::severe, 10 * kFt, 23.054801, 3.048, 4.5442945, 2.315},
      {TurbulenceSeverity::moderate, 5 * kFt, 23.054801, 3.048, 3.0295296, 1.5433333},  // 10 ft
      {TurbulenceSeverity::moderate, 0.0, 23.054801, 3.048, 3.0295296, 1.5433333},      // 10 ft
      {TurbulenceSeverity::light, 1000 * kFt, 304.8, 304.8, 0.77166667, 0.77166667},
      // Between: severe at 1500 ft (halfway to 17.6 + 5.4 * 250 / 2000 ft/s), light at 1250 ft.
      {TurbulenceSeverity::severe, 1500 * kFt, 419.1, 419.1, 3.94261, 3.94261},
      {TurbulenceSeverity::light, 1250 * kFt, 361.95, 361.95, 1.1092925, 1.1092925},
      // The table: 9.6 + 1.0 * 250 / 2000 ft/s; 10.1 - 2.1 * 2500 / 7500; 2.7 - 2.3 / 2;
      // above 80000 ft its last value.
      {TurbulenceSeverity::moderate, 2000 * kFt, 533.4, 533.4, 2.96418, 2.96418},
      {TurbulenceSeverity::moderate, 10000 * kFt, 533.4, 533.4, 2.86512, 2.86512},
      {TurbulenceSeverity::light, 30000 * kFt, 533.4, 533.4, 0.47244, 0.47244},
      {TurbulenceSeverity::severe, 100000 * kFt, 533.4, 533.4, 1.55448, 1.55448},
  };
  for (const Case& c : cases) {
    const DrydenScales s = scales(c.severity, c.altitude_m);
    CAPTURE(static_cast<int>(c.severity), c.altitude_m);
    CHECK(s.length_u_m == Approx(c.length_u_m).epsilon(1e-6));
    CHECK(s.length_v_m == s.length_u_m);
    CHECK(s.length_w_m == Approx(c.length_w_m).epsilon(1e-6));
    CHECK(s.sigma_u_mps == Approx(c.sigma_u_mps).epsilon(1e-6));
    CHECK(s.sigma_v_mps == s.sigma_u_mps);
    CHECK(s.sigma_w_mps == Approx(c.sigma_w_mps).epsilon(1e-6));
  }
  // The regimes meet: continuous at 1000 ft and at 2000 ft.
  for (const TurbulenceSeverity sev :
       {TurbulenceSeverity::light, TurbulenceSeverity::moderate, TurbulenceSeverity::severe}) {
    for (const double h_ft : {1000.0, 2000.0}) {
      const DrydenScales below = scales(sev, h_ft * kFt * (1.0 - 1e-9));
      const DrydenScales above = scales(sev, h_ft * kFt * (1.0 + 1e-9));
      CHECK(above.length_u_m == Approx(below.length_u_m).epsilon(1e-6));
      CHECK(above.length_w_m == Approx(below.length_w_m).epsilon(1e-6));
      CHECK(above.sigma_u_mps == Approx(below.sigma_u_mps).epsilon(1e-6));
      CHECK(above.sigma_w_mps == Approx(below.sigma_w_mps).epsilon(1e-6));
    }
  }
  // W20 given directly replaces the severity's at low altitude.
  DrydenTurbulence p;
  p.wind_at_20ft_mps = 10.0;
  p.altitude_m = 50 * kFt;
  CHECK(dryden_scales(p).sigma_w_mps == Approx(1.0));
  CHECK(dryden_scales(p).sigma_u_mps == Approx(1.0 / std::pow(0.177 + 0.000823 * 50, 0.4)));
  p.altitude_m = 3000 * kFt;  // the table, by severity (moderate)
  CHECK(dryden_scales(p).sigma_w_mps ==
        Approx(dryden_high_altitude_sigma_mps(TurbulenceSeverity::moderate, 3000 * kFt)));
  CHECK(dryden_high_altitude_sigma_mps(TurbulenceSeverity::severe, 1750 * kFt) ==
        Approx(17.6 * kFt));
  CHECK(dryden_high_altitude_sigma_mps(TurbulenceSeverity::light, 100 * kFt) == Approx(6.6 * kFt));
}

TEST_CASE("Dryden transverse step: exact, consistent and positive at any distance", "[dryden]") {
  for (const double d : {1e-9, 1e-4, 0.01, 0.3, 0.4999, 0.5001, 0.7, 3.0, 40.0, 1e6}) {
    CAPTURE(d);
    const DrydenTransverseStep s = dryden_transverse_step(d);
    // The stationary covariance I is kept: Q = I - T T'.
    const Eigen::Matrix2d stationary = s.transition * s.transition.transpose() + s.noise_covariance;
    CHECK((stationary - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff() < 1e-13);
    CHECK(s.noise_covariance(0, 0) > 0.0);
    CHECK(s.noise_factor(1, 1) > 0.0);
    CHECK(s.noise_factor.allFinite());
    CHECK(
        (s.noise_factor * s.noise_factor.transpose() - s.noise_covariance).cwiseAbs().maxCoeff() <=
        1e-15 + 1e-12 * s.noise_covariance.cwiseAbs().maxCoeff());
    // Two half steps are one step (transition and covariance).
    const DrydenTransverseStep h = dryden_transverse_step(0.5 * d);
    const Eigen::Matrix2d t2 = h.transition * h.transition;
    const Eigen::Matrix2d q2 =
        h.transition * h.noise_covariance * h.transition.transpose() + h.noise_covariance;
    CHECK((t2 - s.transition).cwiseAbs().maxCoeff() < 1e-13);
    CHECK((q2 - s.noise_covariance).cwiseAbs().maxCoeff() <=
          1e-13 * s.noise_covariance.cwiseAbs().maxCoeff());
  }
  // Small distances: Q ~ 4 [d^3/3, d^2/2; d^2/2, d] (relative, where I - T T' has no digits left).
  const DrydenTransverseStep tiny = dryden_transverse_step(1e-7);
  CHECK(tiny.noise_covariance(0, 0) == Approx(4e-21 / 3.0).epsilon(1e-6));
  CHECK(tiny.noise_covariance(0, 1) == Approx(2e-14).epsilon(1e-6));
  CHECK(tiny.noise_covariance(1, 1) == Approx(4e-7).epsilon(1e-6));
  // No distance: nothing moves.
  CHECK(dryden_transverse_step(0.0).transition == Eigen::Matrix2d::Identity());
  CHECK(dryden_transverse_step(0.0).noise_factor == Eigen::Matrix2d::Zero());
}

TEST_CASE("Dryden: Welch PSDs of long seeded runs follow the model over a decade", "[dryden]") {
  // Cases from a seeded draw: seed, airspeed, altitude (log-uniform in five bands from 2 m to
  // 3 km, so over all three regimes), sample rate; the severities in turn. Each axis flies its own
  // run at fs = 64 to 128 f_c (f_c = V / (2 pi L); aliasing below 0.5 % on the decade), checked on
  // the decade [0.3, 3] f_c: 2048-sample Hann segments (f_c / 32 to f_c / 16 apart, 43 to 96 bins
  // in the decade), 600 of them, so a bin's relative standard deviation is about 4 % and 20 % is
  // about 5 of them.
  RandomGenerator draw(20240516);
  constexpr std::size_t kSegment = 2048, kSegments = 600;
  constexpr std::size_t kSamples = kSegment / 2 * (kSegments + 1);
  double worst[3] = {0.0, 0.0, 0.0};
  for (int c = 0; c < 5; ++c) {
    const std::uint64_t seed = 1 + static_cast<std::uint64_t>(draw.uniform() * 1e9);
    const double airspeed_mps = 2.0 + 13.0 * draw.uniform();
    const double altitude_m = 2.0 * std::pow(1500.0, (c + draw.uniform()) / 5.0);  // 2 m .. 3 km
    const auto severity = static_cast<TurbulenceSeverity>(c % 3);
    const double rate = 64.0 + 64.0 * draw.uniform();  // samples per 1 / f_c
    const WindConfig config = dryden_config(severity, altitude_m, seed);
    const DrydenScales s = dryden_scales(config.turbulence->dryden);
    for (int axis = 0; axis < 3; ++axis) {
      const double length_m = axis == 0 ? s.length_u_m : axis == 1 ? s.length_v_m : s.length_w_m;
      const double sigma_mps = axis == 0   ? s.sigma_u_mps
                               : axis == 1 ? s.sigma_v_mps
                                           : s.sigma_w_mps;
      const double fc_hz = airspeed_mps / (2.0 * std::numbers::pi * length_m);
      const double fs_hz = rate * fc_hz;
      WindModel wind(config);
      std::vector<double> x(kSamples);
      for (std::size_t i = 0; i < kSamples; ++i) {
        x[i] = wind.at(0.0)[axis];  // u north, v east, w down (no direction given)
        wind.advance(1.0 / fs_hz, airspeed_mps);
      }
      const std::vector<double> psd = welch(x, kSegment, fs_hz);
      double worst_here = 0.0, sum_ratio = 0.0;
      int bins = 0;
      for (std::size_t k = 1; k < psd.size(); ++k) {
        const double f_hz = static_cast<double>(k) * fs_hz / kSegment;
        if (f_hz < 0.3 * fc_hz || f_hz > 3.0 * fc_hz) continue;
        const double omega = 2.0 * std::numbers::pi * f_hz;
        const double model = axis == 0
                                 ? dryden_psd_longitudinal(sigma_mps, length_m, airspeed_mps, omega)
                                 : dryden_psd_transverse(sigma_mps, length_m, airspeed_mps, omega);
        // [units^2/Hz] to [units^2/(rad/s)]: divide by 2 pi.
        const double ratio = psd[k] / (2.0 * std::numbers::pi) / model;
        worst_here = std::max(worst_here, std::abs(ratio - 1.0));
        sum_ratio += ratio;
        ++bins;
      }
      worst[axis] = std::max(worst[axis], worst_here);
      INFO("case " << c << " axis "
                   << "uvw"[axis] << ": seed " << seed << ", V " << airspeed_mps << " m/s, h "
                   << altitude_m << " m, severity " << static_cast<int>(severity) << ", fs / f_c "
                   << rate << ", L " << length_m << " m, sigma " << sigma_mps << " m/s, " << bins
                   << " bins, worst |ratio - 1| " << worst_here << ", mean ratio "
                   << sum_ratio / bins);
      CHECK(bins >= 40);
      CHECK(worst_here < 0.2);
      // No bias: the mean over the decade's bins is within 3 % (about 4 standard deviations).
      CHECK(sum_ratio / bins == Approx(1.0).epsilon(0.03));
    }
  }
  INFO("worst |ratio - 1| over all cases: u " << worst[0] << ", v " << worst[1] << ", w "
                                              << worst[2]);
  CHECK(std::max({worst[0], worst[1], worst[2]}) < 0.2);
}

TEST_CASE("Dryden: variances are sigma^2, components uncorrelated, start stationary", "[dryden]") {
  RandomGenerator draw(77);
  for (int c = 0; c < 3; ++c) {
    const std::uint64_t seed = 1 + static_cast<std::uint64_t>(draw.uniform() * 1e9);
    const double airspeed_mps = 1.5 + 15.0 * draw.uniform();
    const double altitude_m = 2.0 * std::pow(1500.0, (c + draw.uniform()) / 3.0);  // 2 m .. 3 km
    const auto severity = static_cast<TurbulenceSeverity>(c % 3);
    const WindConfig config = dryden_config(severity, altitude_m, seed);
    const DrydenScales s = dryden_scales(config.turbulence->dryden);
    // 0.1 of the longest scale length per step, 400000 steps: 40000 lengths, about 0.7 % of
    // relative standard deviation on the variance.
    const double longest_m = std::max({s.length_u_m, s.length_v_m, s.length_w_m});
    const double dt_s = 0.1 * longest_m / airspeed_mps;
    WindModel wind(config);
    const int n = 400000;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d sum2 = Eigen::Matrix3d::Zero();
    for (int i = 0; i < n; ++i) {
      wind.advance(dt_s, airspeed_mps);
      const Eigen::Vector3d w = wind.at(0.0);
      sum += w;
      sum2 += w * w.transpose();
    }
    const Eigen::Matrix3d cov = sum2 / n - (sum / n) * (sum / n).transpose();
    const Eigen::Vector3d sigma(s.sigma_u_mps, s.sigma_v_mps, s.sigma_w_mps);
    INFO("case " << c << ": h " << altitude_m << " m, V " << airspeed_mps << " m/s, variance / "
                 << "sigma^2 " << cov(0, 0) / (sigma[0] * sigma[0]) << ", "
                 << cov(1, 1) / (sigma[1] * sigma[1]) << ", " << cov(2, 2) / (sigma[2] * sigma[2]));
    for (int i = 0; i < 3; ++i) {
      CHECK(cov(i, i) == Approx(sigma[i] * sigma[i]).epsilon(0.03));
      for (int j = 0; j < i; ++j) CHECK(std::abs(cov(i, j)) < 0.03 * sigma[i] * sigma[j]);
    }
  }
  // The first sample, over many seeds, already has the stationary variance (3000 seeds: about
  // 2.6 % relative standard deviation).
  const DrydenScales s =
      dryden_scales(dryden_config(TurbulenceSeverity::light, 40.0, 1).turbulence->dryden);
  Eigen::Vector3d sum2 = Eigen::Vector3d::Zero();
  const int seeds = 3000;
  for (int seed = 1; seed <= seeds; ++seed) {
    const WindModel wind(dryden_config(TurbulenceSeverity::light, 40.0, seed));
    sum2 += wind.at(0.0).cwiseAbs2();
  }
  CHECK(sum2[0] / seeds == Approx(s.sigma_u_mps * s.sigma_u_mps).epsilon(0.12));
  CHECK(sum2[1] / seeds == Approx(s.sigma_v_mps * s.sigma_v_mps).epsilon(0.12));
  CHECK(sum2[2] / seeds == Approx(s.sigma_w_mps * s.sigma_w_mps).epsilon(0.12));
}

TEST_CASE("Dryden: a frozen field, V_min, the axes, determinism", "[dryden]") {
  const WindConfig config = dryden_config(TurbulenceSeverity::moderate, 30.0, 11);
  SECTION("the field is a function of the distance flown") {
    WindModel slow(config), fast(config), other(config);
    bool differs = false;
    for (int i = 0; i < 2000; ++i) {
      slow.advance(0.01, 2.0);
      fast.advance(0.005, 4.0);
      other.advance(0.01, 3.0);
      REQUIRE(slow.at(0.0) == fast.at(0.0));
      differs = differs || other.at(0.0) != slow.at(0.0);
    }
    CHECK(differs);
  }
  SECTION("below V_min the filters run at V_min; the field still moves and stays finite") {
    WindModel at_min(config), zero(config), half(config), nan(config);
    double moved = 0.0;
    Eigen::Vector3d previous = at_min.at(0.0);
    for (int i = 0; i < 20000; ++i) {
      at_min.advance(0.01, 1.0);
      zero.advance(0.01, 0.0);
      half.advance(0.01, 0.5);
      nan.advance(0.01, std::nan(""));
      REQUIRE(zero.at(0.0) == at_min.at(0.0));
      REQUIRE(half.at(0.0) == at_min.at(0.0));
      REQUIRE(nan.at(0.0) == at_min.at(0.0));
      REQUIRE(at_min.at(0.0).allFinite());
      moved = std::max(moved, (at_min.at(0.0) - previous).norm());
      previous = at_min.at(0.0);
    }
    CHECK(moved > 0.0);
    CHECK(at_min.at(0.0).norm() < 20.0);
    // A larger V_min is used as such.
    WindConfig slow_floor = config;
    slow_floor.turbulence->dryden.min_airspeed_mps = 2.0;
    WindModel floor_a(slow_floor), floor_b(slow_floor), plain(config);
    for (int i = 0; i < 100; ++i) {
      floor_a.advance(0.01, 1.5);
      floor_b.advance(0.01, 2.0);
      plain.advance(0.01, 1.5);
    }
    CHECK(floor_a.at(0.0) == floor_b.at(0.0));
    CHECK(plain.at(0.0) != floor_a.at(0.0));
  }
  SECTION("u follows the horizontal air-relative velocity, v is to its right, w down") {
    WindModel east(config), north(config);
    for (int i = 0; i < 100; ++i) {
      east.advance(0.01, Eigen::Vector3d(0.0, 5.0, 0.0));
      north.advance(0.01, 5.0);
      const Eigen::Vector3d n = north.at(0.0), e = east.at(0.0);
      REQUIRE(e == Eigen::Vector3d(-n.y(), n.x(), n.z()));
    }
    // Mostly vertical (horizontal 0.3 < V_min): the direction is held, the speed is the norm.
    const Eigen::Vector3d climb(0.3, 0.0, -4.0);
    east.advance(0.01, climb);
    north.advance(0.01, climb.norm());
    const Eigen::Vector3d n = north.at(0.0), e = east.at(0.0);
    CHECK(e == Eigen::Vector3d(-n.y(), n.x(), n.z()));
    // South-west at 45 degrees: u = -(N + E)/sqrt 2 component.
    WindModel sw(config), ref(config);
    sw.advance(0.01, Eigen::Vector3d(-3.0, -3.0, 0.0));
    ref.advance(0.01, std::sqrt(18.0));
    const Eigen::Vector3d r = ref.at(0.0), w = sw.at(0.0);
    const double c = std::sqrt(0.5);
    CHECK(w.x() == Approx(-c * r.x() + c * r.y()));
    CHECK(w.y() == Approx(-c * r.x() - c * r.y()));
    CHECK(w.z() == r.z());
  }
  SECTION("the same seed gives the same bits, another seed other numbers") {
    WindConfig seed12 = config;
    seed12.turbulence->seed = 12;
    WindModel a(config), b(config), d(seed12);
    CHECK(a.at(0.0) == b.at(0.0));
    CHECK(a.at(0.0) != d.at(0.0));
    int same = 0;
    for (int i = 0; i < 5000; ++i) {
      const double v = 3.0 + std::sin(0.01 * i);
      a.advance(0.004, v);
      b.advance(0.004, v);
      d.advance(0.004, v);
      REQUIRE(a.at(0.0) == b.at(0.0));
      same += a.at(0.0) == d.at(0.0);
    }
    CHECK(same == 0);
  }
  SECTION("bad parameters are refused") {
    WindConfig bad = config;
    bad.turbulence->dryden.min_airspeed_mps = 0.0;
    CHECK_THROWS_AS(WindModel(bad), qpath::InputError);
    bad = config;
    bad.turbulence->dryden.altitude_m = -1.0;
    CHECK_THROWS_AS(WindModel(bad), qpath::InputError);
    bad = config;
    bad.turbulence->dryden.wind_at_20ft_mps = std::nan("");
    CHECK_THROWS_AS(WindModel(bad), qpath::InputError);
    CHECK_NOTHROW(WindModel(config));
  }
}

TEST_CASE("Gauss-Markov turbulence: unchanged, airspeed ignored", "[dryden]") {
  // The model as it always was: sigma n per axis at the start, then a x + sigma sqrt(1 - a^2) n
  // with a = exp(-dt V_ref / L), from the same generator.
  WindConfig c;
  c.turbulence = Turbulence{};
  c.turbulence->sigma_mps = 0.8;
  c.turbulence->seed = 5;
  CHECK(c.turbulence->model == TurbulenceModel::gauss_markov);
  WindModel wind(c);
  RandomGenerator rng(5);
  Eigen::Vector3d x;
  for (int i = 0; i < 3; ++i) x[i] = 0.8 * rng.normal();
  // (At run time, as the model does: a compiler may fold exp of constants to another last bit.)
  volatile double dt_s = 0.01, speed_mps = 10.0, length_m = 50.0, sigma_mps = 0.8;
  const double a = std::exp(-dt_s * speed_mps / length_m);
  const double b = sigma_mps * std::sqrt(1.0 - a * a);
  for (int k = 0; k < 1000; ++k) {
    REQUIRE(wind.at(0.0) == x);
    wind.advance(0.01, k % 2 ? 0.0 : 25.0);
    for (int i = 0; i < 3; ++i) x[i] = a * x[i] + b * rng.normal();
  }
  CHECK(wind.at(0.0) == x);
}

TEST_CASE("parse_turbulence: dryden:SEVERITY[:ALTITUDE_m] and SIGMA[:L]", "[dryden]") {
  const Turbulence light = parse_turbulence("dryden:light", 9);
  CHECK(light.model == TurbulenceModel::dryden);
  CHECK(light.dryden.severity == TurbulenceSeverity::light);
  CHECK(light.dryden.altitude_m == 10.0);
  CHECK_FALSE(light.dryden.wind_at_20ft_mps);
  CHECK(light.seed == 9);
  const Turbulence moderate = parse_turbulence("dryden:moderate:50", 1);
  CHECK(moderate.dryden.severity == TurbulenceSeverity::moderate);
  CHECK(moderate.dryden.altitude_m == 50.0);
  const Turbulence severe = parse_turbulence("dryden:severe:2500", 1);
  CHECK(severe.dryden.severity == TurbulenceSeverity::severe);
  CHECK(severe.dryden.altitude_m == 2500.0);
  const Turbulence w20 = parse_turbulence("dryden:7.5:100", 1);
  CHECK(w20.dryden.wind_at_20ft_mps == 7.5);
  CHECK(w20.dryden.altitude_m == 100.0);
  CHECK(parse_turbulence("dryden:0", 1).dryden.wind_at_20ft_mps == 0.0);
  CHECK(parse_turbulence("dryden:light:0", 1).dryden.altitude_m == 0.0);
  const Turbulence gm = parse_turbulence("1.5:40", 3);
  CHECK(gm.model == TurbulenceModel::gauss_markov);
  CHECK(gm.sigma_mps == 1.5);
  CHECK(gm.length_scale_m == 40.0);
  CHECK(parse_turbulence("2", 3).length_scale_m == 50.0);

  using Catch::Contains;
  const auto rejects = [](const std::string& text, const std::string& part) {
    CAPTURE(text);
    CHECK_THROWS_AS(parse_turbulence(text, 1), qpath::InputError);
    CHECK_THROWS_WITH(parse_turbulence(text, 1), Contains("--turbulence") && Contains(part));
  };
  rejects("dryden", "dryden:SEVERITY[:ALTITUDE_m]");
  rejects("dryden:", "dryden:SEVERITY[:ALTITUDE_m]");
  rejects("drydenlight", "dryden:SEVERITY[:ALTITUDE_m]");
  rejects("dryden:strong", "unknown severity 'strong'");
  rejects("dryden:Light", "unknown severity 'Light'");
  rejects("dryden:0x10", "unknown severity '0x10'");
  rejects("dryden:light:", "ALTITUDE_m, got '' in 'dryden:light:'");
  rejects("dryden:light:abc", "ALTITUDE_m, got 'abc'");
  rejects("dryden:light:nan", "ALTITUDE_m, got 'nan'");
  rejects("dryden:light:-5", "altitude must be in [0, 24384] m");
  rejects("dryden:severe:24385", "the model's table ends at 80,000 ft");
  rejects("dryden:light:10:3", "got 'dryden:light:10:3'");
  rejects("dryden:-1", "W20 must be within [0, 150] m/s");
  rejects("dryden:200", "W20 must be within [0, 150] m/s");
  rejects("dryden:1e", "W20 [m/s], got '1e'");
  rejects("dryden:5:400", "low-altitude model only");
  rejects("dryden::10", "dryden:SEVERITY[:ALTITUDE_m]");
  rejects("-1", "SIGMA[:L]");
  rejects("1:2:3", "dryden:SEVERITY");
  rejects("50.0001", "SIGMA in [0, 50] m/s");  // the simulator's own limits, named with the flag
  rejects("1:100001", "L in (0, 100000] m");
  CHECK_NOTHROW(parse_turbulence("50:100000", 1));
  CHECK_NOTHROW(parse_turbulence("dryden:5:304.8", 1));
}

TEST_CASE("parse_wind_vector, parse_gust: the simulator's limits, named with the flag", "[sim]") {
  using Catch::Contains;
  CHECK(parse_wind_vector("150,0,0", "--wind").x() == 150.0);
  CHECK_THROWS_WITH(parse_wind_vector("100,100,100", "--wind"),
                    Contains("--wind: expected a wind of at most 150 m/s") && Contains("173.205"));
  CHECK_THROWS_WITH(parse_gust("1:2:0,151,0"), Contains("--gust amplitude") && Contains("150"));
  CHECK_THROWS_WITH(parse_gust("1:0:1,0,0"), Contains("--gust: expected a duration in (0, 1e+06]"));
  CHECK_THROWS_WITH(parse_gust("1:1000001:1,0,0"), Contains("duration in (0, 1e+06]"));
  CHECK_THROWS_WITH(parse_gust("-100000001:1:1,0,0"), Contains("a start within 1e+08 s"));
  CHECK(parse_gust("-100000000:1000000:0,0,150").duration_s == 1e6);
}
