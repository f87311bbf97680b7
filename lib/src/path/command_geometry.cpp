#include "qpath/path/command_geometry.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include <fmt/format.h>
#include <Eigen/Dense>

namespace qpath {

namespace {

using Eigen::Quaterniond;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kDegToRad = std::numbers::pi / 180.0;
// An axis closer than this (as the sine of the angle) to the direction of flight is "parallel".
constexpr double kParallelSine = 1e-6;
// Geometry residuals below this are exact to double precision [rad].
constexpr double kExact = 1e-14;
// The largest residual a Newton solve may leave [rad].
constexpr double kAccepted = 1e-10;
// A transient out of a command's plane smaller than this cannot tilt it measurably [rad].
constexpr double kCoplanar = 1e-15;
// Lengths of 1/omega_n after which a helix's filter has settled (e^-45 * 46 < 1e-17).
constexpr double kSettleLengths = 45.0;

double degrees(double rad) {
  return rad / kDegToRad;
}

// Two unit vectors that complete the unit vector v to an orthonormal basis.
std::pair<Vector3d, Vector3d> perpendicular_basis(const Vector3d& v) {
  const Vector3d a = v.unitOrthogonal();
  return {a, v.cross(a)};
}

// Newton's method on a residual of N components in N unknowns, with step halving. The Jacobian
// is a forward difference at the start (steps of 1e-7 * scale), or *jacobian if given, and
// Broyden's rank-one secant update after each step, so that a step costs one residual instead
// of N + 1; where a step with a guessed or updated Jacobian does not lower the residual, the
// Jacobian is differenced again. A step longer than `longest` in an unknown is shortened to it
// (direction kept). Returns the solution; *norm is |residual|, and *jacobian (if given) the last
// Jacobian.
// No bound on a Newton step in an unknown; the bound on one whose trials are lengths of path to
// integrate, in its scale (a turn's area, a helix's length).
constexpr double kNone = std::numeric_limits<double>::infinity();
constexpr double kLongestStep = 64.0;

template <int N, class Residual>
Eigen::Matrix<double, N, 1> solve_newton(const Residual& residual, Eigen::Matrix<double, N, 1> x,
                                         const Eigen::Matrix<double, N, 1>& scale,
                                         const Eigen::Matrix<double, N, 1>& longest, double* norm,
                                         Eigen::Matrix<double, N, N>* guess = nullptr) {
  using Vector = Eigen::Matrix<double, N, 1>;
  Vector r = residual(x);
  Eigen::Matrix<double, N, N> jacobian = guess ? *guess : Eigen::Matrix<double, N, N>::Zero();
  bool differenced = false;
  const auto difference = [&] {
    for (int j = 0; j < N; ++j) {
      Vector probe = x;
      const double h = 1e-7 * scale[j];
      probe[j] += h;
      jacobian.col(j) = (residual(probe) - r) / h;
    }
    differenced = true;
  };
  if (!guess && r.norm() > kExact) difference();
  for (int iteration = 0; iteration < 20 && r.norm() > kExact; ++iteration) {
    Vector dx = jacobian.fullPivLu().solve(-r);
    const double reach = (dx.cwiseAbs().array() / longest.array()).maxCoeff();
    if (reach > 1.0) dx /= reach;
    double t = 1.0;
    Vector next = x + dx, r_next = residual(next);
    for (int k = 0; k < 8 && !(r_next.norm() < r.norm()); ++k) {
      t *= 0.5;
      next = x + t * dx;
      r_next = residual(next);
    }
    if (!(r_next.norm() < r.norm())) {
      if (differenced) break;
      difference();  // the secant Jacobian led astray: a true one, and the step again
      continue;
    }
    const Vector step = next - x;
    jacobian += ((r_next - r) - jacobian * step) * step.transpose() / step.squaredNorm();
    differenced = false;
    x = next;
    r = r_next;
  }
  *norm = r.norm();
  if (guess) *guess = jacobian;
  return x;
}

[[noreturn]] void parallel_axis_error(const Command& command, double l_m) {
  throw InputError(command.where,
                   fmt::format("{} axis is parallel to the direction of flight at l = {:.3f} m; "
                               "expected an axis with a part perpendicular to the direction",
                               command_name(command.kind), l_m));
}

// Unit curvature direction (k1 + i k2) that turns T right-handed about the part of axis_F
// perpendicular to T = x_F: (0, -k2, k1) is parallel to (0, n_y, n_z) (paper, section 4).
Complex curvature_direction(const Vector3d& axis_F, const Command& command, double l_m) {
  const double perpendicular = std::hypot(axis_F.y(), axis_F.z());
  if (perpendicular < kParallelSine * axis_F.norm()) parallel_axis_error(command, l_m);
  return Complex(axis_F.z(), -axis_F.y()) / perpendicular;
}

// The first length_m metres of segments (front) or the rest after them (back), splitting the
// segment that straddles the cut.
std::vector<Segment> split_segments(const std::vector<Segment>& segments, double length_m,
                                    bool front) {
  std::vector<Segment> out;
  double l = 0.0;
  for (const Segment& segment : segments) {
    const double cut = std::clamp(length_m - l, 0.0, segment.length_m);
    l += segment.length_m;
    if (front && cut > 0.0) out.push_back({segment.kd, cut});
    if (!front && cut < segment.length_m) {
      DesiredCurvature later = segment.kd;
      later.offset += later.slope * cut;
      out.push_back({later, segment.length_m - cut});
    }
  }
  return out;
}

// Which clothoid ramps (CommandSettings::ramp_m) a turn has into and out of its hold: both,
// but where the path starts settled inside it (no ramp in: its first sample is on the hold)
// and the path also ends with it (no ramp out: it holds to the end, a settled circle).
struct TurnRamps {
  bool in = true, out = true;
  // The ramps' share of the turn's length, in ramp lengths (each ramp turns half its hold's rate).
  double count() const { return (in ? 1.0 : 0.0) + (out ? 1.0 : 0.0); }
};

// The ramps of a turn or climb that starts as start says.
TurnRamps ramps_of(const CommandStart& start) {
  const bool settled = start.settled_start != SettledStart::no;
  return {!settled, !(settled && start.ends_path)};
}

// A planar turn whose desired curvature integrates to the signed area along the unit direction
// d: held at kmax, with linear clothoid ramps of ramp_m in and out where it has them (area
// K (hold + ramp) with both: a ramp turns half as much as a hold of its length). The last kick_m
// metres carry a binormal part i c: a small rotation out of the plane at the exit.
std::vector<Segment> planar_segments(double area, Complex d, const CommandSettings& s,
                                     TurnRamps ramps, double kick_m = 0.0, double c = 0.0) {
  const Complex k_hold = s.kmax_1pm * (area < 0.0 ? -d : d);
  const double hold_m = std::max(0.0, std::abs(area) / s.kmax_1pm - 0.5 * ramps.count() * s.ramp_m);
  std::vector<Segment> segments;
  if (s.ramp_m > 0.0 && ramps.in)
    segments.push_back({{0.0, k_hold / s.ramp_m, 0.0, 0.0}, s.ramp_m});
  if (hold_m > 0.0) segments.push_back({{k_hold, 0.0, 0.0, 0.0}, hold_m});
  if (s.ramp_m > 0.0 && ramps.out)
    segments.push_back({{k_hold, -k_hold / s.ramp_m, 0.0, 0.0}, s.ramp_m});
  if (c == 0.0 || kick_m <= 0.0) return segments;
  const double length_m = hold_m + ramps.count() * s.ramp_m;
  std::vector<Segment> kicked = split_segments(segments, length_m - kick_m, true);
  for (Segment exit : split_segments(segments, length_m - kick_m, false)) {
    exit.kd.offset *= Complex(1.0, c);
    exit.kd.slope *= Complex(1.0, c);
    kicked.push_back(exit);
  }
  return kicked;
}

// Rejects a turn whose area does not leave room for its ramps.
void check_ramps(double area, const CommandSettings& s, TurnRamps ramps, const Command& command) {
  const double needed_m = 0.5 * ramps.count() * s.ramp_m;
  if (std::abs(area) / s.kmax_1pm - needed_m >= -1e-9 * s.ramp_m) return;
  throw InputError(command.where,
                   fmt::format("{} of {:.6g} deg is too short for clothoid ramps of {} m at "
                               "curvature {} 1/m; expected ramp_m <= {:.6g}",
                               command_name(command.kind), degrees(std::abs(area)), s.ramp_m,
                               s.kmax_1pm, std::abs(area) / s.kmax_1pm / (0.5 * ramps.count())));
}

// A planar turn by angle_rad about axis_N (its part perpendicular to the reference direction).
// The reference is where the path before it settles; the turn's own settled end must be the
// reference direction turned by the angle. Its desired curvature has the angle as its area
// (closed form, exact while the transients it inherits lie in its plane). A transient out of the
// plane is corrected by Newton on the settled end direction, over the area and a binormal kick on
// the turn's last 2/omega_n metres (the plane's tilt would not do: at 180 deg the end direction
// does not depend on it).
ResolvedCommand resolve_planar(double angle_rad, const Vector3d& axis_N, const CommandSettings& s,
                               const Command& command, const CommandStart& start,
                               const FrameState& reference) {
  const Vector3d T_ref = reference.T();
  Vector3d u = axis_N - axis_N.dot(T_ref) * T_ref;
  if (u.norm() < kParallelSine * axis_N.norm()) parallel_axis_error(command, start.l_m);
  u.normalize();
  const double w = s.omega_n_1pm;
  const FrameState x{start.state.q_NF, hand_over(start.state.filter, start.omega_before_1pm, w)};
  const Complex d = curvature_direction(x.q_NF.conjugate() * u, command, start.l_m);
  // Each command's filtered curvature has the area of its desired curvature (eq 11 is linear and
  // every command's transient decays at its own omega_n), so in the plane the area is the angle.
  double area = angle_rad;
  double kick_m = 0.0, c = 0.0;
  std::optional<ResolveHint> resolved_hint;
  const TurnRamps ramps = ramps_of(start);
  check_ramps(area, s, ramps, command);
  if (out_of_plane(x.filter, w, d) > kCoplanar) {
    const Vector3d target = Eigen::AngleAxisd(angle_rad, u) * T_ref;
    const auto basis = perpendicular_basis(target);
    const Vector3d e1 = basis.first, e2 = basis.second;
    kick_m = std::min(2.0 / w, 0.5 * (std::abs(area) / s.kmax_1pm + s.ramp_m));
    // The turn up to well before its exit is the same for every trial: integrate it once.
    const double prefix_m = std::max(0.0, 0.5 * std::abs(area) / s.kmax_1pm - kick_m);
    const FrameState before_exit = integrate_frame(
        x, split_segments(planar_segments(area, d, s, ramps), prefix_m, true), w, start.step_scale);
    const auto end_of = [&](double a, double kick) {
      const std::vector<Segment> segments = planar_segments(a, d, s, ramps, kick_m, kick);
      const bool same_front =
          (a > 0.0) == (area > 0.0) && std::abs(a) / s.kmax_1pm - kick_m - s.ramp_m >= prefix_m;
      return same_front ? integrate_frame(before_exit, split_segments(segments, prefix_m, false), w,
                                          start.step_scale)
                        : integrate_frame(x, segments, w, start.step_scale);
    };
    // The rotation from the target to the reached direction (unique up to 180 deg).
    const auto residual = [&](const Vector2d& v) {
      const Vector3d T = settle_frame(end_of(v[0], v[1]), w, start.step_scale).T();
      const Vector3d axis = target.cross(T);
      const double sine = axis.norm();
      const Vector3d rotation = sine > 0.0 ? axis * (std::atan2(sine, target.dot(T)) / sine)
                                           : Vector3d(target.dot(T) < 0.0 ? e1 * 3.0 : e1 * 0.0);
      return Vector2d(rotation.dot(e1), rotation.dot(e2));
    };
    double norm = 0.0;
    ResolveHint hint;
    Vector2d first(area, 0.0);
    if (start.hint) {
      first += start.hint->solution;
      hint.jacobian = start.hint->jacobian;
    }
    // (A nearly singular Jacobian can ask for a trial of any area: 48,000 rad near the ramps'
    // ceiling, 925 km of path to integrate. The solutions lie within a dozen areas of the
    // angle; the binormal part can be large.)
    const Vector2d solved = solve_newton<2>(residual, first, Vector2d(std::abs(area) + 1e-3, 1.0),
                                            Vector2d(kLongestStep * (std::abs(area) + 1e-3), kNone),
                                            &norm, start.hint ? &hint.jacobian : nullptr);
    hint.solution = Vector2d(solved[0] - area, solved[1]);
    resolved_hint = hint;
    area = solved[0];
    c = solved[1];
    // (The residual is the angle from the target to the reached direction: below kAccepted the
    // turn reached it, not its opposite.)
    if (!(norm < kAccepted)) {
      throw InputError(
          command.where,
          fmt::format("cannot make the {} at l = {:.3f} m turn by exactly {:.6g} deg "
                      "after the transient of the command before it (off by {:.3g} "
                      "deg); expected a straight before it",
                      command_name(command.kind), start.l_m, degrees(angle_rad), degrees(norm)));
    }
  }
  if (start.settled_start == SettledStart::exact_end) {
    // The steady state at the start carries pending area past the command's end (2 K / w for a
    // held start, -3 K / (ramp w^2) on a ramp): taken off the area, so that the command ends,
    // once settled, at its angle. Its first segment, and so that steady state, stay the same.
    const CurvatureState steady = steady_response(planar_segments(area, d, s, ramps)[0].kd, w, 0.0);
    const Complex pending = pending_area(steady, w);
    const double along = pending.real() * d.real() + pending.imag() * d.imag();
    const double compensated = area - along;
    if (!((compensated > 0.0) == (area > 0.0)) || compensated == 0.0) {
      throw InputError(
          command.where,
          fmt::format("the {} starts settled (start.settled) in its steady turn, which carries "
                      "{:.6g} deg past its end, more than its {:.6g} deg; expected a larger "
                      "angle or a higher omega_n_1pm",
                      command_name(command.kind), degrees(std::abs(along)),
                      degrees(std::abs(area))));
    }
    area = compensated;
  }
  check_ramps(area, s, ramps, command);
  ResolvedCommand resolved{planar_segments(area, d, s, ramps, kick_m, c),
                           s.kmax_1pm,
                           w,
                           std::abs(area),
                           std::nullopt,
                           resolved_hint};
  if (start.settled_start != SettledStart::no)
    resolved.settled_state = steady_response(resolved.segments[0].kd, w, 0.0);
  return resolved;
}

// Climb angle of a direction in NED: positive up [rad].
double climb_angle(const Vector3d& T_N) {
  return std::asin(std::clamp(-T_N.z(), -1.0, 1.0));
}

// A climb is a planar turn about the horizontal axis down x T of the reference direction, by the
// change that takes the reference's climb angle to the one asked for.
ResolvedCommand resolve_climb(const Climb& climb, const CommandSettings& s, const Command& command,
                              const CommandStart& start, const FrameState& reference) {
  const Vector3d T_ref = reference.T();
  const Vector3d axis_N(-T_ref.y(), T_ref.x(), 0.0);  // down x T: horizontal, + pitches up
  if (axis_N.norm() < kParallelSine) {
    throw InputError(command.where,
                     fmt::format("climb is undefined while flying vertically (l = {:.3f} m); "
                                 "expected a direction with a horizontal part",
                                 start.l_m));
  }
  const double climb_now = climb_angle(T_ref);
  const double change_rad =
      climb.by_deg ? *climb.by_deg * kDegToRad : *climb.to_deg * kDegToRad - climb_now;
  const double target = climb_now + change_rad;
  if (std::abs(target) >= std::numbers::pi / 2) {
    throw InputError(command.where,
                     fmt::format("climb would reach {:.6g} deg; expected a climb angle strictly "
                                 "between -90 and 90 deg (use a turn about a horizontal axis for "
                                 "a loop)",
                                 degrees(target)));
  }
  // Nothing to do: an empty command that passes the filter frequency on unchanged.
  if (change_rad == 0.0)
    return {{}, s.kmax_1pm, start.omega_before_1pm, 0.0, std::nullopt, std::nullopt};
  return resolve_planar(change_rad, axis_N, s, command, start, reference);
}

// A helix about the fixed axis n, at the angle beta that the reference direction makes with n:
// rotation rate Omega = sin(beta) / a about n, curvature Omega sin(beta), whose phase in the
// parallel-transport frame turns at the torsion tau = Omega cos(beta). The desired curvature is
// the phasor of that curvature divided by the filter's gain at tau, so the settled curvature is
// the helix's. The filter's entry and exit transients would tilt the helix and the direction it
// leaves in, so three small corrections are solved by Newton: the phasor's phase and a binormal
// part i c1 on the first 2/omega_n metres, so that the settled Darboux axis R_NF (tau, -k2, k1)
// / Omega is n; then the length and a binormal part i c2 on the last 2/omega_n metres, so that the
// settled direction after the helix has turned by the angle about n and keeps beta.
ResolvedCommand resolve_helix(const Helix& helix, const CommandSettings& s, const Command& command,
                              const CommandStart& start, const FrameState& reference) {
  const Vector3d n = helix.axis_N.normalized();
  const Vector3d T_ref = reference.T();
  const double sin_beta = n.cross(T_ref).norm();
  if (sin_beta < kParallelSine) parallel_axis_error(command, start.l_m);
  const double cos_beta = n.dot(T_ref);
  const double angle_rad = helix.angle_deg * kDegToRad;
  const double w = s.omega_n_1pm;
  const double rate = std::copysign(sin_beta / helix.cylinder_radius_m, angle_rad);  // Omega
  const double torsion = rate * cos_beta;
  const double curvature = std::abs(rate) * sin_beta;
  FrameState x{start.state.q_NF, hand_over(start.state.filter, start.omega_before_1pm, w)};
  const Complex k0 = std::copysign(curvature, angle_rad) *
                     curvature_direction(x.q_NF.conjugate() * n, command, start.l_m);
  const Complex phasor = k0 / filter_gain(w, torsion);
  const double nominal_length = std::abs(angle_rad / rate);
  // (Its solved length is within a few filter lengths of the nominal: half of it is a bound.)
  if (0.5 * nominal_length > start.max_length_m) {
    throw InputError(
        command.where,
        fmt::format("the helix of {:.6g} deg on its cylinder of {:.6g} m would be {:.4g} m long, "
                    "its direction {:.4g} deg off its axis, more than the {:.4g} m the sample "
                    "limit leaves (pathc --max-samples, --step); expected a direction farther "
                    "from the axis, a smaller angle or a larger step_m",
                    helix.angle_deg, helix.cylinder_radius_m, nominal_length,
                    degrees(std::asin(std::min(1.0, sin_beta))), start.max_length_m));
  }
  const Segment steady_helix{{0.0, 0.0, phasor, torsion}, nominal_length};
  if (start.settled_start == SettledStart::steady) {
    return {{steady_helix}, curvature, w, 0.0, steady_response(steady_helix.kd, w, 0.0),
            std::nullopt};
  }

  const double edge_m = std::min(2.0 / w, nominal_length / 3.0);
  // The helix's desired curvature from from_m to to_m, for the entry phase entry[0] and a
  // binormal part i c.
  const auto piece = [&](const Vector2d& entry, double from_m, double to_m, double c) {
    const Complex p = phasor * std::polar(1.0, entry[0] + torsion * from_m) * Complex(1.0, c);
    return Segment{{0.0, 0.0, p, torsion}, to_m - from_m};
  };
  // All of it, for entry corrections (phase, c1), length and exit correction c2.
  const auto law = [&](const Vector2d& entry, double length_m, double c2) {
    return std::vector<Segment>{piece(entry, 0.0, edge_m, entry[1]),
                                piece(entry, edge_m, length_m - edge_m, 0.0),
                                piece(entry, length_m - edge_m, length_m, c2)};
  };
  const auto basis = perpendicular_basis(n);
  const Vector3d e1 = basis.first, e2 = basis.second;
  // Settled: past the slowest transient, the helix's own or one it inherits.
  double slowest = w;
  for (const Transient& t : x.filter.inherited) slowest = std::min(slowest, t.omega_n_1pm);
  const auto axis_residual = [&](const Vector2d& entry) {
    std::vector<Segment> continued = law(entry, 2.0 * edge_m + kSettleLengths / slowest, 0.0);
    continued.pop_back();
    const FrameState end = integrate_frame(x, continued, w, start.step_scale);
    const Complex k = end.filter.k();
    const Vector3d darboux_F(torsion, -k.imag(), k.real());
    const Vector3d axis = end.q_NF * darboux_F / rate;
    return Vector2d(axis.dot(e1), axis.dot(e2));
  };
  double norm = 0.0;
  // Settled and followed (exact_end), the helix starts in its steady state, already on its
  // axis: no entry corrections, only the exit's.
  const bool settled = start.settled_start == SettledStart::exact_end;
  if (settled) x.filter = FilterState{steady_response(steady_helix.kd, w, 0.0), {}};
  const Vector2d entry = settled
                             ? Vector2d::Zero()
                             : solve_newton<2>(axis_residual, Vector2d::Zero(), Vector2d(1.0, 1.0),
                                               Vector2d(kNone, kNone), &norm);
  if (!(norm < kAccepted)) {
    throw InputError(command.where,
                     fmt::format("cannot settle the helix at l = {:.3f} m on its axis (off by "
                                 "{:.3g} deg); expected a straight before it",
                                 start.l_m, degrees(norm)));
  }
  // The settled direction after the helix: its azimuth about n, counted from the reference's,
  // and its angle to n.
  const Vector3d u1 = (T_ref - cos_beta * n).normalized(), u2 = n.cross(u1);
  // The helix up to a little before its nominal exit, integrated once for all trial lengths.
  const double prefix_m = std::max(edge_m, nominal_length - 2.0 * edge_m);
  const FrameState before_exit =
      integrate_frame(x, {law(entry, 3.0 * edge_m, 0.0)[0], piece(entry, edge_m, prefix_m, 0.0)}, w,
                      start.step_scale);
  const auto exit_residual = [&](const Vector2d& v) {
    if (v[0] < 3.0 * edge_m) return Vector2d(1e3, 1e3);  // too short: worse than any solution
    const FrameState end = v[0] - edge_m >= prefix_m
                               ? integrate_frame(before_exit,
                                                 {piece(entry, prefix_m, v[0] - edge_m, 0.0),
                                                  piece(entry, v[0] - edge_m, v[0], v[1])},
                                                 w, start.step_scale)
                               : integrate_frame(x, law(entry, v[0], v[1]), w, start.step_scale);
    const Vector3d T = settle_frame(end, w, start.step_scale).T();
    const double azimuth = std::atan2(T.dot(u2), T.dot(u1));
    return Vector2d(std::remainder(azimuth - angle_rad, 2.0 * std::numbers::pi) * sin_beta,
                    T.dot(n) - cos_beta);
  };
  const Vector2d exit =
      solve_newton<2>(exit_residual, Vector2d(nominal_length, 0.0), Vector2d(nominal_length, 1.0),
                      Vector2d(kLongestStep * nominal_length, kNone), &norm);
  if (!(norm < kAccepted)) {
    throw InputError(command.where,
                     fmt::format("helix of {:.6g} deg is too short to settle on its cylinder of {} "
                                 "m at omega_n_1pm {}; expected a larger angle or omega_n_1pm",
                                 helix.angle_deg, helix.cylinder_radius_m, w));
  }
  const std::vector<Segment> segments = law(entry, exit[0], exit[1]);
  return {segments,
          curvature,
          w,
          0.0,
          settled ? std::optional(steady_response(segments[0].kd, w, 0.0)) : std::nullopt,
          std::nullopt};
}

// Settings beyond anything flown make the numbers overflow or the path vanish: refused.
void check_settings(const CommandSettings& s, const Command& command) {
  const auto require = [&](bool ok, const char* what, double value, const char* range) {
    if (!ok) {
      throw InputError(command.where, fmt::format("{}: expected {} in {}, got {:g}",
                                                  command_name(command.kind), what, range, value));
    }
  };
  require(s.kmax_1pm >= 1e-6 && s.kmax_1pm <= 1e3, "kmax_1pm", s.kmax_1pm,
          "[1e-6, 1000] 1/m (radius_m 1 mm to 1000 km)");
  require(s.omega_n_1pm >= 1e-4 && s.omega_n_1pm <= 1e3, "omega_n_1pm", s.omega_n_1pm,
          "[1e-4, 1000] 1/m");
  require(s.ramp_m >= 0.0 && s.ramp_m <= 1e6, "ramp_m", s.ramp_m, "[0, 1e6] m");
  if (const auto* helix = std::get_if<Helix>(&command.kind)) {
    require(helix->cylinder_radius_m >= 1e-3 && helix->cylinder_radius_m <= 1e6,
            "cylinder_radius_m", helix->cylinder_radius_m, "[1e-3, 1e6] m");
  }
}

}  // namespace

double ResolvedCommand::length_m() const {
  double length = 0.0;
  for (const Segment& s : segments) length += s.length_m;
  return length;
}

CommandSettings settings_for(const Command& command, const Defaults& defaults) {
  return {command.overrides.kmax_1pm.value_or(defaults.kmax_1pm),
          command.overrides.omega_n_1pm.value_or(defaults.omega_n_1pm),
          command.overrides.ramp_m.value_or(defaults.ramp_m)};
}

ResolvedCommand resolve_command(const Command& command, const Defaults& defaults,
                                const CommandStart& start) {
  if (const auto* straight = std::get_if<Straight>(&command.kind)) {
    // A straight has no curvature of its own to filter; it carries the transient of the
    // command before it at that command's omega_n.
    if (command.overrides.omega_n_1pm) {
      throw InputError(command.where,
                       "a straight has no curvature to filter, so omega_n_1pm would do nothing "
                       "there (the transient it carries keeps the omega_n of the command before "
                       "it); expected omega_n_1pm on turns, climbs and helices only");
    }
    return {
        {{{}, straight->length_m}}, 0.0, start.omega_before_1pm, 0.0, std::nullopt, std::nullopt};
  }
  const CommandSettings s = settings_for(command, defaults);
  check_settings(s, command);
  // Where the path so far points once its transient has died out: what the command turns from.
  const FrameState reference =
      start.settled_start != SettledStart::no
          ? start.state
          : settle_frame(start.state, start.omega_before_1pm, start.step_scale);
  if (const auto* turn = std::get_if<Turn>(&command.kind)) {
    return resolve_planar(turn->angle_deg * kDegToRad, turn->axis_N, s, command, start, reference);
  }
  if (const auto* climb = std::get_if<Climb>(&command.kind)) {
    return resolve_climb(*climb, s, command, start, reference);
  }
  return resolve_helix(std::get<Helix>(command.kind), s, command, start, reference);
}

namespace {

// The bytes of every input of resolve_command (not l_m, which only names places in messages).
class InputKey {
 public:
  void add(double v) { text_.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void add(const std::optional<double>& v) {
    text_ += v ? 'y' : 'n';
    if (v) add(*v);
  }
  void add(const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) add(v[i]);
  }
  void add(Complex c) {
    add(c.real());
    add(c.imag());
  }
  void add(const CurvatureState& x) {
    add(x.k);
    add(x.dk);
  }
  std::string take() { return std::move(text_); }

