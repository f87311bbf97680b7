#include "qpath/feasibility/curvature_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <span>

#include <ceres/ceres.h>
#include <fmt/format.h>

#include "qpath/path/path_generator.hpp"
#include "qpath/path/path_summary.hpp"

namespace qpath {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// Samples per chunk of a streamed trial path (a few hundred KiB: stays in the cache).
constexpr std::size_t kTrialChunk = 2048;
// A kmax fitted to the settled turn sits this much (relative) below its limit.
constexpr double kSettledSlack = 1e-4;
// A command fitted to its settled limit with omega_n at its ceiling keeps more than this
// (absolute, in margin) above its aim only where the settled turn is not where it binds.
constexpr double kSpare = 1e-3;
// The fit aims this much (absolute, in margin) above the required margin.
constexpr double kTargetSlack = 1e-5;
// Rounds of passes and closure at most (see fit_curvature).
constexpr int kFitRounds = 3;
// Margins this close count as equal when the report names where a command binds.
constexpr double kTie = 1e-12;

// Turns and climbs, unless their curvature limit is a free value (the path solver's to choose).
bool is_fitted_kind(const Command& c) {
  const bool free_limit = std::any_of(c.free.begin(), c.free.end(), [](const FreeRange& f) {
    return f.key == "radius_m" || f.key == "kmax_1pm";
  });
  return (std::holds_alternative<Turn>(c.kind) || std::holds_alternative<Climb>(c.kind)) &&
         !free_limit;
}

double kmax_of(const Command& c, const Defaults& d) {
  return c.overrides.kmax_1pm.value_or(d.kmax_1pm);
}
double omega_of(const Command& c, const Defaults& d) {
  return c.overrides.omega_n_1pm.value_or(d.omega_n_1pm);
}

// The largest curvature a turn with clothoid ramps allows: the held part must not be negative
// (a hair inside, so that the same script compiles at any step).
double ramp_ceiling(const Command& c, const Defaults& d, const Path& path, std::size_t index) {
  const double ramp = c.overrides.ramp_m.value_or(d.ramp_m);
  if (ramp <= 0.0) return INFINITY;
  return path.commands[index].turn_rad / ramp * (1.0 - 1e-6);
}

// How far a command's exit transient runs on at the filter frequency omega_n: e^(-w s)(1 + w s)
// < 1e-5 [m].
double exit_transient_m(double omega_n_1pm) {
  return 15.0 / omega_n_1pm;
}

// The fitted command whose exit transient runs into the fitted command `command`: the fitted one
// before it when nothing lies between but straights too short to settle it.
std::optional<std::size_t> transient_into(const Script& script, std::size_t command) {
  for (std::size_t i = command; i-- > 0;) {
    const Command& c = script.commands[i];
    if (is_fitted_kind(c)) return i;
    const auto* straight = std::get_if<Straight>(&c.kind);
    if (!straight || straight->length_m > exit_transient_m(omega_of(c, script.defaults))) break;
  }
  return std::nullopt;
}

// Thrown by a trial window's sink once it has seen what it needs (the generator stops there).
struct WindowSeen {};

// The fitted command that a fitted command's window leaves room for (the one its exit transient
// runs into): held at `share` of the window's trial kmax, within [kmax_min, ceiling], with a
// free omega_n at its floor.
struct Room {
  std::size_t command = 0;  //!< its index in the script
  Command held;             //!< it, as held in the window (omega_n set where free)
  double share = 0.0;
  double kmax_min_1pm = 0.0, ceiling_1pm = 0.0;
  //! Its kmax where the fitted command has kmax_1pm [1/m].
  double kmax_for(double kmax_1pm) const {
    return std::clamp(share * kmax_1pm, kmax_min_1pm, ceiling_1pm);
  }
};

// The path from one fitted command on, regenerated for trial values of its kmax and omega_n: the
// fitted command and the unfitted ones after it, from the current path's checkpoint at the
// fitted command's start (its exact state: the filter with every transient still running, the
// position, the frame and the sample grid), so that its samples are the whole path's.
// With `room`, the window runs on into that command and the unfitted ones after it (its own
// window) while the fitted command's exit transient lasts, so that the fit leaves it room.
class LocalModel {
 public:
  LocalModel(const Script& script, const Path& full, const PathCheckpoints& checkpoints,
             std::size_t fitted, const Vehicle& vehicle, const FitOptions& options,
             const std::optional<Room>& room = std::nullopt)
      : full_(full),
        checkpoints_(checkpoints),
        fitted_(fitted),
        vehicle_(vehicle),
        options_(options),
        local_(script) {
    local_.closed = false;
    local_.commands.resize(fitted + 1);
    append_unfitted_after(script, fitted);
    if (room) {
      room_ = *room;
      room_index_ = static_cast<int>(local_.commands.size());
      local_.commands.push_back(room->held);
      append_unfitted_after(script, room->command);
      // The exit transient runs on at the slowest filter it meets there.
      double slowest_1pm = INFINITY;
      for (std::size_t i = local_.commands.size(); i-- > static_cast<std::size_t>(room_index_);) {
        slowest_1pm = std::min(slowest_1pm, omega_of(local_.commands[i], script.defaults));
      }
      room_cut_m_ = exit_transient_m(slowest_1pm);
    }
  }

