#pragma once
// The closed loop of Fig. 2, wired in one place: speed schedule -> path reference model (eq 18,
// hedged by eq 19) -> NDI trajectory controller (eq 13-17) -> rate loop -> plant (eq 12, 15),
// with wind. Fixed steps: the plant (with the rate loop and motor lag) is integrated with RK4 at
// plant_rate_hz; the controller, the reference model and the hedging run every
// plant_rate_hz / control_rate_hz plant steps; the controller's thrust ramp and rate command are
// held in between. Deterministic: the same path, vehicle and config give the same samples, bit
// for bit.
//
// Start: hovering at r(0) (plus initial_offset_N) with body x along the path's initial heading,
// l = l_dot = l_ddot = 0. End: duration_s if set, else settle_s after the reference has reached
// the end of the flight (the end of an open path, or of the last lap of a closed one).

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qpath/path/path.hpp"
#include "qpath/sim/hedging.hpp"
#include "qpath/sim/plant.hpp"
#include "qpath/sim/reference_model.hpp"
#include "qpath/sim/speed_schedule.hpp"
#include "qpath/sim/wind.hpp"
#include "qpath/sim/yaw.hpp"
#include "qpath/vehicle.hpp"

namespace qpath::sim {

//! The most laps a flight may fly (SimConfig::laps; pathsim --laps).
inline constexpr int kMaxLaps = 100000;

//! Simulation-only settings (the vehicle's parameters come from qpath::Vehicle).
struct SimConfig {
  double plant_rate_hz = 1000.0;   //!< RK4 step of plant, rate loop and motor [Hz]
  double control_rate_hz = 500.0;  //!< controller and reference model; divides plant rate [Hz]
  double log_rate_hz = 100.0;      //!< samples passed to the sink; divides plant rate [Hz]
  bool pch = true;                 //!< pseudo control hedging on (what it hedges: hedging)
  HedgingConfig hedging;           //!< the limits PCH hedges, one- or two-sided
  SpeedSchedule speed = ConstantSpeed{5.0};  //!< commanded path speed
  //! The preview: the command never exceeds this profile at the reference's arclength, whose
  //! planned motion it follows where it is the slower (preview_speed_limit); null: no preview.
  //! Shared: the flights of a sweep with the same vehicle and speed share one.
  std::shared_ptr<const SpeedProfile> speed_limit;
  ReferenceModelConfig reference;  //!< eq 18
  YawConfig yaw;                   //!< yaw mode and its gains
  WindConfig wind;                 //!< still air by default
  int laps = 1;                    //!< laps of a closed path, 1 to kMaxLaps (open paths: 1)
  bool limit_thrust_rate = true;   //!< the thrust model also limits |delta_T_dot| (as pathcheck)
  //! The controller estimates the wind (bandwidth: vehicle.wind_estimator_radps) and cancels the
  //! drag with the air velocity; off: the paper's eq 16 with the ground velocity.
  bool wind_estimator = true;
  std::optional<double> duration_s;  //!< fixed duration; unset: until the end + settle_s [s]
  double settle_s = 1.0;             //!< time flown after the reference reached the end [s]
  double max_duration_s = 3600.0;    //!< time limit: the flight stops here in any case [s]
  double divergence_m = 1000.0;      //!< a flight this far off the path has diverged: stop [m]
  //! The vehicle must end within this distance of the reference to have reached the end [m]
  double arrival_tolerance_m = 5.0;
  Eigen::Vector3d initial_offset_N = Eigen::Vector3d::Zero();  //!< start off r(0) by this [m]
};

//! The closed loop as the paper flies it (and qpath did before it hedged every limit): PCH of
//! the thrust alone as eq 19 gives it (gain 1, no bounds); eq 16 with the ground velocity (no
//! wind estimator); the thrust range limited, not its rate. Every other setting from config.
SimConfig paper_loop_config(SimConfig config = {});

//! Throws InputError naming the first setting that is out of range (also for vehicle values the
//! simulation cannot use, e.g. a_z >= 0 or a motor time constant <= 0).
void check_config(const SimConfig& config, const Vehicle& vehicle, const Path& path);

//! Everything logged at one instant (columns: io/csv/sim_log_csv.hpp).
struct SimSample {
  double t_s = 0.0;
  int lap = 0;                //!< lap of the reference, from 0
  double l_m = 0.0;           //!< reference arclength on the path (wrapped) [m]
  double l_dot_mps = 0.0;     //!< [m/s]
  double l_ddot_mps2 = 0.0;   //!< [m/s^2]
  double l_dddot_mps3 = 0.0;  //!< eq 18 [m/s^3]
  //! The hedging signal eq 18 takes in this step: the previous step's eq 19, within the
  //! reference model's bounds (never backwards, never past the command) [m/s^3]
  double p_h_mps3 = 0.0;
  //! l_dot_des eq 18 takes: the schedule's, capped by the preview if any, and while the
  //! reference stops at the end zero and then the glide onto it [m/s]
  double speed_cmd_mps = 0.0;
  TrajectoryPoint reference;                      //!< r, v, a, j of the reference
  Eigen::Vector3d r_N = Eigen::Vector3d::Zero();  //!< [m]
  Eigen::Vector3d v_N = Eigen::Vector3d::Zero();  //!< [m/s]
  Eigen::Vector3d a_N = Eigen::Vector3d::Zero();  //!< [m/s^2]
  //! distance to the nearest path point near the vehicle's progress (PathProjector) [m]
  double cross_track_m = 0.0;
  double along_track_m = 0.0;        //!< l_ref - l_closest (wrapped on closed paths) [m]
  double l_closest_m = 0.0;          //!< arclength of that nearest point [m]
  double delta_T_cmd = 0.0;          //!< the extension's commanded thrust [-]
  double delta_T = 0.0;              //!< thrust after the motor lag [-]
  double delta_T_dot_cmd_1ps = 0.0;  //!< eq 14 [1/s]
  double delta_T_dot_est_1ps = 0.0;  //!< delivered by the thrust model [1/s]
  Eigen::Vector3d omega_cmd_B = Eigen::Vector3d::Zero();  //!< after the limits [rad/s]
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();      //!< [rad/s]
  Eigen::Quaterniond q_NB = Eigen::Quaterniond::Identity();
  double rpm = 0.0;                                           //!< rpm_max sqrt(delta_T) [rpm]
  Eigen::Vector3d wind_N = Eigen::Vector3d::Zero();           //!< [m/s]
  Eigen::Vector3d wind_estimate_N = Eigen::Vector3d::Zero();  //!< the controller's w_hat [m/s]
  bool saturated = false;                                     //!< thrust extension cut the request
};

using SampleSink = std::function<void(const SimSample&)>;

//! Figures of one flight (statistics over every plant step).
struct SimSummary {
  bool pch = true;
  //! The reference reached the end of the flight and the vehicle is within the arrival
  //! tolerance of it when the run ends, having flown the path there itself (its progress along
  //! the path within the tolerance of the reference's), without a stop.
  bool reached_end = false;
  //! Why the flight stopped early: diverged (not finite, too far off the path) or the time
  //! limit; empty otherwise.
  std::string stopped;
  //! Why a flight that was not stopped did not reach the end (a set duration ran out, or the
  //! vehicle ended too far from it); empty otherwise.
  std::string short_of_end;
  double final_distance_m = 0.0;  //!< from the vehicle to the reference at the end [m]
  double final_speed_mps = 0.0;   //!< |v| of the vehicle at the end [m/s]
  double time_of_flight_s = 0.0;  //!< time the reference reached the end (or the run's end)
  double duration_s = 0.0;        //!< simulated time [s]
  double distance_m = 0.0;        //!< progression of the reference [m]
  //! The vehicle's own progress along the path: its nearest point's arclength, followed
  //! across the laps of a closed path [m]
  double flown_m = 0.0;
  double max_cross_track_m = 0.0;
  double rms_cross_track_m = 0.0;
  double max_along_track_m = 0.0;        //!< max |along-track error| [m]
  double mean_speed_mps = 0.0;           //!< mean |v| over the time of flight [m/s]
  double max_speed_mps = 0.0;            //!< max |v| [m/s]
  double max_reference_speed_mps = 0.0;  //!< max l_dot [m/s]
  double saturated_share = 0.0;          //!< share of control steps with the thrust saturated [-]
  double rate_limited_share = 0.0;       //!< share of control steps with the body rates limited [-]
  //! max tilt rate of the vehicle, sqrt(p^2 + q^2) (the rate loop's transients included: the
  //! commands are limited, the rates flown may pass the limit) [rad/s]
  double max_tilt_rate_radps = 0.0;
  double tilt_rate_limit_radps = 0.0;   //!< the vehicle's body_rate_max_radps [rad/s]
  double tilt_rate_over_limit_s = 0.0;  //!< time the tilt rate flown was above that limit [s]
  double max_tilt_deg = 0.0;            //!< max angle between z_B and down [deg]
  std::size_t plant_steps = 0;
};

//! The closed loop one plant step at a time, for programs that drive it themselves (Python,
//! a GUI, a co-simulation): construct (checks the config and hovers at the start), then call
//! step() until it returns false; between steps, sample() is the step just evaluated and
//! summary() the flight so far. The path must outlive the simulator. simulate() is this loop.
class Simulator {
 public:
  //! Checks the config (check_config) and starts the flight (reset()).
  Simulator(const Path& path, const Vehicle& vehicle, const SimConfig& config);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  //! Back to the start: hovering at r(0) (plus the initial offset), the reference at rest, the
  //! wind from its seed, the statistics empty.
  void reset();
  //! Evaluates the current plant step (the controller and reference model when due, the errors
  //! against the path, the statistics) and integrates the plant, rate loop and motor to the
  //! next; false once the flight is over (its end plus settle_s, duration_s, the time limit,
  //! or a divergence), and then nothing more happens.
  bool step();
  //! The step step() evaluated last, with everything the log holds.
  const SimSample& sample() const { return sample_; }
  //! Whether that step is one of the log's (every plant_rate_hz / log_rate_hz steps).
  bool on_log_step() const { return on_log_step_; }
  //! The flight's figures so far (final once step() returned false).
  SimSummary summary() const;
  //! The plant's continuous state at the next step to evaluate (after the last integration).
  const PlantState& state() const;

 private:
  struct Loop;  // the parts and their state, wired in simulator.cpp
  const Path& path_;
  Vehicle vehicle_;
  SimConfig config_;
  std::unique_ptr<Loop> loop_;
  SimSample sample_;
  bool on_log_step_ = false;
};

//! Flies path with vehicle; calls sink (if any) with a sample every 1 / log_rate_hz: a loop over
//! Simulator::step().
SimSummary simulate(const Path& path, const Vehicle& vehicle, const SimConfig& config,
                    const SampleSink& sink = {});

//! The summary as human-readable lines.
std::string format_sim_summary(const SimSummary& summary, const std::string& name);
//! Two summaries side by side (PCH on, PCH off), one figure per line.
std::string format_sim_comparison(const SimSummary& with_pch, const SimSummary& without_pch,
                                  const std::string& name);

}  // namespace qpath::sim
