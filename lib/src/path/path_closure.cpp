#include "qpath/path/path_closure.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <tuple>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "qpath/path/command_geometry.hpp"
#include "qpath/path/frame_integration.hpp"

namespace qpath {

namespace {

// One value the closure may change, with the cost of changing it by 100 %.
struct Unknown {
  int command = 0;
  enum Kind { kLength, kKmax, kOmega } kind = kLength;
  double weight = 1.0;
  double original = 0.0;
};

double& value_of(Script& script, const Unknown& u) {
  Command& c = script.commands[static_cast<std::size_t>(u.command)];
  if (u.kind == Unknown::kLength) return std::get<Straight>(c.kind).length_m;
  std::optional<double>& setting =
      u.kind == Unknown::kKmax ? c.overrides.kmax_1pm : c.overrides.omega_n_1pm;
  if (!setting) {
    setting = u.kind == Unknown::kKmax ? script.defaults.kmax_1pm : script.defaults.omega_n_1pm;
  }
  return *setting;
}

Eigen::Vector3d closure_residual(const Path& path) {
  return path.samples.back().r_N - path.samples.front().r_N;
}

// Below this remaining rotation [rad] a straight's end is settled: what follows it has the shape
// it would have after a longer straight, to rounding.
constexpr double kSettledRotation = 1e-15;

// The direction of straight `command` where it ends, if the curvature filter has settled there:
// then a longer straight moves the rest of the path rigidly along it, and d r(L) / d length is
// that direction exactly. None for the last command (no checkpoint after it).
std::optional<Eigen::Vector3d> settled_end_direction(const Script& script,
                                                     const PathCheckpoints& checkpoints,
                                                     int command) {
  const auto next = static_cast<std::size_t>(command) + 1;
  if (next >= checkpoints.at_command.size()) return std::nullopt;
  const GeneratorState& end = checkpoints.at_command[next].state;
  const double omega =
      settings_for(script.commands[static_cast<std::size_t>(command)], script.defaults).omega_n_1pm;
  double rotation =
      std::abs(end.filter.active.k) / omega + std::abs(end.filter.active.dk) / (omega * omega);
  for (const Transient& t : end.filter.inherited) {
    rotation +=
        std::abs(t.x.k) / t.omega_n_1pm + std::abs(t.x.dk) / (t.omega_n_1pm * t.omega_n_1pm);
  }
  if (!(rotation < kSettledRotation)) return std::nullopt;
  return end.q_NF * Eigen::Vector3d::UnitX();
}

}  // namespace

double closure_tolerance_m(double length_m) {
  return std::max(1e-10, 1e-9 * length_m / 1000.0);
}

ClosureAdjustment close_path(Script& script, const std::vector<int>& kmax_commands,
                             const std::vector<int>& omega_commands, const GenerateOptions& options,
                             Path& path, PathCheckpoints& checkpoints) {
  std::vector<Unknown> unknowns;
  for (std::size_t i = 0; i < script.commands.size(); ++i) {
    if (const auto* s = std::get_if<Straight>(&script.commands[i].kind)) {
      unknowns.push_back({static_cast<int>(i), Unknown::kLength, 1.0, s->length_m});
    }
  }
  // (In the order of the commands, kmax before omega_n: the order the steps were taken in.)
  for (std::size_t i = 0; i < script.commands.size(); ++i) {
    const int c = static_cast<int>(i);
    for (const auto& [kind, weight, listed] : {std::tuple{Unknown::kKmax, 100.0, &kmax_commands},
                                               {Unknown::kOmega, 30.0, &omega_commands}}) {
      if (std::find(listed->begin(), listed->end(), c) == listed->end()) continue;
      Unknown u{c, kind, weight, 0.0};
      u.original = value_of(script, u);
      unknowns.push_back(u);
    }
  }
  // A probe changes one command of the current script and is generated from that command on
  // (the same path as a whole generation), from the current path's checkpoints.
  GenerateOptions probing = options;
  probing.checkpoints = nullptr;
  // The next step's path, in memory kept across the steps.
  Path next_path;
  PathCheckpoints next_checkpoints;
  GenerateOptions recording_next = options;
  recording_next.checkpoints = &next_checkpoints;
  ClosureAdjustment result;
  const double tolerance = closure_tolerance_m(path.length_m());
  Eigen::Vector3d r = closure_residual(path);
  result.error_before_m = r.norm();
  const auto n = static_cast<Eigen::Index>(unknowns.size());
  for (int iteration = 0; iteration < 8 && r.norm() > tolerance && n > 0; ++iteration) {
    // Columns: d(residual) / d(relative change / weight), so the pseudo-inverse gives the
    // smallest weighted change.
    Eigen::Matrix<double, 3, Eigen::Dynamic> jacobian(3, n);
    for (Eigen::Index j = 0; j < n; ++j) {
      const Unknown& u = unknowns[static_cast<std::size_t>(j)];
      if (u.kind == Unknown::kLength) {
        if (const auto T = settled_end_direction(script, checkpoints, u.command)) {
          jacobian.col(j) = *T * (u.original / u.weight);
          continue;
        }
      }
      Script probe = script;
      constexpr double kStep = 1e-7;
      value_of(probe, u) += kStep * u.original / u.weight;
      const PathSample end = generate_path_end_from(probe, probing, path, checkpoints,
                                                    static_cast<std::size_t>(u.command));
      jacobian.col(j) = ((end.r_N - path.samples.front().r_N) - r) / kStep;
    }
    // kmax and omega_n only come down: the fit set them to the largest that keep the margin. A
    // step that would raise one past its value before the closure holds it there and solves the
    // rest again (at most once per unknown).
    std::vector<bool> held(unknowns.size(), false);
    Eigen::VectorXd step;
    for (Eigen::Index round = 0; round <= n; ++round) {
      Eigen::Matrix<double, 3, Eigen::Dynamic> free_columns = jacobian;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (held[static_cast<std::size_t>(j)]) free_columns.col(j).setZero();
      }
      step = free_columns.completeOrthogonalDecomposition().solve(-r);
      bool raised = false;
      for (Eigen::Index j = 0; j < n; ++j) {
        const Unknown& u = unknowns[static_cast<std::size_t>(j)];
        if (u.kind == Unknown::kLength || held[static_cast<std::size_t>(j)]) continue;
        if (value_of(script, u) + step[j] * u.original / u.weight > u.original) {
          held[static_cast<std::size_t>(j)] = true;
          raised = true;
        }
      }
      if (!raised) break;
    }
    Script next = script;
    for (Eigen::Index j = 0; j < n; ++j) {
      const Unknown& u = unknowns[static_cast<std::size_t>(j)];
      double& value = value_of(next, u);
      value = std::max(value + step[j] * u.original / u.weight, 0.01 * u.original);
    }
    try {
      regenerate_path(next, recording_next, next_path);
    } catch (const InputError&) {
      break;  // a change the geometry does not allow (e.g. ramps no longer fit)
    }
    const Eigen::Vector3d r_next = closure_residual(next_path);
    if (!(r_next.norm() < r.norm())) break;
    script = std::move(next);
    std::swap(path, next_path);
    std::swap(checkpoints, next_checkpoints);
    r = r_next;
  }
  result.error_after_m = r.norm();
  result.direction_after_rad = closure_error(path).direction_rad;
  result.closed = r.norm() <= tolerance;
  for (const Unknown& u : unknowns) {
    const double value = value_of(script, u);
    if (value == u.original) continue;
    const Command& c = script.commands[static_cast<std::size_t>(u.command)];
    const char* name = u.kind == Unknown::kLength ? "length_m"
                       : u.kind == Unknown::kKmax ? "kmax_1pm"
                                                  : "omega_n_1pm";
    result.changes.push_back(
        {u.command, fmt::format("command {} {}: {}", u.command, command_name(c.kind), name),
         u.original, value});
  }
  return result;
}

std::string format_closure_change(const ClosureChange& change) {
  return fmt::format("{} {:.9g} -> {:.9g}", change.what, change.before, change.after);
}

ClosureAdjustment chain_closures(const ClosureAdjustment& first, const ClosureAdjustment& second) {
  ClosureAdjustment chained = second;
  chained.error_before_m = first.error_before_m;
  chained.changes = first.changes;
  int next_round = 0;
  for (const ClosureChange& c : first.changes) next_round = std::max(next_round, c.round + 1);
  for (ClosureChange c : second.changes) {
    c.round = next_round;
    chained.changes.push_back(std::move(c));
  }
  return chained;
}

}  // namespace qpath
