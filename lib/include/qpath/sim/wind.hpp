#pragma once
// Wind for the simulation: constant wind, discrete (1 - cos) gusts and seeded turbulence, advanced
// exactly once per plant step from a local, seeded generator. Two turbulence models:
// - gauss_markov (the default): each NED axis is an independent first-order Gauss-Markov
//   (Ornstein-Uhlenbeck) process with standard deviation sigma and a fixed correlation time
//   L / V_ref; it ignores the airspeed. Its spectrum has the shape of Dryden's longitudinal one
//   only, and the same on all three axes.
// - dryden: MIL-F-8785C / MIL-HDBK-1797 Dryden turbulence (qpath/sim/dryden.hpp), a frozen field
//   crossed at the vehicle's airspeed, with the standard's scale lengths and intensities.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "qpath/sim/dryden.hpp"

namespace qpath::sim {

//! The strongest wind the simulator takes, steady or a gust's peak [m/s]: stronger than any
//! measured on earth (about 135 m/s); beyond it the numbers overflow.
inline constexpr double kMaxWindMps = 150.0;
//! A gust's longest duration [s] and its start's largest distance from t = 0 [s].
inline constexpr double kMaxGustDurationS = 1e6, kMaxGustStartS = 1e8;
//! Gauss-Markov turbulence's largest sigma [m/s] and length scale [m].
inline constexpr double kMaxTurbulenceSigmaMps = kMaxWindMps / 3.0, kMaxTurbulenceLengthM = 1e5;

//! A discrete gust: w(t) = A (1 - cos(2 pi (t - t0) / d)) / 2 for t0 <= t <= t0 + d.
struct Gust {
  double start_s = 0.0;                                       //!< t0 [s]
  double duration_s = 2.0;                                    //!< d, > 0 [s]
  Eigen::Vector3d amplitude_N_mps = Eigen::Vector3d::Zero();  //!< peak air velocity A, in N [m/s]
};

//! Which turbulence model flies.
enum class TurbulenceModel {
  gauss_markov,  //!< first-order Gauss-Markov per NED axis (sigma_mps, length_scale_m, V_ref)
  dryden,        //!< MIL-F-8785C / MIL-HDBK-1797 Dryden forming filters (dryden)
};

//! Turbulence parameters: the model, its parameters and the seed. The Gauss-Markov ones are
//! unused by the Dryden model and the other way round.
struct Turbulence {
  TurbulenceModel model = TurbulenceModel::gauss_markov;  //!< the model
  double sigma_mps = 1.0;             //!< Gauss-Markov: standard deviation per axis [m/s]
  double length_scale_m = 50.0;       //!< Gauss-Markov: length L of the correlation time [m]
  double reference_speed_mps = 10.0;  //!< Gauss-Markov: correlation time L / V_ref [m/s]
  DrydenTurbulence dryden;            //!< Dryden: severity or W20, altitude, V_min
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

//! The wind of a WindConfig in time. Dryden turbulence axes: u along the horizontal direction of
//! the air-relative velocity (v - w), v horizontal to its right, w down; they are rotated into N
//! about the down axis. Only advance(dt, air velocity) sets that direction, and only when the
//! horizontal air-relative speed is at least V_min; otherwise the last direction is held, north
//! (u north, v east) from the start.
class WindModel {
 public:
  //! The wind of config, its turbulence (if any) drawn from its stationary distribution.
  explicit WindModel(const WindConfig& config);
  //! Air velocity in N at time t: steady + gusts(t) + current turbulence [m/s].
  Eigen::Vector3d at(double t_s) const {
    // Inline where there are no gusts: the simulator asks five times a plant step.
    return config_.gusts.empty() ? Eigen::Vector3d(config_.constant_N_mps + turbulence_)
                                 : with_gusts(t_s);
  }
  //! Advances the turbulence by dt (exact discretization of either model); airspeed_mps is the
  //! vehicle's speed through the air over the step [m/s] (Dryden only; direction held).
  void advance(double dt_s, double airspeed_mps);
  //! The same with the air-relative velocity v - w in N [m/s]: its norm is the airspeed and its
  //! horizontal direction the Dryden u axis.
  void advance(double dt_s, const Eigen::Vector3d& air_velocity_N_mps);

 private:
  Eigen::Vector3d with_gusts(double t_s) const;  // at(t) where there are gusts
  WindConfig config_;
  RandomGenerator rng_;
  Eigen::Vector3d turbulence_ = Eigen::Vector3d::Zero();  // in N
  std::optional<DrydenFilter> dryden_;
  Eigen::Vector2d u_axis_NE_ = Eigen::Vector2d::UnitX();  // Dryden u, horizontal unit vector
};

}  // namespace qpath::sim
