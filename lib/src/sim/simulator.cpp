#include "qpath/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "qpath/sim/ndi_controller.hpp"
#include "qpath/sim/path_projection.hpp"
#include "qpath/sim/plant.hpp"
#include "qpath/sim/rate_loop.hpp"
#include "qpath/sim/rk4.hpp"
#include "qpath/sim/speed_preview.hpp"
#include "qpath/sim/wind_estimator.hpp"
#include "qpath/source_location.hpp"

namespace qpath::sim {

namespace {

// The largest |pole| dt the plant's RK4 step is asked to take (it is stable up to 2.78).
constexpr double kMaxPoleStep = 2.5;

bool is_integer_ratio(double a, double b) {
  const double r = a / b;
  return r >= 1.0 - 1e-9 && std::abs(r - std::round(r)) < 1e-9 * r;
}

void require(bool ok, const std::string& message) {
  if (!ok) throw InputError(message);
}

}  // namespace

SimConfig paper_loop_config(SimConfig config) {
  config.hedging = HedgingConfig{true, false, false, 1.0};
  config.reference.hedge_bounds = HedgeBounds::none;
  config.wind_estimator = false;
  config.limit_thrust_rate = false;
  return config;
}

void check_config(const SimConfig& c, const Vehicle& v, const Path& path) {
  require(path.samples.size() >= 2 && path.length_m() > 0.0,
          "the path needs at least two samples and a positive length");
  require(std::isfinite(c.plant_rate_hz) && c.plant_rate_hz >= 1.0 && c.plant_rate_hz <= 1e6,
          fmt::format("plant rate must be within [1, 1e6] Hz, got {:.6g} Hz", c.plant_rate_hz));
  require(std::isfinite(c.control_rate_hz) && c.control_rate_hz >= 1e-3 * c.plant_rate_hz,
          fmt::format("control rate must be at least 1/1000 of the plant rate ({:.6g} Hz), got "
                      "{:.6g} Hz",
                      c.plant_rate_hz, c.control_rate_hz));
  require(std::isfinite(c.log_rate_hz) && c.log_rate_hz >= 1e-6 * c.plant_rate_hz,
          fmt::format("log rate must be at least 1e-6 of the plant rate ({:.6g} Hz), got {:.6g} Hz",
                      c.plant_rate_hz, c.log_rate_hz));
  require(std::isfinite(c.control_rate_hz) && c.control_rate_hz > 0.0 &&
              is_integer_ratio(c.plant_rate_hz, c.control_rate_hz),
          fmt::format("control rate must divide the plant rate ({} Hz), got {} Hz (pathsim "
                      "--control-rate, --plant-rate)",
                      c.plant_rate_hz, c.control_rate_hz));
  require(std::isfinite(c.log_rate_hz) && c.log_rate_hz > 0.0 &&
              is_integer_ratio(c.plant_rate_hz, c.log_rate_hz),
          fmt::format("log rate must divide the plant rate ({} Hz), got {} Hz (pathsim --log-rate, "
                      "--plant-rate)",
                      c.plant_rate_hz, c.log_rate_hz));
  require(c.laps >= 1 && c.laps <= kMaxLaps,
          fmt::format("laps must be in [1, {}], got {}", kMaxLaps, c.laps));
  require(c.laps == 1 || path.closed,
          fmt::format("laps = {} needs a closed path; '{}' is open", c.laps, path.name));
  // (A script that says closed but does not close would jump at every lap's seam.)
  if (c.laps > 1 && !ends_meet(path)) {
    const ClosureError e = closure_error(path);
    throw InputError(fmt::format(
        "laps = {} needs a path whose ends meet; '{}' says closed, but its ends are {:.3g} m and "
        "{:.3g} deg apart (a lap would jump there); expected a script that closes (its "
        "straights or free values closing it) or laps = 1",
        c.laps, path.name, e.position_m, e.direction_rad * 180.0 / std::numbers::pi));
  }
  require(c.reference.omega_v_radps > 0.0, "reference model omega_v must be > 0 rad/s");
  // Eq 18 is integrated by one RK4 step a control step: at omega_v dt = 2 it overshot the
  // command by a third, a little beyond it the reference ran away (1e108 m/s).
  require(c.reference.omega_v_radps <= c.control_rate_hz,
          fmt::format("the reference model's omega_v of {:.6g} rad/s is too fast for the control "
                      "rate: eq 18, stepped at 1 / {:.6g} Hz, needs omega_v <= the control rate "
                      "in 1/s (pathsim --omega-v or --control-rate)",
                      c.reference.omega_v_radps, c.control_rate_hz));
  require(c.yaw.gain_1ps >= 0.0 && c.yaw.rate_max_radps > 0.0,
          "yaw gain must be >= 0 and the yaw-rate limit > 0");
  require(c.settle_s >= 0.0, "settle time must be >= 0 s");
  // (A duration is flown in whole plant steps: below one, nothing would be flown.)
  require(
      !c.duration_s || (std::isfinite(*c.duration_s) && *c.duration_s * c.plant_rate_hz >= 1.0 &&
                        *c.duration_s * c.plant_rate_hz <= 1e11),
      fmt::format("duration must be at least one plant step ({:.6g} s) and at most 1e11 of "
                  "them, got {:.6g} s",
                  1.0 / c.plant_rate_hz, c.duration_s.value_or(0.0)));
  require(std::isfinite(c.max_duration_s) && c.max_duration_s > 0.0 &&
              c.max_duration_s * c.plant_rate_hz <= 1e11,
          fmt::format("time limit must be > 0 s and at most 1e11 plant steps, got {:.6g} s",
                      c.max_duration_s));
  require(std::isfinite(c.divergence_m) && c.divergence_m > 0.0,
          "divergence distance must be > 0 m");
  require(std::isfinite(c.arrival_tolerance_m) && c.arrival_tolerance_m > 0.0,
          "arrival tolerance must be > 0 m");
  require(c.initial_offset_N.allFinite(), "initial offset must be finite");
  require(c.wind.constant_N_mps.allFinite() && c.wind.constant_N_mps.norm() <= kMaxWindMps,
          fmt::format("wind must be at most {:g} m/s, got {:.6g} m/s", kMaxWindMps,
                      c.wind.constant_N_mps.norm()));
  for (const Gust& g : c.wind.gusts) {
    require(g.duration_s > 0.0 && g.duration_s <= kMaxGustDurationS && std::isfinite(g.start_s) &&
                std::abs(g.start_s) <= kMaxGustStartS && g.amplitude_N_mps.allFinite() &&
                g.amplitude_N_mps.norm() <= kMaxWindMps,
            fmt::format("gusts need a duration in (0, {:g}] s, a start within {:g} s and an "
                        "amplitude of at most {:g} m/s",
                        kMaxGustDurationS, kMaxGustStartS, kMaxWindMps));
  }
  if (c.wind.turbulence) {
    const Turbulence& t = *c.wind.turbulence;
    require(t.sigma_mps >= 0.0 && t.sigma_mps <= kMaxTurbulenceSigmaMps && t.length_scale_m > 0.0 &&
                t.length_scale_m <= kMaxTurbulenceLengthM && t.reference_speed_mps > 0.0,
            fmt::format("turbulence needs sigma in [0, {:g}] m/s, length scale in (0, {:g}] m and "
                        "reference speed > 0 m/s",
                        kMaxTurbulenceSigmaMps, kMaxTurbulenceLengthM));
  }
  if (const auto* s = std::get_if<ConstantSpeed>(&c.speed)) {
    require(std::isfinite(s->speed_mps) && s->speed_mps >= 0.0 && s->speed_mps <= kMaxSpeedMps,
            fmt::format("speed must be within [0, {:g}] m/s, got {:.6g} m/s", kMaxSpeedMps,
                        s->speed_mps));
  }
  if (const auto* p = std::get_if<SpeedProfile>(&c.speed)) {
    // Eq 18 follows the profile's speed at l; from rest, with no planned acceleration to lead it,
    // that speed stays 0 and the reference never moves (it hovered to the time limit).
    require(p->planned() || p->speed_at(0.0) > 0.0,
            "the speed profile starts at rest and has no planned acceleration, so the reference "
            "would never leave the start; expected a planned profile (pathcheck --profile-out "
            "--jerk-max J) or one that starts moving");
  }
  if (c.speed_limit) {
    const SpeedProfile& p = *c.speed_limit;
    require(!p.l_m.empty() && p.speed_mps.size() == p.l_m.size() &&
                std::all_of(p.speed_mps.begin(), p.speed_mps.end(),
                            [](double s) { return std::isfinite(s) && s >= 0.0; }),
            "the preview's speed limit needs a finite speed >= 0 m/s at each of its points");
  }
  require(v.a_z_mps2 < 0.0, "vehicle a_z must be < 0 (thrust along -z_B)");
  require(v.delta_T_min >= 0.0 && v.delta_T_max > v.delta_T_min,
          fmt::format("vehicle {}: thrust limits must satisfy 0 <= delta_T_min < delta_T_max, got "
                      "{:.6g} and {:.6g}",
                      v.name, v.delta_T_min, v.delta_T_max));
  require(v.c_d_1ps >= 0.0, "vehicle c_d must be >= 0");
  require(v.motor_time_constant_s > 0.0, "vehicle motor time constant must be > 0 s for pathsim");
  require(v.body_rate_max_radps > 0.0, "vehicle body-rate limit must be > 0");
  require(v.rate_loop_omega_radps > 0.0 && v.rate_loop_zeta > 0.0,
          "vehicle rate-loop frequency and damping must be > 0");
  require(v.poles.omega_radps > 0.0 && v.poles.zeta > 0.0 && v.poles.real_radps > 0.0,
          "vehicle error poles must be > 0");
  // RK4 is stable up to |lambda| dt = 2.78 on the negative real axis: the rate loop's, the
  // motor lag's and the drag's fastest poles must be resolved by the plant step, or the flight
  // blows up.
  const double zeta = v.rate_loop_zeta;
  const double rate_pole_radps =
      v.rate_loop_omega_radps * (zeta > 1.0 ? zeta + std::sqrt(zeta * zeta - 1.0) : 1.0);
  const double fastest_radps =
      std::max({rate_pole_radps, 1.0 / v.motor_time_constant_s, v.c_d_1ps});
  require(fastest_radps / c.plant_rate_hz <= kMaxPoleStep,
          fmt::format("the vehicle's rate loop, motor lag or drag is too fast for the plant rate: "
                      "its fastest pole {:.6g} rad/s needs a plant rate of at least {:.6g} Hz "
                      "(pathsim --plant-rate; now {:.6g} Hz)",
                      fastest_radps, fastest_radps / kMaxPoleStep, c.plant_rate_hz));
  require(std::isfinite(c.hedging.gain) && c.hedging.gain > 0.0 && c.hedging.gain <= 1000.0,
          fmt::format("hedge gain must be within (0, 1000], got {:.6g}", c.hedging.gain));
  require(!c.limit_thrust_rate || v.thrust_rate_max_1ps > 0.0,
          "vehicle thrust-rate limit must be > 0");
}

namespace {

// The continuous state's time derivative, combined by rk4_step.
struct ContinuousDerivative {
  PlantDerivative plant;
  RateLoopState rate;
};

inline ContinuousDerivative operator+(const ContinuousDerivative& a,
                                      const ContinuousDerivative& b) {
  return {
      {a.plant.r_dot + b.plant.r_dot, a.plant.v_dot + b.plant.v_dot, a.plant.q_dot + b.plant.q_dot,
       a.plant.omega_dot + b.plant.omega_dot, a.plant.delta_T_dot + b.plant.delta_T_dot},
      {a.rate.integral + b.rate.integral}};
}

inline ContinuousDerivative operator*(double c, const ContinuousDerivative& a) {
  return {{c * a.plant.r_dot, c * a.plant.v_dot, c * a.plant.q_dot, c * a.plant.omega_dot,
           c * a.plant.delta_T_dot},
          {c * a.rate.integral}};
}

// The flight's figures: observes every plant step's sample and the control steps until the
// reference arrives.
class FlightStatistics {
 public:
  //! For a path of this length, closed or not [m], and a vehicle of this tilt-rate limit [rad/s].
  FlightStatistics(double length_m, bool closed, double tilt_rate_limit_radps)
      : length_m_(length_m),
        closed_(closed),
        tilt_rate_limit2_(tilt_rate_limit_radps * tilt_rate_limit_radps) {}
  // A control step before the arrival: thrust saturated, rates limited, reference speed after.
  void control_step(bool saturated, bool rate_limited, double reference_speed_mps) {
    ++control_steps_;
    if (saturated) ++saturated_steps_;
    if (rate_limited) ++limited_steps_;
    max_reference_speed_mps_ = std::max(max_reference_speed_mps_, reference_speed_mps);
  }
  // A plant step's sample (its errors against the path filled in).
  void plant_step(const SimSample& s, bool arrived) {
    final_distance_m_ = (s.r_N - s.reference.r_N).norm();
    // (Across a closed path's seam the nearest point's arclength wraps by a lap.)
    if (plant_steps_ > 0) {
      double step = s.l_closest_m - l_closest_m_;
      if (closed_ && std::abs(step) > 0.5 * length_m_) {
        step -= length_m_ * std::round(step / length_m_);
      }
      flown_m_ += step;
    } else {
      flown_m_ = s.l_closest_m;
    }
    l_closest_m_ = s.l_closest_m;
    const double speed = s.v_N.norm();
    final_speed_mps_ = speed;
    max_cross_track_m_ = std::max(max_cross_track_m_, s.cross_track_m);
    max_along_track_m_ = std::max(max_along_track_m_, std::abs(s.along_track_m));
    max_speed_mps_ = std::max(max_speed_mps_, speed);
    // z_B . down; the tilt is its arccos, taken once at the end.
    min_z_down_ = std::min(min_z_down_, body_z_N(s.q_NB).z());
    const double tilt_rate2 = s.omega_B.x() * s.omega_B.x() + s.omega_B.y() * s.omega_B.y();
    max_tilt_rate2_ = std::max(max_tilt_rate2_, tilt_rate2);  // (the root taken once, at the end)
    if (tilt_rate2 > tilt_rate_limit2_ * kOverLimit) ++over_limit_steps_;
    sum_cross2_ += s.cross_track_m * s.cross_track_m;
    ++plant_steps_;
    if (!arrived) {
      sum_speed_ += speed;
      ++n_speed_;
    }
  }
  // The distance off the path at which the flight diverged (that step has no sample).
  void diverged(double distance_m) {
    if (std::isfinite(distance_m)) max_cross_track_m_ = std::max(max_cross_track_m_, distance_m);
  }
  // The summary's figures (the rest of it is the simulator's), for plant steps of dt_s [s].
  void fill(SimSummary& summary, double dt_s) const {
    summary.final_distance_m = final_distance_m_;
    summary.final_speed_mps = final_speed_mps_;
    summary.max_cross_track_m = max_cross_track_m_;
    summary.max_along_track_m = max_along_track_m_;
    summary.max_speed_mps = max_speed_mps_;
    summary.max_reference_speed_mps = max_reference_speed_mps_;
    summary.plant_steps = plant_steps_;
    summary.flown_m = flown_m_;
    summary.max_tilt_deg = std::acos(std::clamp(min_z_down_, -1.0, 1.0)) * 180.0 / std::numbers::pi;
    summary.max_tilt_rate_radps = std::sqrt(max_tilt_rate2_);
    summary.tilt_rate_over_limit_s = static_cast<double>(over_limit_steps_) * dt_s;
    summary.rms_cross_track_m =
        plant_steps_ ? std::sqrt(sum_cross2_ / static_cast<double>(plant_steps_)) : 0.0;
    summary.mean_speed_mps = n_speed_ ? sum_speed_ / static_cast<double>(n_speed_) : 0.0;
    summary.saturated_share = share(saturated_steps_);
    summary.rate_limited_share = share(limited_steps_);
  }