  // Smallest margin over the fitted command's and the following unfitted commands' samples (and
  // the next fitted command's given room, up to where the exit transient has settled).
  double worst(double kmax_1pm, double omega_n_1pm) const {
    Command& c = local_.commands[fitted_];
    c.overrides.kmax_1pm = kmax_1pm;
    c.overrides.omega_n_1pm = omega_n_1pm;
    if (room_index_ >= 0) {
      local_.commands[static_cast<std::size_t>(room_index_)].overrides.kmax_1pm =
          room_.kmax_for(kmax_1pm);
    }
    GenerateOptions generate;
    generate.step_m = options_.step_m;
    generate.max_samples = options_.max_samples;
    // Streamed in small chunks: a trial path is only looked at once, sample by sample.
    double worst = INFINITY;
    double room_end_m = INFINITY;  // where the window stops in the room left
    const auto fitted = static_cast<int>(fitted_);
    const auto look_at = [&](std::span<const PathSample> chunk) {
      for (const PathSample& s : chunk) {
        if (s.command < fitted) continue;  // (from the start: the fitted command is the first)
        if (room_index_ >= 0 && s.command >= room_index_) {
          if (!std::isfinite(room_end_m)) room_end_m = s.l_m + room_cut_m_;
          if (s.l_m > room_end_m) throw WindowSeen{};
        }
        const Eigen::Matrix3d R_NF = s.q_NF.toRotationMatrix();  // [T N1 N2], eq 1
        SampleGeometry g;
        g.T_N = R_NF.col(0);
        g.kappa_N = s.k1 * R_NF.col(1) + s.k2 * R_NF.col(2);
        g.eta_N = s.dk1 * R_NF.col(1) + s.dk2 * R_NF.col(2) - (s.k1 * s.k1 + s.k2 * s.k2) * g.T_N;
        worst = std::min(worst, constant_speed_margin(g, options_.speed_mps, vehicle_));
      }
    };
    try {
      generate_path_streamed_from(local_, generate, full_, checkpoints_, fitted_, look_at,
                                  kTrialChunk);
    } catch (const WindowSeen&) {
      // (the rest is the room's own window's)
    } catch (const InputError&) {
      return -1.0;  // geometry that cannot be built counts as infeasible
    }
    return worst;
  }

 private:
  // Appends the unfitted commands after script's command `after` (up to the next fitted one),
  // straights cut to the exit transient: after a fitted command only its exit transient matters.
  void append_unfitted_after(const Script& script, std::size_t after) {
    for (std::size_t i = after + 1;
         i < script.commands.size() && !is_fitted_kind(script.commands[i]); ++i) {
      local_.commands.push_back(script.commands[i]);
      if (auto* straight = std::get_if<Straight>(&local_.commands.back().kind)) {
        straight->length_m = std::min(
            straight->length_m, exit_transient_m(omega_of(script.commands[i], script.defaults)));
      }
    }
  }

  const Path& full_;
  const PathCheckpoints& checkpoints_;
  std::size_t fitted_;
  const Vehicle& vehicle_;
  const FitOptions& options_;
  mutable Script local_;
  Room room_;
  int room_index_ = -1;      // the room's command in local_ (-1: no room)
  double room_cut_m_ = 0.0;  // how far into the room the window looks [m]
};

// The directions a planar turn or climb sweeps from T0, and which way it curves: T(phi) = T0
// rotated by phi in [0, angle] about the unit normal n of the turn plane; kappa = K n x T.
struct Sweep {
  Eigen::Vector3d T0 = Eigen::Vector3d::UnitX();
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double angle_rad = 0.0;
};

std::optional<Sweep> sweep_of(const Command& c, const Eigen::Vector3d& T0) {
  Sweep s;
  s.T0 = T0.normalized();
  Eigen::Vector3d axis;
  if (const auto* t = std::get_if<Turn>(&c.kind)) {
    axis = t->axis_N;
    s.angle_rad = t->angle_deg / kRadToDeg;
  } else if (const auto* climb = std::get_if<Climb>(&c.kind)) {
    axis = Eigen::Vector3d(-T0.y(), T0.x(), 0.0);  // down x T: + pitches up
    const double now = std::asin(std::clamp(-T0.z(), -1.0, 1.0));
    s.angle_rad = climb->by_deg ? *climb->by_deg / kRadToDeg : *climb->to_deg / kRadToDeg - now;
  } else {
    return std::nullopt;
  }
  Eigen::Vector3d n = axis - axis.dot(s.T0) * s.T0;
  if (n.norm() < 1e-9) return std::nullopt;
  s.n = n.normalized();
  if (s.angle_rad < 0.0) s.n = -s.n, s.angle_rad = -s.angle_rad;
  return s;
}

// Smallest margin of the settled turn (constant curvature K, eta = -K^2 T) over its directions.
double steady_margin(const Sweep& s, double K, double speed, const Vehicle& vehicle) {
  constexpr int kDirections = 180;
  double worst = INFINITY;
  const Eigen::Vector3d m = s.n.cross(s.T0);
  for (int i = 0; i <= kDirections; ++i) {
    const double phi = s.angle_rad * i / kDirections;
    SampleGeometry g;
    g.T_N = std::cos(phi) * s.T0 + std::sin(phi) * m;
    g.kappa_N = K * s.n.cross(g.T_N);
    g.eta_N = -K * K * g.T_N;
    worst = std::min(worst, constant_speed_margin(g, speed, vehicle));
  }
  return worst;
}

// A margin function that remembers its last values: Ceres asks for the same point more than
// once (the cost at a step, then the Jacobian there), and each value costs a path.
class RememberedMargin {
 public:
  explicit RememberedMargin(const std::function<double(double)>& margin) : margin_(margin) {}
  double operator()(double x) const {
    for (const auto& [at, value] : recent_) {
      if (at == x) return value;
    }
    const double value = margin_(x);
    recent_[next_] = {x, value};
    next_ = (next_ + 1) % recent_.size();
    return value;
  }