 private:
  std::string text_;
};

std::string input_key(const Command& command, const Defaults& defaults, const CommandStart& start) {
  InputKey key;
  std::visit(
      [&key](const auto& kind) {
        using Kind = std::decay_t<decltype(kind)>;
        if constexpr (std::is_same_v<Kind, Straight>) {
          key.add(0.0);
          key.add(kind.length_m);
        } else if constexpr (std::is_same_v<Kind, Turn>) {
          key.add(1.0);
          key.add(kind.angle_deg);
          key.add(kind.axis_N);
        } else if constexpr (std::is_same_v<Kind, Climb>) {
          key.add(2.0);
          key.add(kind.by_deg);
          key.add(kind.to_deg);
        } else {
          key.add(3.0);
          key.add(kind.angle_deg);
          key.add(kind.cylinder_radius_m);
          key.add(kind.axis_N);
        }
      },
      command.kind);
  key.add(command.overrides.kmax_1pm);
  key.add(command.overrides.omega_n_1pm);
  key.add(command.overrides.ramp_m);
  key.add(defaults.kmax_1pm);
  key.add(defaults.omega_n_1pm);
  key.add(defaults.ramp_m);
  key.add(start.omega_before_1pm);
  key.add(static_cast<double>(start.settled_start));
  // (A settled turn that ends the path has no ramp out; other commands do not depend on it.)
  key.add(start.settled_start != SettledStart::no && start.ends_path ? 1.0 : 0.0);
  key.add(start.step_scale);
  const Eigen::Quaterniond& q = start.state.q_NF;
  for (const double v : {q.w(), q.x(), q.y(), q.z()}) key.add(v);
  key.add(start.state.filter.active);
  for (const Transient& t : start.state.filter.inherited) {
    key.add(t.x);
    key.add(t.omega_n_1pm);
  }
  return key.take();
}

}  // namespace

ResolvedCommand ResolveCache::resolve(const Command& command, const Defaults& defaults,
                                      const CommandStart& start) {
  std::string key = input_key(command, defaults, start);
  if (const auto found = entries_.find(key); found != entries_.end()) {
    ++hits_;
    return found->second;
  }
  ++misses_;
  ResolvedCommand result = resolve_command(command, defaults, start);
  if (entries_.size() >= capacity_) entries_.clear();
  entries_.emplace(std::move(key), result);
  return result;
}

}  // namespace qpath