 private:
  double share(std::size_t steps) const {
    return control_steps_ ? static_cast<double>(steps) / static_cast<double>(control_steps_) : 0.0;
  }
  double final_distance_m_ = 0.0, final_speed_mps_ = 0.0;
  double max_cross_track_m_ = 0.0, max_along_track_m_ = 0.0;
  double max_speed_mps_ = 0.0, max_reference_speed_mps_ = 0.0;
  double length_m_ = 0.0;
  bool closed_ = false;
  double l_closest_m_ = 0.0, flown_m_ = 0.0;
  // A tilt rate counts as over the limit beyond its rounding (squared: 1e-9 relative).
  static constexpr double kOverLimit = 1.0 + 2e-9;
  double tilt_rate_limit2_;
  std::size_t over_limit_steps_ = 0;
  double sum_cross2_ = 0.0, sum_speed_ = 0.0, min_z_down_ = 1.0, max_tilt_rate2_ = 0.0;
  std::size_t n_speed_ = 0, plant_steps_ = 0, control_steps_ = 0, saturated_steps_ = 0,
              limited_steps_ = 0;
};

}  // namespace

// The parts of the loop and the flight's state, from the start.
struct Simulator::Loop {
  Loop(const Path& path, const Vehicle& vehicle, const SimConfig& config)
      : plant(vehicle),
        rate_loop(vehicle, config.yaw.rate_max_radps),
        wind(config.wind),
        projector(path),
        reference(config.reference, path.length_m() * config.laps),
        x{plant.hover(path.samples.front().r_N + config.initial_offset_N, start_heading(path)), {}},
        controller(vehicle, x.plant.delta_T, config.limit_thrust_rate),
        wind_estimator(vehicle),
        control_every(std::lround(config.plant_rate_hz / config.control_rate_hz)),
        log_every(std::lround(config.plant_rate_hz / config.log_rate_hz)),
        dt(1.0 / config.plant_rate_hz),
        dt_control(static_cast<double>(control_every) * dt),
        last_step(config.duration_s ? std::lround(*config.duration_s * config.plant_rate_hz)
                                    : std::lround(config.max_duration_s * config.plant_rate_hz)),
        thrust_start(x.plant.delta_T),
        statistics(path.length_m(), path.closed, vehicle.body_rate_max_radps) {}