 private:
  const std::function<double(double)>& margin_;
  mutable std::array<std::pair<double, double>, 4> recent_{
      {{NAN, 0.0}, {NAN, 0.0}, {NAN, 0.0}, {NAN, 0.0}}};  // NaN equals nothing
  mutable std::size_t next_ = 0;
};

// A bracket [a, b] of the root with its residuals: fa = margin(a) - required >= 0 > fb.
struct Bracket {
  double a, fa, b, fb;
  // Narrowed by a residual f at x inside it.
  void narrow(double x, double f) {
    if (!(a < x && x < b)) return;
    if (f >= 0.0) {
      a = x, fa = f;
    } else {
      b = x, fb = f;
    }
  }
};

// The root of residual in the bracket to 1e-12 (relative), its feasible end: the Illinois
// method: regula falsi that halves the residual at an end the last two steps left in place. It
// keeps the bracket as bisection does, and once both ends lie on the limit that crosses (the margin
// is piecewise smooth) it converges superlinearly: on the race track at a 10 % margin from a
// settled thrust's plateau in about 10 margins, where bisection took 35.
double illinois_root(const std::function<double(double)>& residual, Bracket r) {
  double fa = r.fa, fb = r.fb;  // the values the next point is drawn from
  int kept = 0;                 // +1: a moved last, -1: b moved last
  for (int i = 0; i < 60 && r.b - r.a > 1e-12 * r.b; ++i) {
    double x = (r.a * fb - r.b * fa) / (fb - fa);
    if (!(r.a < x && x < r.b)) x = 0.5 * (r.a + r.b);
    const double f = residual(x);
    if (f >= 0.0) {
      r.a = x, fa = f;
      if (kept == 1) fb *= 0.5;
      kept = 1;
    } else {
      r.b = x, fb = f;
      if (kept == -1) fa *= 0.5;
      kept = -1;
    }
  }
  return r.a;
}

// Residual of a 1-D fit, margin(x) - required margin. Its derivative is the secant through the
// point evaluated before x, and a forward difference at the start and across the root: a
// secant step costs one margin (one path), where a difference quotient costs two. Secant steps
// converge with order 1.6 per margin, Newton's with 2 per two. (Not the bracket's secant: the
// bracket's feasible end may sit on another limit's plateau.)
class SecantMarginResidual : public ceres::SizedCostFunction<1, 1> {
 public:
  //! bracket is narrowed by every margin the solve evaluates (for a fallback to start from).
  SecantMarginResidual(const RememberedMargin& margin, double required, Bracket& bracket)
      : margin_(margin), required_(required), bracket_(bracket) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double x = parameters[0][0];
    const double f = residual(x);
    if (!(x == last_.x)) before_ = last_, last_ = {x, f};
    residuals[0] = f;
    if (jacobians && jacobians[0]) {
      Point other = before_;
      // The secant only between points on one side of the root, that is on the side of one
      // binding limit: across the root, a step may have landed on another limit's plateau,
      // where a secant from the far side promises a root that is not there.
      if (!std::isfinite(other.x) || (f < 0.0) != (other.f < 0.0)) {
        const double h = 1e-6 * (x == 0.0 ? 1.0 : std::abs(x));  // Ceres' forward difference
        other = {x + h, residual(x + h)};
      }
      jacobians[0][0] = (f - other.f) / (x - other.x);
    }
    return std::isfinite(f);
  }

 private:
  struct Point {
    double x = NAN, f = NAN;
  };
  double residual(double x) const {
    const double f = margin_(x) - required_;
    bracket_.narrow(x, f);
    return f;
  }
  const RememberedMargin& margin_;
  double required_;
  Bracket& bracket_;
  mutable Point last_, before_;
};

// "kmax" for "command 3 (turn) kmax_1pm (settled)".
std::string label(const std::string& what) {
  if (what.find("kmax") != std::string::npos) return "kmax";
  if (what.find("omega_n") != std::string::npos) return "omega_n";
  return what;
}

struct Largest {
  double value = 0.0;
  bool feasible = true;  // margin(value) >= required
  std::string note;
  double margin = 0.0;  // margin(value), as evaluated
};

