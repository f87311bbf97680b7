#include "qpath/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "qpath/sim/ndi_controller.hpp"
#include "qpath/sim/path_projection.hpp"
#include "qpath/sim/plant.hpp"
#include "qpath/sim/rate_loop.hpp"
#include "qpath/source_location.hpp"

namespace qpath::sim {

namespace {

bool is_integer_ratio(double a, double b) {
  const double r = a / b;
  return r >= 1.0 - 1e-9 && std::abs(r - std::round(r)) < 1e-9 * r;
}

void require(bool ok, const std::string& message) {
  if (!ok) throw InputError(message);
}

// The continuous part of the loop, integrated together by RK4.
struct ContinuousState {
  PlantState plant;
  RateLoopState rate;
};

}  // namespace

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
          fmt::format("control rate must divide the plant rate ({} Hz), got {} Hz", c.plant_rate_hz,
                      c.control_rate_hz));
  require(std::isfinite(c.log_rate_hz) && c.log_rate_hz > 0.0 &&
              is_integer_ratio(c.plant_rate_hz, c.log_rate_hz),
          fmt::format("log rate must divide the plant rate ({} Hz), got {} Hz", c.plant_rate_hz,
                      c.log_rate_hz));
  require(c.laps >= 1, fmt::format("laps must be >= 1, got {}", c.laps));
  require(c.laps == 1 || path.closed,
          fmt::format("laps = {} needs a closed path; '{}' is open", c.laps, path.name));
  require(c.reference.omega_v_radps > 0.0, "reference model omega_v must be > 0 rad/s");
  require(c.yaw.gain_1ps >= 0.0 && c.yaw.rate_max_radps > 0.0,
          "yaw gain must be >= 0 and the yaw-rate limit > 0");
  require(c.settle_s >= 0.0, "settle time must be >= 0 s");
  require(!c.duration_s || (std::isfinite(*c.duration_s) && *c.duration_s > 0.0 &&
                            *c.duration_s * c.plant_rate_hz <= 1e11),
          "duration must be > 0 s and at most 1e11 plant steps");
  require(std::isfinite(c.max_duration_s) && c.max_duration_s > 0.0 &&
              c.max_duration_s * c.plant_rate_hz <= 1e11,
          fmt::format("time limit must be > 0 s and at most 1e11 plant steps, got {:.6g} s",
                      c.max_duration_s));
  require(std::isfinite(c.divergence_m) && c.divergence_m > 0.0,
          "divergence distance must be > 0 m");
  require(std::isfinite(c.arrival_tolerance_m) && c.arrival_tolerance_m > 0.0,
          "arrival tolerance must be > 0 m");
  require(c.initial_offset_N.allFinite(), "initial offset must be finite");
  // Stronger than any wind measured on earth (about 135 m/s); beyond, the numbers overflow.
  constexpr double kMaxWindMps = 150.0;
  require(c.wind.constant_N_mps.allFinite() && c.wind.constant_N_mps.norm() <= kMaxWindMps,
          fmt::format("wind must be at most {:g} m/s", kMaxWindMps));
  for (const Gust& g : c.wind.gusts) {
    require(g.duration_s > 0.0 && g.duration_s <= 1e6 && std::isfinite(g.start_s) &&
                std::abs(g.start_s) <= 1e8 && g.amplitude_N_mps.allFinite() &&
                g.amplitude_N_mps.norm() <= kMaxWindMps,
            fmt::format("gusts need a duration in (0, 1e6] s, a start within 1e8 s and an "
                        "amplitude of at most {:g} m/s",
                        kMaxWindMps));
  }
  if (c.wind.turbulence) {
    const Turbulence& t = *c.wind.turbulence;
    require(t.sigma_mps >= 0.0 && t.sigma_mps <= kMaxWindMps / 3.0 && t.length_scale_m > 0.0 &&
                t.length_scale_m <= 1e5 && t.reference_speed_mps > 0.0,
            fmt::format("turbulence needs sigma in [0, {:g}] m/s, length scale in (0, 1e5] m and "
                        "reference speed > 0 m/s",
                        kMaxWindMps / 3.0));
  }
  if (const auto* s = std::get_if<ConstantSpeed>(&c.speed)) {
    require(std::isfinite(s->speed_mps) && s->speed_mps >= 0.0 && s->speed_mps <= 1000.0,
            fmt::format("speed must be within [0, 1000] m/s, got {:.6g} m/s", s->speed_mps));
  }
  require(v.a_z_mps2 < 0.0, "vehicle a_z must be < 0 (thrust along -z_B)");
  require(v.delta_T_min > 0.0 && v.delta_T_max > v.delta_T_min,
          "vehicle thrust limits must satisfy 0 < delta_T_min < delta_T_max");
  require(v.c_d_1ps >= 0.0, "vehicle c_d must be >= 0");
  require(v.motor_time_constant_s > 0.0, "vehicle motor time constant must be > 0 s for pathsim");
  require(v.body_rate_max_radps > 0.0, "vehicle body-rate limit must be > 0");
  require(v.rate_loop_omega_radps > 0.0 && v.rate_loop_zeta > 0.0,
          "vehicle rate-loop frequency and damping must be > 0");
  require(v.poles.omega_radps > 0.0 && v.poles.zeta > 0.0 && v.poles.real_radps > 0.0,
          "vehicle error poles must be > 0");
  require(!c.limit_thrust_rate || v.thrust_rate_max_1ps > 0.0,
          "vehicle thrust-rate limit must be > 0");
}

