#pragma once
// What flying a path asks of a vehicle (paper eq 5, 8, 12-15; README, "pathcheck"): at each sample,
// the thrust delta_T, the tilt rate sqrt(p^2 + q^2) and the thrust rate d delta_T/dt, from the path
// kinematics (eq 3, 5, 8) and the vehicle model with linear drag (eq 12-15), in still air. Pure
// functions of the path, the vehicle and the motion along the path.
//
// Margins are relative to each limit and >= 0 when the limit holds:
//   thrust_max  1 - delta_T / delta_T_max          thrust_min  delta_T / delta_T_min - 1
//   tilt_rate   1 - |omega_tilt| / body_rate_max   thrust_rate 1 - |d delta_T/dt| / thrust_rate_max
// "Within a margin m" means every margin >= m (m = 0.1: at most 90 % of each upper limit, at
// least 110 % of the minimum thrust).

#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "qpath/path/path.hpp"
#include "qpath/vehicle.hpp"

namespace qpath {

//! The vehicle limits that a path can violate.
enum class Limit { kThrustMax = 0, kThrustMin = 1, kTiltRate = 2, kThrustRate = 3 };
inline constexpr std::size_t kLimitCount = 4;
inline constexpr std::array<Limit, kLimitCount> kAllLimits = {Limit::kThrustMax, Limit::kThrustMin,
                                                              Limit::kTiltRate, Limit::kThrustRate};

//! "thrust_max", "thrust_min", "tilt_rate", "thrust_rate" (also the CSV column suffixes).
std::string limit_name(Limit limit);

//! Margins indexed by Limit.
using Margins = std::array<double, kLimitCount>;

//! The path at one sample as the requirements need it, in N: unit tangent T, curvature vector
//! kappa = k1 N1 + k2 N2 = dT/dl and eta = d kappa/dl = k1' N1 + k2' N2 - |k|^2 T (eq 2, 8).
struct SampleGeometry {
  double l_m = 0.0;                                   //!< arclength [m]
  int command = 0;                                    //!< index of the command [-]
  Eigen::Vector3d T_N = Eigen::Vector3d::UnitX();     //!< [-]
  Eigen::Vector3d kappa_N = Eigen::Vector3d::Zero();  //!< [1/m]
  Eigen::Vector3d eta_N = Eigen::Vector3d::Zero();    //!< [1/m^2]
};

//! The geometry of one sample.
SampleGeometry geometry_of(const PathSample& sample);
//! The geometry of every sample of a path.
std::vector<SampleGeometry> sample_geometry(const Path& path);

//! Motion along the path at one place: l_dot, l_ddot, l_dddot (eq 3, 5, 8).
struct Progression {
  double speed_mps = 0.0;   //!< l_dot [m/s]
  double accel_mps2 = 0.0;  //!< l_ddot [m/s^2]
  double jerk_mps3 = 0.0;   //!< l_dddot [m/s^3]
};

//! What the vehicle must do at one sample.
struct Requirement {
  double l_m = 0.0;              //!< [m]
  int command = 0;               //!< [-]
  double speed_mps = 0.0;        //!< [m/s]
  double accel_mps2 = 0.0;       //!< tangential acceleration l_ddot [m/s^2]
  double delta_T = 0.0;          //!< normalized thrust |t| / |a_z| (eq 12) [-]
  double tilt_rate_radps = 0.0;  //!< |t_hat x t_dot| / |t| = sqrt(p^2 + q^2) (eq 14) [rad/s]
  double thrust_rate_1ps = 0.0;  //!< t_hat . t_dot / |a_z| (eq 14), signed [1/s]
  Margins margins{};             //!< relative margins per Limit, >= 0 where the limit holds
  //! The smallest margin.
  double worst_margin() const;
  //! The limit with the smallest margin.
  Limit worst_limit() const;
};

//! Requirements at one sample (t = a - g + c_d v, t_dot = j + c_d a, eq 12-15).
Requirement requirement_at(const SampleGeometry& g, const Progression& p, const Vehicle& vehicle);

//! The smallest margin of a sample flown at constant speed V: the same number as
//! requirement_at(g, {V, 0, 0}, vehicle).worst_margin(), without the terms of zero acceleration
//! and jerk, for the searches over speed (eq 5, 8, 12-15).
double constant_speed_margin(const SampleGeometry& g, double speed_mps, const Vehicle& vehicle);

//! Relative margins of given requirements (see the top of this file).
Margins margins_of(double delta_T, double tilt_rate_radps, double thrust_rate_1ps,
                   const Vehicle& vehicle);

//! Margins at constant speed V and their derivatives d margin / dV, for solvers (eq 5, 8, 12-15).
struct MarginsAtSpeed {
  Margins value{};     //!< [-]
  Margins d_dspeed{};  //!< [s/m]
};
MarginsAtSpeed margins_at_speed(const SampleGeometry& g, double speed_mps, const Vehicle& vehicle);

//! One place on the path where a limit is closest to (or beyond) its bound.
struct WorstPlace {
  Limit limit = Limit::kThrustMax;
  double l_m = 0.0;     //!< [m]
  int command = 0;      //!< [-]
  double value = 0.0;   //!< the requirement (delta_T, |tilt rate|, |thrust rate|) [-, rad/s, 1/s]
  double bound = 0.0;   //!< the limit it is compared with, same unit
  double margin = 0.0;  //!< relative margin, < required margin where violated [-]
  double speed_mps = 0.0;  //!< speed there [m/s]
};

//! Largest required margin: 99 % of every limit kept in reserve (1 would leave nothing) [-].
inline constexpr double kMaxMargin = 0.99;

//! Options of a check.
struct CheckOptions {
  double margin = 0.0;       //!< required relative margin on every limit, [0, kMaxMargin] [-]
  bool keep_samples = true;  //!< keep every sample's Requirement in the report
};

//! Largest speed any speed input may ask for: faster than anything that flies; beyond it the
//! checks' numbers overflow [m/s].
inline constexpr double kMaxSpeedMps = 1000.0;

//! Throws InputError (its message starting with `what`) unless margin is in [0, kMaxMargin] and
//! speed_mps, where given, in [0, kMaxSpeedMps]: a NaN or negative speed would pass every limit.
void require_check_inputs(const char* what, double margin,
                          std::optional<double> speed_mps = std::nullopt);

//! Result of a check along a whole path.
struct CheckReport {
  bool feasible = true;  //!< every margin >= the required margin everywhere
  double required_margin = 0.0;
  std::vector<Requirement> samples;  //!< per sample (if keep_samples)
  //! Per limit, the sample with the smallest margin on the whole path (unset: no samples).
  std::array<std::optional<WorstPlace>, kLimitCount> worst;
  //! For every command and limit that falls short of the required margin: its worst place,
  //! sorted from the worst margin up.
  std::vector<WorstPlace> violations;
  double worst_margin = INFINITY;  //!< smallest margin of all [-]
};

//! A check one sample after another, for samples that come in chunks (a streamed path,
//! generate_path_streamed): check_progression is this over every sample. Memory: the
//! requirements only if options.keep_samples.
class CheckAccumulator {
 public:
  CheckAccumulator(const Vehicle& vehicle, const CheckOptions& options);
  //! Room for n kept requirements.
  void reserve(std::size_t n) { report_.samples.reserve(n); }
  //! Checks the next sample, flown with the given motion; returns what it requires.
  const Requirement& add(const SampleGeometry& geometry, const Progression& progression);
  //! The report of the samples added (moved out: call it once, at the end).
  CheckReport finish();

