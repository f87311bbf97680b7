#include "qpath/path_generator.hpp"

#include <cmath>
#include <numbers>

#include <sys/mman.h>

#include <fmt/format.h>

#include "qpath/curvature_filter.hpp"

namespace qpath {

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kDegToRad = std::numbers::pi / 180.0;
// An axis closer than this (as the sine of the angle) to the direction of flight is "parallel".
constexpr double kParallelSine = 1e-6;

// A stretch of path with one desired-curvature law (eq 11 input).
struct Segment {
  DesiredCurvature kd;
  double length_m = 0.0;
};

// What a command becomes once the frame at its start is known.
struct ResolvedCommand {
  std::vector<Segment> segments;
  double kmax_1pm = 0.0;
  double omega_n_1pm = 0.0;
  double length_m() const {
    double length = 0.0;
    for (const Segment& s : segments) length += s.length_m;
    return length;
  }
};

// The settings of one command after applying the script's defaults.
struct Settings {
  double kmax_1pm, omega_n_1pm, ramp_m;
};

Settings settings_for(const Command& command, const Defaults& defaults) {
  return {command.overrides.kmax_1pm.value_or(defaults.kmax_1pm),
          command.overrides.omega_n_1pm.value_or(defaults.omega_n_1pm),
          command.overrides.ramp_m.value_or(defaults.ramp_m)};
}

// Unit curvature direction (k1 + i k2) that turns T right-handed about the part of axis_F
// perpendicular to T = x_F: (0, -k2, k1) is parallel to (0, n_y, n_z) (DESIGN.md).
Complex curvature_direction(const Vector3d& axis_F, const Command& command, double l_m) {
  const double perpendicular = std::hypot(axis_F.y(), axis_F.z());
  if (perpendicular < kParallelSine * axis_F.norm()) {
    throw InputError(command.where,
                     fmt::format("{} axis is parallel to the direction of flight at l = {:.3f} m; "
                                 "expected an axis with a part perpendicular to the direction",
                                 command_name(command.kind), l_m));
  }
  return Complex(axis_F.z(), -axis_F.y()) / perpendicular;
}

// A planar turn by angle_rad (signed) with curvature direction `direction`, held at kmax, with
// linear clothoid ramps of length ramp_m in and out. The held part has length |angle|/K - ramp.
ResolvedCommand planar_turn(double angle_rad, Complex direction, const Settings& settings,
                            const Command& command) {
  ResolvedCommand resolved{{}, settings.kmax_1pm, settings.omega_n_1pm};
  if (angle_rad < 0.0) direction = -direction;
  const Complex k_hold = settings.kmax_1pm * direction;
  const double hold_m = std::abs(angle_rad) / settings.kmax_1pm - settings.ramp_m;
  if (hold_m < -1e-12) {
    throw InputError(command.where,
                     fmt::format("turn of {:.6g} deg is too short for clothoid ramps of {} m at "
                                 "curvature {} 1/m; expected ramp_m <= {:.6g}",
                                 std::abs(angle_rad) / kDegToRad, settings.ramp_m,
                                 settings.kmax_1pm, std::abs(angle_rad) / settings.kmax_1pm));
  }
  if (settings.ramp_m > 0.0) {
    resolved.segments.push_back({{0.0, k_hold / settings.ramp_m, 0.0, 0.0}, settings.ramp_m});
  }
  if (hold_m > 0.0) resolved.segments.push_back({{k_hold, 0.0, 0.0, 0.0}, hold_m});
  if (settings.ramp_m > 0.0) {
    resolved.segments.push_back({{k_hold, -k_hold / settings.ramp_m, 0.0, 0.0}, settings.ramp_m});
  }
  return resolved;
}

// Climb angle of a direction in NED: positive up [rad].
double climb_angle(const Vector3d& T_N) {
  return std::asin(std::clamp(-T_N.z(), -1.0, 1.0));
}

ResolvedCommand resolve_climb(const Climb& climb, const Settings& settings, const Command& command,
                              const Quaterniond& q_NF, double l_m) {
  const Vector3d T_N = q_NF * Vector3d::UnitX();
  const Vector3d axis_N(-T_N.y(), T_N.x(), 0.0);  // down x T: horizontal, + pitches up
  if (axis_N.norm() < kParallelSine) {
    throw InputError(command.where,
                     fmt::format("climb is undefined while flying vertically (l = {:.3f} m); "
                                 "expected a direction with a horizontal part",
                                 l_m));
  }
  const double climb_now = climb_angle(T_N);
  const double change_rad =
      climb.by_deg ? *climb.by_deg * kDegToRad : *climb.to_deg * kDegToRad - climb_now;
  const double target = climb_now + change_rad;
  if (std::abs(target) >= std::numbers::pi / 2) {
    throw InputError(command.where,
                     fmt::format("climb would reach {:.6g} deg; expected a climb angle strictly "
                                 "between -90 and 90 deg (use a turn about a horizontal axis for "
                                 "a loop)",
                                 target / kDegToRad));
  }
  if (change_rad == 0.0) return {{}, settings.kmax_1pm, settings.omega_n_1pm};
  const Complex direction = curvature_direction(q_NF.conjugate() * axis_N, command, l_m);
  return planar_turn(change_rad, direction, settings, command);
}

// A helix about a fixed axis n: the frame turns at rate Omega about n, i.e. at Omega n_perp in
// the parallel-transport frame, whose (k1, k2) then rotates at tau = Omega cos(beta) (beta the
// angle between T and n). The desired curvature is divided by the filter's gain at tau so that the
// settled, filtered curvature is exactly the helix's.
ResolvedCommand resolve_helix(const Helix& helix, const Settings& settings, const Command& command,
                              const Quaterniond& q_NF, double l_m) {
  const Vector3d n_F = q_NF.conjugate() * helix.axis_N.normalized();
  const double sin_beta = std::hypot(n_F.y(), n_F.z());
  curvature_direction(n_F, command, l_m);  // rejects an axis parallel to T
  const double angle_rad = helix.angle_deg * kDegToRad;
  const double omega_about_axis = std::copysign(sin_beta / helix.cylinder_radius_m, angle_rad);
  const double torsion_1pm = omega_about_axis * n_F.x();
  const Complex k0 = omega_about_axis * Complex(n_F.z(), -n_F.y());
  const Complex phasor = k0 / filter_gain(settings.omega_n_1pm, torsion_1pm);
  const double length_m = std::abs(angle_rad / omega_about_axis);
  return {{{{0.0, 0.0, phasor, torsion_1pm}, length_m}}, std::abs(k0), settings.omega_n_1pm};
}

// omega_before is the filter frequency of the command before: a straight keeps it unless it sets
// its own, because the straight carries the exit transient of the turn before it. Switching the
// filter's frequency while a transient is still running would change the area under the
// curvature, and a turn would no longer turn by its angle.
ResolvedCommand resolve(const Command& command, const Defaults& defaults, const Quaterniond& q_NF,
                        double l_m, double omega_before) {
  const Settings settings = settings_for(command, defaults);
  if (const auto* straight = std::get_if<Straight>(&command.kind)) {
    return {{{{}, straight->length_m}}, 0.0, command.overrides.omega_n_1pm.value_or(omega_before)};
  }
  if (const auto* turn = std::get_if<Turn>(&command.kind)) {
    const Complex direction = curvature_direction(q_NF.conjugate() * turn->axis_N, command, l_m);
    return planar_turn(turn->angle_deg * kDegToRad, direction, settings, command);
  }
  if (const auto* climb = std::get_if<Climb>(&command.kind)) {
    return resolve_climb(*climb, settings, command, q_NF, l_m);
  }
  return resolve_helix(std::get<Helix>(command.kind), settings, command, q_NF, l_m);
}

// Initial frame: heading about down, then climb about the new right axis (no roll).
Quaterniond start_frame(const StartPose& start) {
  const Eigen::AngleAxisd heading(start.heading_deg * kDegToRad, Vector3d::UnitZ());
  const Eigen::AngleAxisd climb(start.climb_deg * kDegToRad, Vector3d::UnitY());
  return Quaterniond(heading * climb).normalized();
}

// dq/dl = 1/2 q o (0, omega) (eq 10) for the body-frame rate omega = (0, -k2, k1).
Quaterniond frame_rate(const Quaterniond& q, Complex k) {
  const double wy = -k.imag(), wz = k.real();
  return Quaterniond(0.5 * (-q.y() * wy - q.z() * wz), 0.5 * (q.y() * wz - q.z() * wy),
                     0.5 * (q.w() * wy - q.x() * wz), 0.5 * (q.w() * wz + q.x() * wy));
}

// dr/dl = q o (0,1,0,0) o q* (eq 9), written for a not necessarily unit q as in the paper.
Vector3d tangent(const Quaterniond& q) {
  return {q.w() * q.w() + q.x() * q.x() - q.y() * q.y() - q.z() * q.z(),
          2.0 * (q.x() * q.y() + q.w() * q.z()), 2.0 * (q.x() * q.z() - q.w() * q.y())};
}

Quaterniond plus(const Quaterniond& a, const Quaterniond& b, double scale) {
  return Quaterniond(a.coeffs() + scale * b.coeffs());
}

// The integrator's state while walking along the path.
struct Cursor {
  double l_m = 0.0;
  Vector3d r_N = Vector3d::Zero();
  Vector3d r_rounding = Vector3d::Zero();  // what the compensated sum of r has not added yet
  Quaterniond q_NF = Quaterniond::Identity();
  CurvatureState k;
};

// One RK4 step of eq 9 and 10 over ds, with the exact filtered curvature at the start (k0),
// middle (km) and end (k1) of the step. The quaternion is renormalized afterwards.
void frame_step(Cursor& c, Complex k0, Complex km, Complex k1, double ds) {
  const Quaterniond& q = c.q_NF;
  const Quaterniond dq1 = frame_rate(q, k0);
  const Vector3d dr1 = tangent(q);
  const Quaterniond q2 = plus(q, dq1, 0.5 * ds);
  const Quaterniond dq2 = frame_rate(q2, km);
  const Vector3d dr2 = tangent(q2);
  const Quaterniond q3 = plus(q, dq2, 0.5 * ds);
  const Quaterniond dq3 = frame_rate(q3, km);
  const Vector3d dr3 = tangent(q3);
  const Quaterniond q4 = plus(q, dq3, ds);
  const Quaterniond dq4 = frame_rate(q4, k1);
  const Vector3d dr4 = tangent(q4);
  c.q_NF = Quaterniond(q.coeffs() +
                       ds / 6.0 *
                           (dq1.coeffs() + 2.0 * dq2.coeffs() + 2.0 * dq3.coeffs() + dq4.coeffs()))
               .normalized();
  // Compensated (Kahan) summation keeps the rounding of long paths at the level of one step.
  const Vector3d increment = ds / 6.0 * (dr1 + 2.0 * dr2 + 2.0 * dr3 + dr4) - c.r_rounding;
  const Vector3d sum = c.r_N + increment;
  c.r_rounding = (sum - c.r_N) - increment;
  c.r_N = sum;
}

PathSample make_sample(const Cursor& c, const DesiredCurvature& kd, double s_m, double omega,
                       int command) {
  const Complex ddk = curvature_second_derivative(c.k, kd.at(s_m), omega);
  PathSample sample;
  sample.l_m = c.l_m;
  sample.r_N = c.r_N;
  sample.q_NF = c.q_NF;
  sample.k1 = c.k.k.real();
  sample.k2 = c.k.k.imag();
  sample.dk1 = c.k.dk.real();
  sample.dk2 = c.k.dk.imag();
  sample.ddk1 = ddk.real();
  sample.ddk2 = ddk.imag();
  sample.command = command;
  return sample;
}

// Walks the segments, integrating in steps that end on the sample grid l = i * step or on a
// segment boundary, and records a sample at every grid point.
class Integrator {
 public:
  Integrator(const Cursor& start, double step_m, std::vector<PathSample>& out)
      : cursor_(start), step_(step_m), out_(out) {}