SimSummary simulate(const Path& path, const Vehicle& vehicle, const SimConfig& config,
                    const SampleSink& sink) {
  check_config(config, vehicle, path);
  const Plant plant(vehicle);
  const RateLoop rate_loop(vehicle, config.yaw.rate_max_radps);
  WindModel wind(config.wind);
  PathProjector projector(path);
  const double length = path.length_m();
  PathReferenceModel reference(config.reference, length * config.laps);

  const Eigen::Vector3d T0 = path.samples.front().T();
  const double heading = std::hypot(T0.x(), T0.y()) > 1e-6 ? std::atan2(T0.y(), T0.x()) : 0.0;
  ContinuousState x{plant.hover(path.samples.front().r_N + config.initial_offset_N, heading), {}};
  NdiController controller(vehicle, x.plant.delta_T, config.limit_thrust_rate);

  const long control_every = std::lround(config.plant_rate_hz / config.control_rate_hz);
  const long log_every = std::lround(config.plant_rate_hz / config.log_rate_hz);
  const double dt = 1.0 / config.plant_rate_hz;
  const double dt_control = static_cast<double>(control_every) * dt;
  const long last_step = config.duration_s
                             ? std::lround(*config.duration_s * config.plant_rate_hz)
                             : std::lround(config.max_duration_s * config.plant_rate_hz);

  // Held between control steps.
  double p_h_previous = 0.0;
  Eigen::Vector3d omega_cmd = Eigen::Vector3d::Zero();
  double thrust_start = x.plant.delta_T, thrust_rate = 0.0, t_control = 0.0;
  SimSample sample;

  SimSummary summary;
  summary.pch = config.pch;
  std::optional<double> t_arrived;
  double sum_cross2 = 0.0, sum_speed = 0.0, min_z_down = 1.0;
  std::size_t n_speed = 0, control_steps = 0, saturated_steps = 0, limited_steps = 0;

  for (long k = 0; k <= last_step; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (!config.duration_s && t_arrived && t >= *t_arrived + config.settle_s) break;
    const Eigen::Vector3d wind_N = wind.at(t);
    const Eigen::Vector3d a_N = plant.acceleration(x.plant, wind_N);

    if (k % control_every == 0) {
      const ReferenceState rs = reference.state();
      const double l = wrap_arclength(path, rs.l_m);
      const SpeedCommand command = commanded_motion(config.speed, t, l);
      const double l_dddot = reference.jerk(command, p_h_previous);  // eq 18, p_h of step k-1
      const TrajectoryPoint ref = path_reference(path, l, rs.l_dot_mps, rs.l_ddot_mps2, l_dddot);
      const NdiOutput out =
          controller.step(ref, {x.plant.r_N, x.plant.v_N, a_N, x.plant.q_NB}, dt_control);
      const Eigen::Vector3d raw(out.p_cmd_radps, out.q_cmd_radps,
                                yaw_rate_command(config.yaw, x.plant.q_NB, ref.T_N));
      omega_cmd = rate_loop.limit(raw);
      const double p_h = config.pch ? hedging_signal(ref.T_N, x.plant.q_NB, out.delta_T_dot_cmd_1ps,
                                                     out.thrust.delta_T_dot_est_1ps,
                                                     vehicle.a_z_mps2)
                                    : 0.0;  // eq 19

      // Clamped as a double: a runaway reference must not overflow the int (UBSan).
      const double lap = path.closed ? std::floor(rs.l_m / length) : 0.0;
      sample.lap =
          std::isfinite(lap)
              ? static_cast<int>(std::clamp(lap, 0.0, static_cast<double>(config.laps - 1)))
              : 0;
      sample.l_m = l;
      sample.l_dot_mps = rs.l_dot_mps;
      sample.l_ddot_mps2 = rs.l_ddot_mps2;
      sample.l_dddot_mps3 = l_dddot;
      sample.p_h_mps3 = p_h_previous;
      sample.speed_cmd_mps = command.speed_mps;
      sample.reference = ref;
      sample.delta_T_dot_cmd_1ps = out.delta_T_dot_cmd_1ps;
      sample.delta_T_dot_est_1ps = out.thrust.delta_T_dot_est_1ps;
      sample.omega_cmd_B = omega_cmd;
      sample.saturated = out.thrust.saturated;

      reference.step(command, p_h_previous, dt_control);
      p_h_previous = p_h;
      thrust_start = out.thrust.delta_T_start;
      thrust_rate = out.thrust.delta_T_dot_est_1ps;
      t_control = t;
      if (!t_arrived) {
        ++control_steps;
        if (out.thrust.saturated) ++saturated_steps;
        if (rate_loop.limited(raw)) ++limited_steps;
        summary.max_reference_speed_mps =
            std::max(summary.max_reference_speed_mps, reference.state().l_dot_mps);
        if (reference.state().arrived) t_arrived = t + dt_control;
      }
    }

    // A flight whose state is no longer a number stops here (before the projection, which would
    // search the whole path for it).
    if (!(x.plant.r_N.allFinite() && x.plant.v_N.allFinite() && x.plant.q_NB.coeffs().allFinite() &&
          x.plant.omega_B.allFinite() && std::isfinite(x.plant.delta_T) && a_N.allFinite() &&
          std::isfinite(sample.l_m + sample.l_dot_mps))) {
      summary.stopped = fmt::format("diverged at t = {:.3f} s: the state is not finite", t);
      break;
    }
    // Errors against the path at this plant step (reference advanced linearly since the control
    // step, for the along-track error).
    const double l_ref = sample.l_m + sample.l_dot_mps * (t - t_control);
    const Projection proj = projector.project(x.plant.r_N, l_ref);
    if (proj.distance_m > config.divergence_m) {
      summary.stopped =
          fmt::format("diverged at t = {:.3f} s: {} off the path (more than {:.6g} m)", t,
                      std::isfinite(proj.distance_m) ? fmt::format("{:.1f} m", proj.distance_m)
                                                     : std::string("too far to measure"),
                      config.divergence_m);
      break;
    }
    summary.final_distance_m = (x.plant.r_N - sample.reference.r_N).norm();
    double along = l_ref - proj.l_m;
    if (path.closed) along -= length * std::round(along / length);
    const double speed = x.plant.v_N.norm();
    summary.max_cross_track_m = std::max(summary.max_cross_track_m, proj.distance_m);
    summary.max_along_track_m = std::max(summary.max_along_track_m, std::abs(along));
    summary.max_speed_mps = std::max(summary.max_speed_mps, speed);
    // z_B . down = 1 - 2 (qx^2 + qy^2); the tilt is its arccos, taken once at the end.
    min_z_down = std::min(min_z_down, 1.0 - 2.0 * (x.plant.q_NB.x() * x.plant.q_NB.x() +
                                                   x.plant.q_NB.y() * x.plant.q_NB.y()));
    sum_cross2 += proj.distance_m * proj.distance_m;
    ++summary.plant_steps;
    if (!t_arrived) {
      sum_speed += speed;
      ++n_speed;
    }

    if (sink && k % log_every == 0) {
      sample.t_s = t;
      sample.r_N = x.plant.r_N;
      sample.v_N = x.plant.v_N;
      sample.a_N = a_N;
      sample.cross_track_m = proj.distance_m;
      sample.along_track_m = along;
      sample.l_closest_m = proj.l_m;
      sample.delta_T_cmd = thrust_start + thrust_rate * (t - t_control);
      sample.delta_T = x.plant.delta_T;
      sample.omega_B = x.plant.omega_B;
      sample.q_NB = x.plant.q_NB;
      sample.rpm = plant.rpm(x.plant.delta_T);
      sample.wind_N = wind_N;
      sink(sample);
    }
    summary.duration_s = t;
    if (k == last_step) break;

    // RK4 over one plant step; controller outputs held, thrust command ramped, gusts evaluated
    // at the stage times, turbulence held.
    const auto f = [&](double tau, const ContinuousState& s) {
      PlantInput u;
      u.omega_dot_B = rate_loop.angular_acceleration(s.rate, omega_cmd, s.plant.omega_B);
      u.delta_T_cmd = thrust_start + thrust_rate * (tau - t_control);
      u.wind_N = wind.at(tau);
      return std::make_pair(plant.derivative(s.plant, u),
                            RateLoop::derivative(omega_cmd, s.plant.omega_B));
    };
    const auto add = [](const ContinuousState& s,
                        const std::pair<PlantDerivative, RateLoopState>& d, double h,
                        bool normalize = false) {
      return ContinuousState{Plant::add(s.plant, d.first, h, normalize),
                             RateLoop::add(s.rate, d.second, h)};
    };
    const auto k1 = f(t, x);
    const auto k2 = f(t + 0.5 * dt, add(x, k1, 0.5 * dt));
    const auto k3 = f(t + 0.5 * dt, add(x, k2, 0.5 * dt));
    const auto k4 = f(t + dt, add(x, k3, dt));
    PlantDerivative d;
    d.r_dot = k1.first.r_dot + 2.0 * (k2.first.r_dot + k3.first.r_dot) + k4.first.r_dot;
    d.v_dot = k1.first.v_dot + 2.0 * (k2.first.v_dot + k3.first.v_dot) + k4.first.v_dot;
    d.q_dot = k1.first.q_dot + 2.0 * (k2.first.q_dot + k3.first.q_dot) + k4.first.q_dot;
    d.omega_dot =
        k1.first.omega_dot + 2.0 * (k2.first.omega_dot + k3.first.omega_dot) + k4.first.omega_dot;
    d.delta_T_dot = k1.first.delta_T_dot + 2.0 * (k2.first.delta_T_dot + k3.first.delta_T_dot) +
                    k4.first.delta_T_dot;
    const RateLoopState dr{k1.second.integral + 2.0 * (k2.second.integral + k3.second.integral) +
                           k4.second.integral};
    x = add(x, {d, dr}, dt / 6.0, true);
    wind.advance(dt);
  }

  summary.max_tilt_deg = std::acos(std::clamp(min_z_down, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  if (summary.stopped.empty() && !config.duration_s && !t_arrived) {
    summary.stopped = fmt::format(
        "stopped at the time limit of {:.6g} s before the end "
        "(pathsim --max-duration)",
        config.max_duration_s);
  }
  // The vehicle, not only the reference, has to be there.
  summary.reached_end = t_arrived.has_value() && summary.stopped.empty() &&
                        summary.final_distance_m <= config.arrival_tolerance_m;
  summary.time_of_flight_s = t_arrived ? *t_arrived : summary.duration_s;
  summary.distance_m = reference.state().l_m;
  summary.rms_cross_track_m =
      summary.plant_steps ? std::sqrt(sum_cross2 / static_cast<double>(summary.plant_steps)) : 0.0;
  summary.mean_speed_mps = n_speed ? sum_speed / static_cast<double>(n_speed) : 0.0;
  summary.saturated_share =
      control_steps ? static_cast<double>(saturated_steps) / static_cast<double>(control_steps)
                    : 0.0;
  summary.rate_limited_share =
      control_steps ? static_cast<double>(limited_steps) / static_cast<double>(control_steps) : 0.0;
  return summary;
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
    {"mean speed", "m/s", [](const SimSummary& s) { return s.mean_speed_mps; }, "{:.3f}"},
    {"max speed", "m/s", [](const SimSummary& s) { return s.max_speed_mps; }, "{:.3f}"},
    {"max reference speed", "m/s", [](const SimSummary& s) { return s.max_reference_speed_mps; },
     "{:.3f}"},
    {"thrust saturated", "%", [](const SimSummary& s) { return 100.0 * s.saturated_share; },
     "{:.1f}"},
    {"body rates limited", "%", [](const SimSummary& s) { return 100.0 * s.rate_limited_share; },
     "{:.1f}"},
    {"max tilt", "deg", [](const SimSummary& s) { return s.max_tilt_deg; }, "{:.1f}"},
};

}  // namespace

std::string format_sim_summary(const SimSummary& s, const std::string& name) {
  std::string out = fmt::format("{}: PCH {}, {}\n", name, s.pch ? "on" : "off",
                                s.reached_end ? "reached the end" : "did NOT reach the end");
  if (!s.stopped.empty()) out += fmt::format("  {}\n", s.stopped);
  for (const Row& row : kRows) {
    out += fmt::format("  {:<20} {:>10} {}\n", row.label,
                       fmt::format(fmt::runtime(row.format), row.get(s)), row.unit);
  }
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
    if (!s->stopped.empty())
      out += fmt::format("  PCH {}: {}\n", s->pch ? "on" : "off", s->stopped);
  }
  return out;
}

}  // namespace qpath::sim