  static double start_heading(const Path& path) {
    const Eigen::Vector3d T0 = path.samples.front().T();
    return std::hypot(T0.x(), T0.y()) > 1e-6 ? std::atan2(T0.y(), T0.x()) : 0.0;
  }

  // The continuous state: plant and rate loop, integrated together by RK4.
  struct ContinuousState {
    PlantState plant;
    RateLoopState rate;
  };

  const Plant plant;
  const RateLoop rate_loop;
  WindModel wind;
  PathProjector projector;
  PathReferenceModel reference;
  ContinuousState x;
  NdiController controller;
  WindEstimator wind_estimator;
  const long control_every, log_every;
  const double dt, dt_control;
  const long last_step;

  long k = 0;         // the plant step to evaluate next
  bool over = false;  // step() returns false from now on
  // Held between control steps.
  double p_h_previous = 0.0;
  Eigen::Vector3d omega_cmd = Eigen::Vector3d::Zero();
  double thrust_start, thrust_rate = 0.0, t_control = 0.0;
  std::optional<double> t_arrived;
  FlightStatistics statistics;
  std::string stopped;
  double duration_s = 0.0;
};

Simulator::Simulator(const Path& path, const Vehicle& vehicle, const SimConfig& config)
    : path_(path), vehicle_(vehicle), config_(config) {
  check_config(config_, vehicle_, path_);
  reset();
}

Simulator::~Simulator() = default;

void Simulator::reset() {
  loop_ = std::make_unique<Loop>(path_, vehicle_, config_);
  sample_ = SimSample{};
  on_log_step_ = false;
}

bool Simulator::step() {
  Loop& m = *loop_;
  if (m.over) return false;
  const SimConfig& config = config_;
  const Path& path = path_;
  SimSample& sample = sample_;
  const double t = static_cast<double>(m.k) * m.dt;
  if (!config.duration_s && m.t_arrived && t >= *m.t_arrived + config.settle_s) {
    m.over = true;
    return false;
  }
  const Eigen::Vector3d wind_N = m.wind.at(t);
  const Eigen::Vector3d a_N = m.plant.acceleration(m.x.plant, wind_N);
  const double length = path.length_m();

  if (m.k % m.control_every == 0) {
    const ReferenceState rs = m.reference.state();
    // (The end of the last lap is the path's end, not its start, where the modulo puts it.)
    const double l = rs.l_m >= m.reference.end_m() ? length : wrap_arclength(path, rs.l_m);
    SpeedCommand command = commanded_motion(config.speed, t, l);
    if (config.speed_limit) command = capped_command(command, *config.speed_limit, l);
    const Eq18Input eq18 = m.reference.taken(command, m.p_h_previous);  // p_h of step k-1
    const double l_dddot = m.reference.jerk(eq18);                      // eq 18
    const TrajectoryPoint ref = path_reference(path, l, rs.l_dot_mps, rs.l_ddot_mps2, l_dddot);
    const PlantState& x = m.x.plant;
    Measurement measured{x.r_N, x.v_N, a_N, x.q_NB};
    if (config.wind_estimator) {
      const WindEstimate& w =
          m.wind_estimator.step(x.v_N, a_N, x.q_NB, m.controller.motor_delta_T(), m.dt_control);
      measured.wind_N = w.wind_N;
      measured.wind_dot_N = w.wind_dot_N;
    }
    const NdiOutput out = m.controller.step(ref, measured, m.dt_control);
    const Eigen::Vector3d raw(out.p_cmd_radps, out.q_cmd_radps,
                              yaw_rate_command(config.yaw, x.q_NB, ref.T_N));
    m.omega_cmd = m.rate_loop.limit(raw);
    const HedgeInputs hedge{out.p_cmd_radps,
                            out.q_cmd_radps,
                            m.omega_cmd.x(),
                            m.omega_cmd.y(),
                            out.thrust.delta_T_start,
                            out.delta_T_dot_cmd_1ps,
                            out.thrust.delta_T_dot_est_1ps,
                            out.thrust.delta_T_dot_motor_1ps};
    const double p_h =
        config.pch ? pseudo_control_hedge(config.hedging, hedge, ref.T_N, x.q_NB, vehicle_.a_z_mps2)
                   : 0.0;

    // Clamped as a double: a runaway reference must not overflow the int (UBSan).
    const double lap = path.closed ? std::floor(rs.l_m / length) : 0.0;
    sample.lap = std::isfinite(lap)
                     ? static_cast<int>(std::clamp(lap, 0.0, static_cast<double>(config.laps - 1)))
                     : 0;
    sample.l_m = l;
    sample.l_dot_mps = rs.l_dot_mps;
    sample.l_ddot_mps2 = rs.l_ddot_mps2;
    sample.l_dddot_mps3 = l_dddot;
    sample.p_h_mps3 = eq18.p_h_mps3;
    sample.speed_cmd_mps = eq18.command.speed_mps;
    sample.reference = ref;
    sample.delta_T_dot_cmd_1ps = out.delta_T_dot_cmd_1ps;
    sample.delta_T_dot_est_1ps = out.thrust.delta_T_dot_est_1ps;
    sample.omega_cmd_B = m.omega_cmd;
    sample.saturated = out.thrust.saturated;

    m.reference.step(eq18, m.dt_control);
    m.p_h_previous = p_h;
    m.thrust_start = out.thrust.delta_T_start;
    m.thrust_rate = out.thrust.delta_T_dot_est_1ps;
    m.t_control = t;
    if (!m.t_arrived) {
      m.statistics.control_step(out.thrust.saturated, m.rate_loop.limited(raw),
                                m.reference.state().l_dot_mps);
      if (m.reference.state().arrived) m.t_arrived = t + m.dt_control;
    }
  }

  // A flight whose state (or its controller's commands) is no longer a number stops here (before
  // the projection, which would search the whole path for it).
  const PlantState& xp = m.x.plant;
  if (!(xp.r_N.allFinite() && xp.v_N.allFinite() && xp.q_NB.coeffs().allFinite() &&
        xp.omega_B.allFinite() && std::isfinite(xp.delta_T) && a_N.allFinite() &&
        std::isfinite(sample.l_m + sample.l_dot_mps) && m.omega_cmd.allFinite() &&
        std::isfinite(sample.delta_T_dot_cmd_1ps + sample.delta_T_dot_est_1ps))) {
    m.stopped = fmt::format("diverged at t = {:.3f} s: the state is not finite", t);
    m.over = true;
    return false;
  }
  // Errors against the path at this plant step (reference advanced linearly since the control
  // step, for the along-track error).
  const double l_ref = sample.l_m + sample.l_dot_mps * (t - m.t_control);
  const Projection proj = m.projector.project(xp.r_N, l_ref);
  if (proj.distance_m > config.divergence_m) {
    m.statistics.diverged(proj.distance_m);
    m.stopped =
        fmt::format("diverged at t = {:.3f} s: {} off the path (more than {:.6g} m)", t,
                    std::isfinite(proj.distance_m) ? fmt::format("{:.6g} m", proj.distance_m)
                                                   : std::string("too far to measure"),
                    config.divergence_m);
    m.over = true;
    return false;
  }
  double along = l_ref - proj.l_m;
  if (path.closed) along -= length * std::round(along / length);

  sample.t_s = t;
  sample.r_N = xp.r_N;
  sample.v_N = xp.v_N;
  sample.a_N = a_N;
  sample.cross_track_m = proj.distance_m;
  sample.along_track_m = along;
  sample.l_closest_m = proj.l_m;
  sample.delta_T_cmd = m.thrust_start + m.thrust_rate * (t - m.t_control);
  sample.delta_T = xp.delta_T;
  sample.omega_B = xp.omega_B;
  sample.q_NB = xp.q_NB;
  sample.rpm = m.plant.rpm(xp.delta_T);
  sample.wind_N = wind_N;
  sample.wind_estimate_N = m.wind_estimator.estimate().wind_N;
  m.statistics.plant_step(sample, m.t_arrived.has_value());
  on_log_step_ = m.k % m.log_every == 0;
  m.duration_s = t;
  if (m.k == m.last_step) {
    m.over = true;
    return true;
  }

  // RK4 over one plant step; controller outputs held, thrust command ramped, gusts evaluated
  // at the stage times, turbulence held. The stages are inlined (GCC kept them out of line,
  // and every stage's state then went through memory: 9 % of a flight).
  using State = Loop::ContinuousState;
  const auto derivative = [&m](double tau, const State& s, const Eigen::Vector3d& wind,
                               const Eigen::Vector3d& a) __attribute__((always_inline)) {
    PlantInput u;
    u.omega_dot_B = m.rate_loop.angular_acceleration(s.rate, m.omega_cmd, s.plant.omega_B);
    u.delta_T_cmd = m.thrust_start + m.thrust_rate * (tau - m.t_control);
    u.wind_N = wind;
    return ContinuousDerivative{m.plant.derivative(s.plant, u, a),
                                RateLoop::derivative(m.omega_cmd, s.plant.omega_B)};
  };
  const auto f = [&](double tau, const State& s) __attribute__((always_inline)) {
    const Eigen::Vector3d wind = m.wind.at(tau);
    return derivative(tau, s, wind, m.plant.acceleration(s.plant, wind));
  };
  const auto add = [](const State& s, const ContinuousDerivative& d, double h, bool last) {
    return State{Plant::add(s.plant, d.plant, h, last), RateLoop::add(s.rate, d.rate, h)};
  };
  const Eigen::Vector3d air_velocity_N = xp.v_N - wind_N;  // at the step's start (frozen field)
  // The first stage is at the step's start, whose wind and acceleration are known already.
  m.x = rk4_step(m.x, derivative(t, m.x, wind_N, a_N), t, m.dt, f, add);
  m.wind.advance(m.dt, air_velocity_N);
  ++m.k;
  return true;
}

const PlantState& Simulator::state() const {
  return loop_->x.plant;
}

SimSummary Simulator::summary() const {
  const Loop& m = *loop_;
  SimSummary summary;
  summary.pch = config_.pch;
  m.statistics.fill(summary, m.dt);
  summary.tilt_rate_limit_radps = vehicle_.body_rate_max_radps;
  summary.duration_s = m.duration_s;
  summary.stopped = m.stopped;
  if (summary.stopped.empty() && !config_.duration_s && !m.t_arrived && m.over) {
    summary.stopped = fmt::format(
        "stopped at the time limit of {:.6g} s before the end "
        "(pathsim --max-duration)",
        config_.max_duration_s);
  }
  // The vehicle, not only the reference, has to be there, and to have flown there: the end of
  // a closed path is its start, where a vehicle that never left is too.
  const bool flew_there = summary.flown_m >= m.reference.end_m() - config_.arrival_tolerance_m;
  summary.reached_end = m.t_arrived.has_value() && summary.stopped.empty() &&
                        summary.final_distance_m <= config_.arrival_tolerance_m && flew_there;
  summary.time_of_flight_s = m.t_arrived ? *m.t_arrived : summary.duration_s;
  summary.distance_m = m.reference.state().l_m;
  if (!summary.reached_end && summary.stopped.empty() && (m.t_arrived || config_.duration_s)) {
    summary.short_of_end =
        !m.t_arrived ? fmt::format(
                           "flew the set duration of {:.6g} s (--duration); the reference was "
                           "{:.2f} m short of the end",
                           summary.duration_s, m.reference.end_m() - summary.distance_m)
        : !flew_there
            ? fmt::format(
                  "the reference arrived at t = {:.2f} s, but the vehicle flew only {:.2f} m of "
                  "the {:.2f} m along the path (it is {:.3f} m from the end)",
                  *m.t_arrived, summary.flown_m, m.reference.end_m(), summary.final_distance_m)
            : fmt::format(
                  "the reference arrived at t = {:.2f} s, but the vehicle ended {:.3f} m "
                  "from it (more than the {:.6g} m that count as arrived)",
                  *m.t_arrived, summary.final_distance_m, config_.arrival_tolerance_m);
  }
  return summary;
}

SimSummary simulate(const Path& path, const Vehicle& vehicle, const SimConfig& config,
                    const SampleSink& sink) {
  Simulator simulator(path, vehicle, config);
  while (simulator.step()) {
    if (sink && simulator.on_log_step()) sink(simulator.sample());
  }
  return simulator.summary();
}

namespace {

struct Row {
  const char* label;
  const char* unit;
  double (*get)(const SimSummary&);
  const char* format;
};

const Row kRows[] = {
    {"max cross-track", "m", [](const SimSummary& s) { return s.max_cross_track_m; }, "{:.3f}"},
    {"RMS cross-track", "m", [](const SimSummary& s) { return s.rms_cross_track_m; }, "{:.3f}"},
    {"max along-track", "m", [](const SimSummary& s) { return s.max_along_track_m; }, "{:.3f}"},
    {"time of flight", "s", [](const SimSummary& s) { return s.time_of_flight_s; }, "{:.2f}"},
    {"distance", "m", [](const SimSummary& s) { return s.distance_m; }, "{:.2f}"},
    // (where the vehicle is when the flight ends: settle_s after the reference arrived, or at
    // the set duration; "reached the end" asks only that it be within the arrival tolerance)
    {"final distance", "m", [](const SimSummary& s) { return s.final_distance_m; }, "{:.3f}"},
    {"final speed", "m/s", [](const SimSummary& s) { return s.final_speed_mps; }, "{:.3f}"},
    {"mean speed", "m/s", [](const SimSummary& s) { return s.mean_speed_mps; }, "{:.3f}"},
    {"max speed", "m/s", [](const SimSummary& s) { return s.max_speed_mps; }, "{:.3f}"},
    {"max reference speed", "m/s", [](const SimSummary& s) { return s.max_reference_speed_mps; },
     "{:.3f}"},
    {"thrust saturated", "%", [](const SimSummary& s) { return 100.0 * s.saturated_share; },
     "{:.1f}"},
    {"body rates limited", "%", [](const SimSummary& s) { return 100.0 * s.rate_limited_share; },
     "{:.1f}"},
    {"max tilt rate", "rad/s", [](const SimSummary& s) { return s.max_tilt_rate_radps; }, "{:.3f}"},
    {"max tilt", "deg", [](const SimSummary& s) { return s.max_tilt_deg; }, "{:.1f}"},
};

// Where the vehicle's tilt rate passed its limit (the rate loop's transients: the commands are
// limited, pathcheck checks the reference's rates); empty where it did not.
std::string over_limit_note(const SimSummary& s) {
  if (s.tilt_rate_over_limit_s <= 0.0) return {};
  return fmt::format(
      "the tilt rate flown passed the vehicle's limit of {:.3f} rad/s for {:.3f} s, up to {:.3f} "
      "rad/s (the rate loop's overshoot: the commands are limited)",
      s.tilt_rate_limit_radps, s.tilt_rate_over_limit_s, s.max_tilt_rate_radps);
}

}  // namespace

std::string format_sim_summary(const SimSummary& s, const std::string& name) {
  std::string out = fmt::format("{}: PCH {}, {}\n", name, s.pch ? "on" : "off",
                                s.reached_end ? "reached the end" : "did NOT reach the end");
  if (!s.stopped.empty()) out += fmt::format("  {}\n", s.stopped);
  if (!s.short_of_end.empty()) out += fmt::format("  {}\n", s.short_of_end);
  for (const Row& row : kRows) {
    out += fmt::format("  {:<20} {:>10} {}\n", row.label,
                       fmt::format(fmt::runtime(row.format), row.get(s)), row.unit);
  }
  if (const std::string note = over_limit_note(s); !note.empty())
    out += fmt::format("  {}\n", note);
  return out;
}

std::string format_sim_comparison(const SimSummary& on, const SimSummary& off,
                                  const std::string& name) {
  std::string out = fmt::format("{}: {:<20} {:>10} {:>10}\n", name, "", "PCH on", "PCH off");
  for (const Row& row : kRows) {
    out += fmt::format("  {:<20} {:>10} {:>10} {}\n", row.label,
                       fmt::format(fmt::runtime(row.format), row.get(on)),
                       fmt::format(fmt::runtime(row.format), row.get(off)), row.unit);
  }
  out += fmt::format("  {:<20} {:>10} {:>10}\n", "reached the end", on.reached_end ? "yes" : "no",
                     off.reached_end ? "yes" : "no");
  for (const SimSummary* s : {&on, &off}) {
    const std::string note = over_limit_note(*s);
    for (const std::string* why : {&s->stopped, &s->short_of_end, &note}) {
      if (!why->empty()) out += fmt::format("  PCH {}: {}\n", s->pch ? "on" : "off", *why);
    }
  }
  return out;
}

}  // namespace qpath::sim