  const Cursor& cursor() const { return cursor_; }
  // Puts the curvature filter in its settled state for a segment about to start.
  void settle_on(const Segment& segment, double omega) {
    cursor_.k = steady_response(segment.kd, omega, 0.0);
  }

  void run(const Segment& segment, double omega, int command) {
    const FilterStep half_step(omega, 0.5 * step_);
    const double l_begin = cursor_.l_m;
    const double l_end = l_begin + segment.length_m;
    double s = 0.0;
    while (true) {
      // A grid point on the boundary belongs to the next segment (or to finish()).
      const bool at_end = cursor_.l_m >= l_end - 1e-9 * step_;
      if (at_end) break;
      const bool on_grid = static_cast<double>(grid_index_) * step_ <= cursor_.l_m + 1e-9 * step_;
      if (on_grid) {
        out_.push_back(make_sample(cursor_, segment.kd, s, omega, command));
        ++grid_index_;
      }
      const double grid_l = static_cast<double>(grid_index_) * step_;
      const double next_l = std::min(grid_l, l_end);
      const double ds = next_l - cursor_.l_m;
      // From one grid point to the next: the precomputed step (up to rounding, ds = step).
      const bool regular = on_grid && next_l == grid_l;
      const FilterStep half = regular ? half_step : FilterStep(omega, 0.5 * ds);
      const CurvatureState middle = half.advance(cursor_.k, segment.kd, s);
      const CurvatureState end = half.advance(middle, segment.kd, s + 0.5 * ds);
      frame_step(cursor_, cursor_.k.k, middle.k, end.k, ds);
      cursor_.k = end;
      cursor_.l_m = next_l;
      s += ds;
    }
    last_ = {segment.kd, s, omega, command};
  }