// The largest x in [lo, hi] with margin(x) >= required, for margin decreasing in x: bracket by
// doubling or halving from x0, then a bounded Ceres solve of margin(x) = required from the
// bracket's infeasible end.
Largest solve_largest(const std::function<double(double)>& margin_of, double required, double lo,
                      double hi, double x0, const std::string& what, int max_iterations,
                      SolverReport& solver) {
  const RememberedMargin margin(margin_of);
  x0 = std::clamp(x0, lo, hi);
  double a = x0, b = x0, fa = margin(x0) - required, fb = fa;
  if (fa >= 0.0) {
    while (true) {
      if (a >= hi) {
        return {hi, true, fmt::format("{} at its ceiling {:.6g}", label(what), hi), margin(hi)};
      }
      b = std::min(hi, 2.0 * a);
      fb = margin(b) - required;
      if (fb < 0.0) break;
      a = b, fa = fb;
    }
  } else {
    while (true) {
      if (b <= lo) {
        return {lo, false, fmt::format("no {} down to {:.6g} keeps the margin", label(what), lo),
                margin(lo)};
      }
      a = std::max(lo, 0.5 * b);
      fa = margin(a) - required;
      if (fa >= 0.0) break;
      b = a, fb = fa;
    }
  }
  // Narrow the bracket to 5 % so that the solve starts where the binding limit is the one at
  // the root (the smallest margin is only piecewise smooth).
  Bracket bracket{a, fa, b, fb};
  while (bracket.b - bracket.a > 0.05 * bracket.b) {
    const double mid = 0.5 * (bracket.a + bracket.b);
    bracket.narrow(mid, margin(mid) - required);
  }
  // Start where the margin is below the required one: the limit binding there is the one that
  // crosses it. (The feasible end may sit on a plateau of another limit, e.g. the settled turn's
  // thrust, where the margin has no slope to follow.)
  double x = bracket.b;
  ceres::Problem problem;
  Bracket tightest = bracket;
  problem.AddResidualBlock(new SecantMarginResidual(margin, required, tightest), nullptr, &x);
  problem.SetParameterLowerBound(&x, 0, bracket.a);
  problem.SetParameterUpperBound(&x, 0, bracket.b);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = max_iterations;
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  options.gradient_tolerance = 1e-14;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  ++solver.problems;
  ++solver.parameters;
  solver.iterations += static_cast<int>(summary.iterations.size());
  solver.usable = solver.usable && summary.IsSolutionUsable();
  solver.brief_report += fmt::format("{}: {}\n", what, summary.BriefReport());
  double fx = margin(x) - required;
  double inside = bracket.a;  // a feasible x
  if (!summary.IsSolutionUsable() || !(std::abs(fx) < 1e-7)) {
    ++solver.fallbacks;  // the Illinois method on the tightest bracket the solve found
    inside = tightest.a;
    x = illinois_root([&](double v) { return margin(v) - required; }, tightest);
    fx = margin(x) - required;
  }
  // Step inside if the root sits a rounding error beyond the margin.
  for (int k = 0; fx < 0.0 && k < 30; ++k) {
    x = inside + (x - inside) * (1.0 - 1e-9 * std::pow(4.0, k));
    fx = margin(x) - required;
  }
  return {x, fx >= 0.0, "", margin(x)};
}

// Whether the script's own path (`original`) is closed: as for a path read from CSV, when the
// script says so and its ends meet to 1e-6 m/km. (A script with free values is kept closed by
// the path solver instead.)
bool is_closed(const Script& script, const Path& original) {
  return script.closed && script.free_count() == 0 &&
         closure_error(original).position_m <= 1e-6 * std::max(original.length_m(), 1.0) / 1e3;
}

// Closes the fitted path again when the script's own path was closed and records the fitted
// path's end pose; `path` is the fitted path (its checkpoints given), and the closed one
// afterwards.
void keep_closed(bool was_closed, const GenerateOptions& generate, FitReport& report, Path& path,
                 PathCheckpoints& checkpoints) {
  if (was_closed) {
    // (What the script gives stays as given: an omega_n it sets is not a fitted value.)
    std::vector<int> kmax_fitted, omega_fitted;
    for (const CommandFit& f : report.commands) {
      if (f.kmax_fitted) kmax_fitted.push_back(f.command);
      if (f.kmax_fitted && f.omega_fitted) omega_fitted.push_back(f.command);
    }
    report.closure =
        close_path(report.script, kmax_fitted, omega_fitted, generate, path, checkpoints);
    report.closure_kept = report.closure.closed;
  }
  const Eigen::Vector3d T = path.samples.back().T();
  report.end_m = path.samples.back().r_N;
  report.end_heading_deg = heading_deg(T);
  report.end_climb_deg = climb_deg(T);
}

}  // namespace

