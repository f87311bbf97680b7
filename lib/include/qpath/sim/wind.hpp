#pragma once
// Wind for the simulation: constant wind, discrete (1 - cos) gusts and seeded turbulence. The
// turbulence is Dryden-like: each axis is a first-order Gauss-Markov process (the low-order form of
// Dryden's longitudinal spectrum) with correlation time L / V_ref and standard deviation sigma,
// advanced exactly once per plant step from a local, seeded generator.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace qpath::sim {

//! A discrete gust: w(t) = A (1 - cos(2 pi (t - t0) / d)) / 2 for t0 <= t <= t0 + d.
struct Gust {
  double start_s = 0.0;                                       //!< t0 [s]
  double duration_s = 2.0;                                    //!< d, > 0 [s]
  Eigen::Vector3d amplitude_N_mps = Eigen::Vector3d::Zero();  //!< peak air velocity A, in N [m/s]
};

//! Turbulence parameters.
struct Turbulence {
  double sigma_mps = 1.0;             //!< standard deviation per axis [m/s]
  double length_scale_m = 50.0;       //!< Dryden length scale L [m]
  double reference_speed_mps = 10.0;  //!< speed that sets the correlation time L / V_ref [m/s]
  std::uint64_t seed = 1;             //!< seed of the local generator
};

//! All wind settings; the default is still air.
struct WindConfig {
  Eigen::Vector3d constant_N_mps = Eigen::Vector3d::Zero();  //!< steady wind in N [m/s]
  std::vector<Gust> gusts;                                   //!< added to the steady wind
  std::optional<Turbulence> turbulence;                      //!< unset: none
};

//! A small deterministic generator (SplitMix64-seeded xoshiro256**) with Box-Muller normals, so
//! that the same seed gives the same numbers on every platform and library.
class RandomGenerator {
 public:
  explicit RandomGenerator(std::uint64_t seed);
  //! Uniform in [0, 1).
  double uniform();
  //! Standard normal.
  double normal();

 private:
  std::uint64_t s_[4];
  std::optional<double> spare_;
};

class WindModel {
 public:
  explicit WindModel(const WindConfig& config);
  //! Air velocity in N at time t: steady + gusts(t) + current turbulence [m/s].
  Eigen::Vector3d at(double t_s) const;
  //! Advances the turbulence by dt (exact discretization of the Gauss-Markov process).
  void advance(double dt_s);

 private:
  WindConfig config_;
  RandomGenerator rng_;
  Eigen::Vector3d turbulence_ = Eigen::Vector3d::Zero();
};

}  // namespace qpath::sim