  // Records the final sample at the very end of the path.
  void finish() {
    if (out_.empty() || out_.back().l_m < cursor_.l_m - 1e-9 * step_) {
      out_.push_back(make_sample(cursor_, last_.kd, last_.s, last_.omega, last_.command));
    }
  }

 private:
  struct Last {
    DesiredCurvature kd;
    double s = 0.0, omega = 1.0;
    int command = 0;
  };
  Cursor cursor_;
  double step_;
  std::vector<PathSample>& out_;
  long long grid_index_ = 0;
  Last last_;
};

// Asks the kernel to back a large, not yet touched buffer with huge pages and to map it at once:
// on virtual machines a page fault per 4 KiB can cost more than generating the samples in it.
void advise_huge_pages(void* data, std::size_t bytes) {
  constexpr std::uintptr_t kHugePage = 2u << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHugePage - 1) & ~(kHugePage - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHugePage - 1);
  if (end <= begin) return;
  ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#ifdef MADV_POPULATE_WRITE
  // Fault the pages in with one call instead of one fault per page (Linux >= 5.14; a no-op
  // failure elsewhere).
  ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
#endif
}

// Arclength that can be known before integrating (straights and turns), for reserving memory.
double known_length_m(const Script& script) {
  double length = 0.0;
  for (const Command& command : script.commands) {
    const Settings settings = settings_for(command, script.defaults);
    if (const auto* straight = std::get_if<Straight>(&command.kind)) length += straight->length_m;
    if (const auto* turn = std::get_if<Turn>(&command.kind)) {
      length += std::abs(turn->angle_deg) * kDegToRad / settings.kmax_1pm + settings.ramp_m;
    }
  }
  return length;
}

}  // namespace