FitReport fit_curvature(const Script& script, const Vehicle& vehicle, const FitOptions& o) {
  if (!(o.speed_mps > 0.0)) {
    throw InputError(fmt::format("fit: expected a target speed > 0 m/s, got {}", o.speed_mps));
  }
  require_check_inputs("fit", o.margin, o.speed_mps);
  if (!(0.0 < o.kmax_min_1pm && o.kmax_min_1pm < o.kmax_max_1pm) ||
      !(0.0 < o.omega_n_min_1pm && o.omega_n_min_1pm <= o.omega_n_max_1pm)) {
    throw InputError("fit: expected 0 < kmax_min < kmax_max and 0 < omega_n_min <= omega_n_max");
  }
  // Fit to a hair above the required margin: a window is the whole path only up to its cut
  // (the straights after the command end at its exit transient), and the whole path, closed
  // again where it was closed, is what is checked.
  FitOptions inner = o;
  inner.margin = o.margin + kTargetSlack;
  FitReport report;
  report.speed_mps = o.speed_mps;
  report.margin = o.margin;
  report.vehicle = vehicle.name;
  report.script = script;
  Script& fitted = report.script;
  const Defaults& d = script.defaults;
  GenerateOptions generate;
  generate.step_m = o.step_m;
  generate.max_samples = o.max_samples;

  for (std::size_t i = 0; i < script.commands.size(); ++i) {
    const Command& c = script.commands[i];
    CommandFit f;
    f.command = static_cast<int>(i);
    f.name = command_name(c.kind);
    f.where = c.where;
    const bool kept = static_cast<int>(i) < o.first_command;
    const bool fittable = is_fitted_kind(c);
    f.kmax_fitted = fittable && !kept;
    f.omega_fitted = f.kmax_fitted && !c.overrides.omega_n_1pm;
    f.kmax_before_1pm = fittable ? kmax_of(c, d) : 0.0;
    f.kmax_1pm = f.kmax_before_1pm;
    f.omega_before_1pm = f.omega_n_1pm = omega_of(c, d);
    if (!f.kmax_fitted) {
      f.note = std::holds_alternative<Straight>(c.kind) ? "not fitted"
               : kept                                   ? "not fitted: kept as it is"
               : std::holds_alternative<Helix>(c.kind)  ? "helix: curvature set by its geometry"
                                                        : "curvature limit free: solved";
    }
    report.commands.push_back(f);
  }

  // Each fitted command changes the path from its own start on only: the path is regenerated
  // from there (regenerate_path_from, the same path as a whole generation), from the checkpoints
  // of the last generation, in the memory it holds (fresh memory is slow to touch).
  PathCheckpoints checkpoints, next_checkpoints;
  generate.checkpoints = &checkpoints;
  Path path = generate_path(fitted, generate);
  report.script_end_m = path.samples.back().r_N;
  const bool was_closed = is_closed(script, path);
  CheckReport check;
  std::vector<bool> hopeless(fitted.commands.size(), false);
  // The margin each command is fitted to: the required one and a hair (inner), raised by what
  // the whole path still lacked there where its local window saw enough (they can differ by a
  // hundredth of a percent, e.g. where a closed path's last transient runs into its start).
  std::vector<double> aim(fitted.commands.size(), inner.margin);
  // The path (and its checkpoints) made again from command i on, after i's values changed.
  const auto regenerate_from = [&](std::size_t i) {
    generate.checkpoints = &next_checkpoints;
    regenerate_path_from(fitted, generate, path, checkpoints, i);
    std::swap(checkpoints, next_checkpoints);
    generate.checkpoints = &checkpoints;
  };
  // The largest curvature a command may take (the fit's ceiling, or its ramps').
  const auto kmax_ceiling = [&](std::size_t i) {
    return std::min(o.kmax_max_1pm, ramp_ceiling(fitted.commands[i], d, path, i));
  };
  // The largest kmax of command i's settled turn that keeps its margin (none where its sweep
  // is not planar).
  const auto settled_kmax = [&](std::size_t i) -> std::optional<Largest> {
    const std::optional<Sweep> sweep =
        sweep_of(fitted.commands[i], path.at(path.commands[i].l_start_m).T());
    if (!sweep) return std::nullopt;
    const std::function<double(double)> steady = [&](double k) {
      return steady_margin(*sweep, k, o.speed_mps, vehicle);
    };
    return solve_largest(
        steady, aim[i], o.kmax_min_1pm, kmax_ceiling(i), report.commands[i].kmax_1pm,
        fmt::format("command {} ({}) kmax_1pm (settled)", i, report.commands[i].name),
        o.max_iterations, report.solver);
  };
  // Rooms (share/doc/solving-and-fitting.md, "Two fitted commands that meet"): where a command's
  // exit transient runs into the next fitted command and leaves it no kmax that keeps the
  // margin, the command is fitted again leaving that one room, in two stages: the room at the
  // same share of its settled limit as the command's trial kmax is of its own (both give up
  // the same fraction), then at its floor. If neither gives it a kmax, both get back the values
  // they had before, and the room is given up.
  enum class RoomStage { none, share, floor, given_up };
  struct RoomState {
    RoomStage stage = RoomStage::none;
    double share = 0.0;
    std::size_t command = 0;        // the command it leaves room for
    std::vector<Command> commands;  // this command's to that one's, before the room
    std::vector<CommandFit> fits;   // (the same)
  };
  std::vector<RoomState> rooms(fitted.commands.size());
  const auto room_after = [&](std::size_t i) -> std::optional<Room> {
    const RoomState& r = rooms[i];
    if (r.stage != RoomStage::share && r.stage != RoomStage::floor) return std::nullopt;
    Room room{r.command, fitted.commands[r.command], r.share, o.kmax_min_1pm,
              kmax_ceiling(r.command)};
    if (report.commands[r.command].omega_fitted) {
      room.held.overrides.omega_n_1pm = o.omega_n_min_1pm;
    }
    return room;
  };
  // The share of its settled limit that the room i leaves command `room_for` holds; none where
  // that limit fails the margin at any kmax (nothing i does can help it).
  const auto share_of = [&](std::size_t i, std::size_t room_for) -> std::optional<double> {
    const std::optional<Largest> theirs = settled_kmax(room_for);
    if (theirs && !theirs->feasible) return std::nullopt;
    const std::optional<Largest> own = settled_kmax(i);
    return own && theirs && own->feasible ? theirs->value / own->value : 0.0;
  };
  // Moves the room command i leaves command `room_for` (which found no kmax) to its next stage:
  // true when i is to be fitted again with it; false when there is none, or when the room is
  // given up (then both commands' values before the room are back, and the path made again).
  const auto advance_room = [&](std::size_t i, std::size_t room_for) {
    RoomState& r = rooms[i];
    switch (r.stage) {
      case RoomStage::none: {
        if (hopeless[i]) return false;
        const std::optional<double> share = share_of(i, room_for);
        if (!share) return false;
        const auto end = static_cast<std::ptrdiff_t>(room_for) + 1;
        // (No share where a settled limit is unknown: the floor at once.)
        r = {*share > 0.0 ? RoomStage::share : RoomStage::floor,
             *share,
             room_for,
             {fitted.commands.begin() + static_cast<std::ptrdiff_t>(i),
              fitted.commands.begin() + end},
             {report.commands.begin() + static_cast<std::ptrdiff_t>(i),
              report.commands.begin() + end}};
        // A command kept as it is (before FitOptions::first_command) is fitted for the room;
        // giving the room up gives it back its own values.
        CommandFit& f = report.commands[i];
        if (!f.kmax_fitted) {
          f.kmax_fitted = true;
          f.omega_fitted = !fitted.commands[i].overrides.omega_n_1pm;
        }
        return true;
      }
      case RoomStage::share:
        r.stage = RoomStage::floor, r.share = 0.0;
        return true;
      case RoomStage::floor:
        std::copy(r.commands.begin(), r.commands.end(),
                  fitted.commands.begin() + static_cast<std::ptrdiff_t>(i));
        std::copy(r.fits.begin(), r.fits.end(),
                  report.commands.begin() + static_cast<std::ptrdiff_t>(i));
        hopeless[i] = false;
        r.stage = RoomStage::given_up;
        regenerate_from(i);
        return false;
      case RoomStage::given_up:
        return false;
    }
    return false;
  };
  // Fits command i (a fitted kind, not given up) and regenerates the path after it; raises
  // change to the largest relative change of a value. Returns the command to fit next: the next
  // one, or the one before that is to leave this one room.
  const auto fit_command = [&](std::size_t i, double& change) -> std::size_t {
    CommandFit& f = report.commands[i];
    Command& c = fitted.commands[i];
    const std::optional<Room> room = room_after(i);
    const LocalModel model(fitted, path, checkpoints, i, vehicle, inner, room);
    const double ceiling = kmax_ceiling(i);
    const std::string name = fmt::format("command {} ({})", i, f.name);
    double kmax = 0.0, omega = omega_of(c, d);
    std::string note;
    bool done = false;
    if (f.omega_fitted) {
      // kmax: the settled turn's limit; then omega_n as large as the real path allows.
      if (const std::optional<Largest> k = settled_kmax(i)) {
        // Just inside the settled limit, so that omega_n is fitted against what the
        // transients need (the filter never overshoots K).
        const double k_fit = k->value * (1.0 - kSettledSlack);
        if (k->feasible && model.worst(k_fit, o.omega_n_min_1pm) >= aim[i]) {
          const std::function<double(double)> by_omega = [&](double w) {
            return model.worst(k_fit, w);
          };
          const Largest w = solve_largest(by_omega, aim[i], o.omega_n_min_1pm, o.omega_n_max_1pm,
                                          std::max(f.omega_n_1pm, o.omega_n_min_1pm),
                                          name + " omega_n_1pm", o.max_iterations, report.solver);
          kmax = k_fit, omega = w.value, note = k->note, done = true;
          // The settled limit holds K over the whole sweep, which a turn whose curvature ramps
          // in and out need not reach where it binds (a climb from level binds at its start,
          // still on the ramp). With omega_n at its ceiling and margin to spare, kmax rises.
          if (w.value >= o.omega_n_max_1pm && w.margin > aim[i] + kSpare) {
            const std::function<double(double)> by_kmax = [&](double k) {
              return model.worst(k, w.value);
            };
            const Largest up = solve_largest(by_kmax, aim[i], k_fit, ceiling, k_fit,
                                             name + " kmax_1pm", o.max_iterations, report.solver);
            kmax = up.value, note = up.note;
            // Where the margin to spare stays, the solve stopped where the turn can no longer
            // be made (its ramps' ceiling, a little lower after an inherited transient).
            if (note.empty() && up.margin > aim[i] + kSpare) {
              note = fmt::format("kmax at its ceiling {:.6g} (its ramps)", kmax);
            }
          }
          if (!w.note.empty()) note += (note.empty() ? "" : "; ") + w.note;
        }
      }
      if (!done) omega = o.omega_n_min_1pm;  // else: kmax for the real path at the floor
    }
    if (!done) {
      const double w = omega;
      const std::function<double(double)> by_kmax = [&](double k) { return model.worst(k, w); };
      const Largest k = solve_largest(by_kmax, aim[i], o.kmax_min_1pm, ceiling, f.kmax_1pm,
                                      name + " kmax_1pm", o.max_iterations, report.solver);
      kmax = k.value, note = k.note;
      // The fitted command before, whose exit transient runs into this one, may leave it
      // room: then the pass goes back to it.
      const std::optional<std::size_t> before =
          k.feasible ? std::nullopt : transient_into(fitted, i);
      if (before && advance_room(*before, i)) return *before;
      if (!k.feasible) {
        // Nothing in the range keeps the margin (e.g. a loop whose descending side needs too
        // little thrust, which a tighter loop would help): keep the script's values.
        kmax = f.kmax_1pm;
        omega = f.omega_n_1pm;
        note += f.kmax_1pm == f.kmax_before_1pm && f.omega_n_1pm == f.omega_before_1pm
                    ? "; kept the script's values"
                    : "; kept the values fitted before";
        hopeless[i] = true;  // later passes would not find one either
      } else if (f.omega_fitted) {
        note += (note.empty() ? "" : "; ") + std::string("omega_n at its floor");
      }
    }
    change = std::max(
        {change, std::abs(kmax / f.kmax_1pm - 1.0), std::abs(omega / f.omega_n_1pm - 1.0)});
    if (room) {
      note += fmt::format("{}leaves command {} room", note.empty() ? "" : "; ", room->command);
    }
    f.kmax_1pm = kmax;
    f.omega_n_1pm = omega;
    f.note = note;
    f.room_for = room ? static_cast<int>(room->command) : -1;
    bool changed =
        c.overrides.kmax_1pm != kmax || (f.omega_fitted && c.overrides.omega_n_1pm != omega);
    c.overrides.kmax_1pm = kmax;
    if (f.omega_fitted) c.overrides.omega_n_1pm = omega;
    if (room) {
      // The next fitted command starts from the room left to it: the path is then the one
      // this command's window saw (the next command's current values need not even be
      // possible after this command's new exit transient).
      Command& next_command = fitted.commands[room->command];
      CommandFit& next_fit = report.commands[room->command];
      change = std::max(change, std::abs(room->kmax_for(kmax) / next_fit.kmax_1pm - 1.0));
      next_fit.kmax_1pm = room->kmax_for(kmax);
      next_fit.omega_n_1pm = omega_of(room->held, d);
      changed = changed || next_command.overrides.kmax_1pm != next_fit.kmax_1pm ||
                next_command.overrides.omega_n_1pm != next_fit.omega_n_1pm;
      next_command.overrides.kmax_1pm = next_fit.kmax_1pm;
      next_command.overrides.omega_n_1pm = next_fit.omega_n_1pm;
    }
    // The directions at the commands' starts do not depend on the fitted values (each
    // turn's angle is fixed), but where the later commands start on the sample grid does.
    if (changed) regenerate_from(i);
    return i + 1;
  };
  // One pass over the fitted commands; returns the largest relative change of a value.
  const auto fit_pass = [&] {
    double change = 0.0;
    for (std::size_t i = 0; i < fitted.commands.size();) {
      const CommandFit& f = report.commands[i];
      i = f.kmax_fitted && !hopeless[i] ? fit_command(i, change) : i + 1;
    }
    return change;
  };
  // Whether a fitted command (one not given up) falls short: else another pass cannot help.
  const auto fixable = [&](const CheckReport& c) {
    return std::any_of(c.violations.begin(), c.violations.end(), [&](const WorstPlace& v) {
      const auto k = static_cast<std::size_t>(v.command);
      return report.commands[k].kmax_fitted && !hopeless[k];
    });
  };
  // Raises the aim of each fitted command that falls short by its shortfall (and a hair).
  const auto raise_aims = [&](const CheckReport& c) {
    std::vector<double> shortfall(aim.size(), 0.0);
    for (const WorstPlace& v : c.violations) {
      const auto k = static_cast<std::size_t>(v.command);
      if (report.commands[k].kmax_fitted && !hopeless[k]) {
        shortfall[k] = std::max(shortfall[k], o.margin - v.margin);
      }
    }
    for (std::size_t k = 0; k < aim.size(); ++k) {
      if (shortfall[k] > 0.0) aim[k] += shortfall[k] + kTargetSlack;
    }
  };
  // The passes, then the closure. Closing changes the straights, which moves the later commands
  // on the sample grid and so the sampled maxima (by up to a few tenths of a percent): where the
  // closed path then falls short, the passes run again on it and it is closed again.
  FitReport before;  // the previous round's result
  CheckReport before_check;
  for (int round = 0; round < kFitRounds; ++round) {
    // (After the first round, path and checkpoints are the closed script's, from close_path.)
    generate.checkpoints = &checkpoints;
    for (int pass = 0; pass < o.max_passes; ++pass) {
      ++report.passes;
      const double change = fit_pass();
      check = check_constant_speed(path, vehicle, o.speed_mps, {o.margin, false});
      if (check.feasible || !fixable(check)) break;
      // The windows saw enough: ask them for more in the next pass.
      if (change < 1e-9 && pass + 1 < o.max_passes) raise_aims(check);
    }
    generate.checkpoints = nullptr;
    const ClosureAdjustment earlier = report.closure;
    keep_closed(was_closed, generate, report, path, checkpoints);
    if (round > 0) report.closure = chain_closures(earlier, report.closure);
    check = check_constant_speed(path, vehicle, o.speed_mps, {o.margin, true});
    // A round that ends worse than the one before (not closed again, or further short) is not
    // taken.
    if (round > 0 && ((before.closure_kept && !report.closure_kept) ||
                      check.worst_margin < before_check.worst_margin)) {
      const int passes = report.passes;
      report = std::move(before);
      report.passes = passes;
      check = std::move(before_check);
      break;
    }
    if (!was_closed || check.feasible || !fixable(check)) break;
    before = report;
    before_check = check;
    raise_aims(check);
  }
  report.feasible = check.feasible;
  report.worst_margin = check.worst_margin;
  // Each command's smallest margin, and where it binds: the first sample within kTie of it, so
  // that a settled turn's plateau reports where it starts, not a rounding error's pick.
  for (const Requirement& r : check.samples) {
    CommandFit& f = report.commands[static_cast<std::size_t>(r.command)];
    f.worst_margin = std::min(f.worst_margin, r.worst_margin());
  }
  std::vector<bool> placed(report.commands.size(), false);
  for (const Requirement& r : check.samples) {
    const auto i = static_cast<std::size_t>(r.command);
    CommandFit& f = report.commands[i];
    if (!placed[i] && r.worst_margin() <= f.worst_margin + kTie) {
      placed[i] = true;
      f.binding = r.worst_limit();
      f.binding_l_m = r.l_m;
    }
  }
  return report;
}

