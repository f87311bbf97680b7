#include "qpath/sim/wind.hpp"

#include <cmath>
#include <numbers>

namespace qpath::sim {

namespace {

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::uint64_t rotl(std::uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}

}  // namespace

RandomGenerator::RandomGenerator(std::uint64_t seed) {
  for (std::uint64_t& s : s_) s = splitmix64(seed);
}

double RandomGenerator::uniform() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return static_cast<double>(result >> 11) * 0x1.0p-53;
}

double RandomGenerator::normal() {
  if (spare_) {
    const double value = *spare_;
    spare_.reset();
    return value;
  }
  const double u1 = 1.0 - uniform();  // (0, 1]
  const double u2 = uniform();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  spare_ = radius * std::sin(angle);
  return radius * std::cos(angle);
}

namespace {

// (u, v, w) along u = (u_axis, 0), v = (-u_axis.y, u_axis.x, 0) (right of u, z down) and w down,
// in N.
Eigen::Vector3d dryden_in_N(const Eigen::Vector3d& uvw, const Eigen::Vector2d& u_axis) {
  return {u_axis.x() * uvw.x() - u_axis.y() * uvw.y(), u_axis.y() * uvw.x() + u_axis.x() * uvw.y(),
          uvw.z()};
}

}  // namespace

WindModel::WindModel(const WindConfig& config)
    : config_(config), rng_(config.turbulence ? config.turbulence->seed : 0) {
  if (!config_.turbulence) return;
  // Start in the stationary distribution.
  if (config_.turbulence->model == TurbulenceModel::dryden) {
    dryden_.emplace(config_.turbulence->dryden, rng_);
    turbulence_ = dryden_in_N(dryden_->uvw_mps(), u_axis_NE_);
    return;
  }
  for (int i = 0; i < 3; ++i) turbulence_[i] = config_.turbulence->sigma_mps * rng_.normal();
}

Eigen::Vector3d WindModel::with_gusts(double t_s) const {
  Eigen::Vector3d w = config_.constant_N_mps + turbulence_;
  for (const Gust& gust : config_.gusts) {
    const double s = t_s - gust.start_s;
    if (s < 0.0 || s > gust.duration_s) continue;
    w +=
        0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * s / gust.duration_s)) * gust.amplitude_N_mps;
  }
  return w;
}

void WindModel::advance(double dt_s, const Eigen::Vector3d& air_velocity_N_mps) {
  if (dryden_) {
    const Eigen::Vector2d horizontal = air_velocity_N_mps.head<2>();
    const double speed_mps = horizontal.norm();
    if (speed_mps >= config_.turbulence->dryden.min_airspeed_mps) {
      u_axis_NE_ = horizontal / speed_mps;
    }
  }
  advance(dt_s, air_velocity_N_mps.norm());
}

void WindModel::advance(double dt_s, double airspeed_mps) {
  if (!config_.turbulence) return;
  if (dryden_) {
    dryden_->advance(dt_s, airspeed_mps, rng_);
    turbulence_ = dryden_in_N(dryden_->uvw_mps(), u_axis_NE_);
    return;
  }
  const Turbulence& t = *config_.turbulence;
  const double a = std::exp(-dt_s * t.reference_speed_mps / t.length_scale_m);
  const double b = t.sigma_mps * std::sqrt(1.0 - a * a);
  for (int i = 0; i < 3; ++i) turbulence_[i] = a * turbulence_[i] + b * rng_.normal();
}

}  // namespace qpath::sim