Path generate_path(const Script& script, const GenerateOptions& options) {
  const double step_m = options.step_m.value_or(script.defaults.step_m);
  if (!(step_m > 0.0) || !std::isfinite(step_m)) {
    throw InputError(script.where,
                     fmt::format("step must be a positive length in m, not {}", step_m));
  }
  Path path;
  path.name = script.name;
  path.closed = script.closed;
  path.step_m = step_m;
  const double known_samples = known_length_m(script) / step_m + 2.0;
  if (known_samples <= static_cast<double>(options.max_samples)) {
    path.samples.reserve(static_cast<std::size_t>(known_samples));
    advise_huge_pages(path.samples.data(), path.samples.capacity() * sizeof(PathSample));
  }

  Cursor start;
  start.r_N = script.start.position_m;
  start.q_NF = start_frame(script.start);
  Integrator integrator(start, step_m, path.samples);
  for (std::size_t i = 0; i < script.commands.size(); ++i) {
    const Command& command = script.commands[i];
    const Cursor& at = integrator.cursor();
    const double omega_before =
        path.commands.empty() ? script.defaults.omega_n_1pm : path.commands.back().omega_n_1pm;
    const ResolvedCommand resolved =
        resolve(command, script.defaults, at.q_NF, at.l_m, omega_before);
    const double l_end = at.l_m + resolved.length_m();
    const double samples_needed = l_end / step_m + 2.0;
    if (samples_needed > static_cast<double>(options.max_samples)) {
      throw InputError(command.where,
                       fmt::format("the path would need {:.4g} samples at step {} m, more than "
                                   "the limit of {}; expected a larger step_m or a shorter path",
                                   samples_needed, step_m, options.max_samples));
    }
    path.commands.push_back({command_name(command.kind), at.l_m, l_end, resolved.kmax_1pm,
                             resolved.omega_n_1pm, command.where});
    if (i == 0 && script.start.settled && !resolved.segments.empty()) {
      integrator.settle_on(resolved.segments.front(), resolved.omega_n_1pm);
    }
    for (const Segment& segment : resolved.segments) {
      integrator.run(segment, resolved.omega_n_1pm, static_cast<int>(i));
    }
  }
  integrator.finish();
  return path;
}

}  // namespace qpath