std::string format_fit_report(const FitReport& r) {
  std::string out = fmt::format(
      "fit for {} m/s with margin {:.3g} % (vehicle {}): {}, worst margin {:.2f} %, {} pass{}\n",
      r.speed_mps, 100.0 * r.margin, r.vehicle, r.feasible ? "FEASIBLE" : "INFEASIBLE",
      100.0 * r.worst_margin, r.passes, r.passes == 1 ? "" : "es");
  for (const CommandFit& f : r.commands) {
    const std::string where = f.where.str();
    std::vector<std::string> parts;
    if (f.kmax_fitted) {
      parts.push_back(fmt::format("kmax {:.6g} -> {:.6g} 1/m (radius {:.4g} m)", f.kmax_before_1pm,
                                  f.kmax_1pm, 1.0 / f.kmax_1pm));
      parts.push_back(f.omega_fitted ? fmt::format("omega_n {:.6g} -> {:.6g} 1/m",
                                                   f.omega_before_1pm, f.omega_n_1pm)
                                     : fmt::format("omega_n {:.6g} 1/m (given)", f.omega_n_1pm));
    }
    if (std::isfinite(f.worst_margin)) {
      parts.push_back(fmt::format("worst margin {:.2f} % ({} at l = {:.2f} m)",
                                  100.0 * f.worst_margin, limit_name(f.binding), f.binding_l_m));
    }
    if (!f.note.empty()) parts.push_back(f.note);
    out += fmt::format("  command {} {}{}: {}\n", f.command, f.name,
                       where.empty() ? "" : " (" + where + ")", fmt::join(parts, "; "));
  }
  const auto shown = [](double v) { return display_value(v, 6); };  // (no "-0.000000")
  out += fmt::format(
      "  end of the fitted path: [{:.6f}, {:.6f}, {:.6f}] m, heading {:.6f} deg, climb {:.6f} "
      "deg (the script's path ends at [{:.6f}, {:.6f}, {:.6f}] m)\n",
      shown(r.end_m.x()), shown(r.end_m.y()), shown(r.end_m.z()),
      display_heading(r.end_heading_deg, 6), shown(r.end_climb_deg), shown(r.script_end_m.x()),
      shown(r.script_end_m.y()), shown(r.script_end_m.z()));
  if (!r.closure.changes.empty() || r.closure.error_before_m > 0.0) {
    // Each closure's changes ("then, fitted again:" before a later closure's), without those too
    // small to print.
    std::vector<std::string> changes;
    int round = 0;
    for (const ClosureChange& c : r.closure.changes) {
      if (fmt::format("{:.9g}", c.before) == fmt::format("{:.9g}", c.after)) continue;
      const std::string text = format_closure_change(c);
      changes.push_back(c.round > round ? "then, fitted again: " + text : text);
      round = c.round;
    }
    out += fmt::format("  closed path {}: closure error {:.3g} m -> {:.3g} m{}{}\n",
                       !r.closure_kept                        ? "NOT closed again"
                       : r.closure.direction_after_rad > 1e-6 ? "kept closed in position"
                                                              : "kept closed",
                       r.closure.error_before_m, r.closure.error_after_m,
                       r.closure.changes.empty() ? "" : " by changing ", fmt::join(changes, "; "));
    if (r.closure.direction_after_rad > 1e-6) {
      out += fmt::format(
          "  the end direction is {:.3g} deg off the start: the last transient has "
          "not settled when the path ends; a longer last straight would close it\n",
          r.closure.direction_after_rad * kRadToDeg);
    }
  }
  return out;
}

}  // namespace qpath