 private:
  Vehicle vehicle_;
  CheckOptions options_;
  CheckReport report_;
  std::map<std::pair<int, int>, WorstPlace> short_of_;  // worst violation per (command, limit)
  Requirement last_;
};

//! Checks a path flown at constant speed (l_ddot = l_dddot = 0).
CheckReport check_constant_speed(const Path& path, const Vehicle& vehicle, double speed_mps,
                                 const CheckOptions& options = {});

//! Checks a path flown with the given motion at every sample (progression.size() = samples).
CheckReport check_progression(const Path& path, const Vehicle& vehicle,
                              const std::vector<Progression>& progression,
                              const CheckOptions& options = {});

//! The smallest margin over samples [begin, end) at constant speed, and which limit it is
//! (the sampled check that the solvers are verified against).
struct WorstMargin {
  double margin = INFINITY;
  Limit limit = Limit::kThrustMax;
  std::size_t sample = 0;  //!< index into the geometry
};
WorstMargin worst_margin_at_speed(const std::vector<SampleGeometry>& geometry, std::size_t begin,
                                  std::size_t end, double speed_mps, const Vehicle& vehicle);

//! A human-readable report of a check: verdict, the worst places that fall short (at most
//! max_places, each with arclength, command index, name and script line, limit, value against
//! bound and by how much) and the worst margin per limit. Lines end in '\n'.
std::string format_check_report(const CheckReport& report, const Path& path,
                                std::size_t max_places = 10);

//! Whether the path's samples are further apart than kResolveStepMax_m.
bool sampled_coarser_than_checks(const Path& path);

//! A report's note where the path is sampled coarser than kResolveStepMax_m (what a check of its
//! samples cannot see), or nothing. Lines end in '\n'.
std::string coarse_sampling_note(const Path& path);

//! "command 3 (turn, file:12:5)" (without the location when unknown).
std::string command_label(const Path& path, int command);

//! The value and bound of a limit in a requirement (for messages).
double requirement_value(const Requirement& r, Limit limit);
double limit_bound(const Vehicle& vehicle, Limit limit);

}  // namespace qpath
