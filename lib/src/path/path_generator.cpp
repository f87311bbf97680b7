#include "qpath/path/path_generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "qpath/path/command_geometry.hpp"
#include "qpath/path/curvature_filter.hpp"
#include "qpath/path/frame_integration.hpp"
#include "qpath/path/turning_plane.hpp"

namespace qpath {

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kDegToRad = std::numbers::pi / 180.0;
// Where a constant segment's transient has less than this still to turn, the generator samples
// the rest in closed form [rad]. Rounding stops the filter's steps short of their limit: the
// error of k freezes where a step would change it by less than half its last bit, and for
// |k| = 0.1 1/m, omega_n = 1 1/m at 1 cm that is a transient of some 1e-16 rad, which RK4 would
// then carry as a wrong curvature for the rest of the segment. Ten times the frame's own rounding
// in a step (1e-16), far below RK4's error per radian turned (1e-12).
constexpr double kSettledForSampling_rad = 1e-15;
// RK4 steps are at most this fraction of the segment's shortest length scale (fastest_scale):
// a sample grid coarser than that is integrated in substeps, so that the path does not depend
// on how densely it is sampled. 0.04 is what the default 1 cm grid gives at omega_n = 4 1/m,
// the fastest filter the docs use: no step on that grid is split.
constexpr double kGridStepPerScale = 0.04;
// On a settled arc the half angle is computed afresh every this many samples and advanced by a
// product in between (whose rounding then stays below 1e-14 rad).
constexpr long long kArcReseedSamples = 64;

// Initial frame: heading about down, then climb about the new right axis (no roll).
Quaterniond start_frame(const StartPose& start) {
  const Eigen::AngleAxisd heading(start.heading_deg * kDegToRad, Vector3d::UnitZ());
  const Eigen::AngleAxisd climb(start.climb_deg * kDegToRad, Vector3d::UnitY());
  return Quaterniond(heading * climb).normalized();
}

// dr/dl = q o (0,1,0,0) o q* (eq 9), written for a not necessarily unit q as in the paper.
Vector3d tangent(const Quaterniond& q) {
  return {q.w() * q.w() + q.x() * q.x() - q.y() * q.y() - q.z() * q.z(),
          2.0 * (q.x() * q.y() + q.w() * q.z()), 2.0 * (q.x() * q.z() - q.w() * q.y())};
}

using Cursor = GeneratorState;

// One RK4 step of eq 9 and 10 over ds, with the exact filtered curvature at the start (k0),
// middle (km) and end (k1) of the step: the frame's stages also give the position's.
void frame_step(Cursor& c, Complex k0, Complex km, Complex k1, double ds) {
  Vector3d dr = Vector3d::Zero();
  c.q_NF = frame_rk4_step(c.q_NF, k0, km, k1, ds, [&dr](const Quaterniond& q, double weight) {
    dr += weight * tangent(q);
  });
  // Compensated (Kahan) summation keeps the rounding of long paths at the level of one step.
  const Vector3d increment = ds / 6.0 * dr - c.r_rounding;
  const Vector3d sum = c.r_N + increment;
  c.r_rounding = (sum - c.r_N) - increment;
  c.r_N = sum;
}

// The unit direction d along which a segment's desired curvature and the filter's state all
// lie, so that the path turns in one plane there (PlanarFrame): kd's parts along d to their
// rounding, and what the filter's transients have still to turn across d below
// kSettledForSampling_rad. None for a helix's rotating curvature or a transient from another
// plane.
std::optional<Complex> turning_direction(const DesiredCurvature& kd, const FilterState& filter,
                                         double omega) {
  if (kd.phasor != Complex(0.0, 0.0)) return std::nullopt;
  const auto unit = [](Complex c) { return c / std::abs(c); };
  const Complex area = pending_area(filter, omega);
  const Complex d = kd.offset != Complex(0.0, 0.0)  ? unit(kd.offset)
                    : kd.slope != Complex(0.0, 0.0) ? unit(kd.slope)
                    : area != Complex(0.0, 0.0)     ? unit(area)
                                                    : Complex(1.0, 0.0);
  const auto along_d = [d](Complex c) {  // |Im(c conj(d))| <= 4 eps |c|
    return std::abs(c.imag() * d.real() - c.real() * d.imag()) <=
           4.0 * std::numeric_limits<double>::epsilon() * std::abs(c);
  };
  if (!along_d(kd.offset) || !along_d(kd.slope)) return std::nullopt;
  if (out_of_plane(filter, omega, d) >= kSettledForSampling_rad) return std::nullopt;
  return d;
}

// The sample at the cursor. Returned as a prvalue, it is built where append puts it: every field
// written once, from registers (a sample built on the stack and copied stalled on its partly
// written halves, and a default-constructed one was cleared first).
PathSample make_sample(const Cursor& c, const DesiredCurvature& kd, double s_m, double omega,
                       int command) {
  // Usually the active filter alone (no transient of another omega_n still running).
  const bool alone = c.filter.inherited.empty();
  const Complex ddk = alone ? curvature_second_derivative(c.filter.active, kd.at(s_m), omega)
                            : c.filter.ddk(kd.at(s_m), omega);
  const Complex k = alone ? c.filter.active.k : c.filter.k();
  const Complex dk = alone ? c.filter.active.dk : c.filter.dk();
  return {c.l_m,     c.r_N,     c.q_NF,     k.real(),   k.imag(),
          dk.real(), dk.imag(), ddk.real(), ddk.imag(), command};
}

// Where the integrator's samples go: into the path's vector, and with a sink, out to it in
// chunks whenever `chunk` of them have gathered (the vector then holds one chunk at most).
class SampleOutput {
 public:
  explicit SampleOutput(PathSamples& samples, const SampleChunkSink* sink = nullptr,
                        std::size_t chunk = 0)
      : samples_(samples), sink_(sink), chunk_(chunk) {}
  //! Appends the sample make() returns, constructed in place in the vector.
  template <class Make>
  void append(const Make& make) {
    samples_.emplace_back(InPlace<Make>{make});
    if (sink_ && samples_.size() >= chunk_) flush();
  }
  bool empty() const { return samples_.empty() && !handed_out_; }
  const PathSample& back() const { return samples_.empty() ? last_handed_out_ : samples_.back(); }
  // Hands the gathered samples to the sink (none without one).
  void flush() {
    if (!sink_ || samples_.empty()) return;
    last_handed_out_ = samples_.back();
    handed_out_ = true;
    (*sink_)(samples_);
    samples_.clear();
  }

 private:
  // Converts to the sample make() returns: emplace_back's placement new then initializes the
  // vector's slot from that prvalue directly (no temporary, no default construction).
  template <class Make>
  struct InPlace {
    const Make& make;
    operator PathSample() const { return make(); }
  };
  PathSamples& samples_;
  const SampleChunkSink* sink_;
  std::size_t chunk_;
  bool handed_out_ = false;
  PathSample last_handed_out_;
};

// Walks the segments, integrating in steps that end on the sample grid l = i * step or on a
// segment boundary, and records a sample at every grid point.
class Integrator {
 public:
  Integrator(const Cursor& start, long long grid_index, double step_m, bool substeps,
             SampleOutput& out)
      : cursor_(start), step_(step_m), substeps_(substeps), out_(out), grid_index_(grid_index) {}

  const Cursor& cursor() const { return cursor_; }
  long long grid_index() const { return grid_index_; }
  // Starts the curvature filter in the given state (a settled start).
  void set_filter(const CurvatureState& k) { cursor_.filter.active = k; }
  // Switches the filter's natural frequency for the next command (see hand_over).
  void hand_over(double omega_before, double omega_new) {
    cursor_.filter = qpath::hand_over(std::move(cursor_.filter), omega_before, omega_new);
  }

  void run(const Segment& segment, double omega, int command) {
    // Substeps of a grid step, for a grid coarser than the segment's length scales.
    const double longest_step =
        substeps_ ? kGridStepPerScale / fastest_scale(segment, cursor_.filter, omega)
                  : std::numeric_limits<double>::infinity();
    const auto substeps = [longest_step](double ds) {
      return std::max(1L, static_cast<long>(std::ceil(ds / longest_step - 1e-9)));
    };
    const long regular_substeps = substeps(step_);
    const double regular_h = step_ / static_cast<double>(regular_substeps);
    const FilterStep half_step(omega, 0.5 * regular_h);
    const std::vector<FilterStep> inherited_half_step =
        inherited_half_steps(cursor_.filter, regular_h);
    const SteadyResponse steady(segment.kd, omega);
    const bool constant = is_constant(segment.kd);
    // In one plane the frame and position are integrated in it (the same RK4, fewer numbers).
    const std::optional<Complex> plane = turning_direction(segment.kd, cursor_.filter, omega);
    std::optional<PlanarFrame> planar;
    if (plane) planar.emplace(cursor_.q_NF, cursor_.r_N, *plane);
    const auto advance_frame = [&](Complex k0, Complex km, Complex k1, double ds) {
      if (!planar) return frame_step(cursor_, k0, km, k1, ds);
      const Complex d = *plane;
      const auto along = [d](Complex k) { return k.real() * d.real() + k.imag() * d.imag(); };
      planar->step(along(k0), along(km), along(k1), ds);
      cursor_.q_NF = planar->frame();
      cursor_.r_N = planar->position();
      cursor_.r_rounding.setZero();  // (kept in the plane's sum)
    };
    CurvatureState p_start = steady.at(0.0);
    const double l_begin = cursor_.l_m;
    const double l_end = l_begin + segment.length_m;
    double s = 0.0;
    while (true) {
      // A grid point on the boundary belongs to the next segment (or to finish()).
      const bool at_end = cursor_.l_m >= l_end - 1e-9 * step_;
      if (at_end) break;
      const bool on_grid = static_cast<double>(grid_index_) * step_ <= cursor_.l_m + 1e-9 * step_;
      if (on_grid) {
        out_.append([&] { return make_sample(cursor_, segment.kd, s, omega, command); });
        ++grid_index_;
      }
      if (constant &&
          settled_on(cursor_.filter, segment.kd.offset, omega, kSettledForSampling_rad)) {
        run_settled(segment.kd, l_end, omega, command);
        s = l_end - l_begin;
        break;
      }
      const double grid_l = static_cast<double>(grid_index_) * step_;
      const double next_l = std::min(grid_l, l_end);
      const double ds = next_l - cursor_.l_m;
      // From one grid point to the next: the precomputed step (up to rounding, ds = step).
      const bool regular = on_grid && next_l == grid_l;
      const long n = regular ? regular_substeps : substeps(ds);
      const double h = ds / static_cast<double>(n);  // (regular: regular_h up to rounding)
      const FilterStep half = regular ? half_step : FilterStep(omega, 0.5 * h);
      FilterState& filter = cursor_.filter;
      for (long j = 0; j < n; ++j) {
        const double s_j = s + static_cast<double>(j) * h;
        const CurvatureState p_middle = steady.at(s_j + 0.5 * h);
        const CurvatureState p_end = steady.at(s_j + h);
        const CurvatureState middle = half.advance(filter.active, p_start, p_middle);
        const CurvatureState end = half.advance(middle, p_middle, p_end);
        p_start = p_end;
        // The filtered curvature at the step's start, middle and end.
        Complex k0 = filter.active.k, km = middle.k, k1 = end.k;
        filter.active = end;
        if (!filter.inherited.empty()) {
          // Transients of earlier commands at other omega_n decay alongside (zero input).
          for (const Transient& t : filter.inherited) k0 += t.x.k;
          km = advance_inherited(
              filter, regular ? inherited_half_step : inherited_half_steps(filter, h), middle.k);
          k1 = filter.k();
        }
        advance_frame(k0, km, k1, h);
      }
      cursor_.l_m = next_l;
      s += ds;
    }
    last_ = {segment.kd, s, omega, command};
  }

  // The rest of a constant segment, up to l_end, once its filter has settled: the exact arc
  // sampled on the grid (eq 9, 10 in closed form) instead of RK4 steps.
  void run_settled(const DesiredCurvature& kd, double l_end, double omega, int command) {
    const Complex k = kd.offset;
    cursor_.filter.active = {k, 0.0};
    const double l0 = cursor_.l_m;
    const ConstantCurvatureArc arc(cursor_.q_NF, cursor_.r_N, k);
    const Complex per_step = arc.half_turn(step_);
    Complex half;
    for (long long n = 0;; ++n, ++grid_index_) {
      const double l = static_cast<double>(grid_index_) * step_;
      if (l >= l_end - 1e-9 * step_) break;
      half = n % kArcReseedSamples == 0 ? arc.half_turn(l - l0) : unit_product(half, per_step);
      cursor_.l_m = l;
      cursor_.q_NF = arc.frame(half);
      cursor_.r_N = arc.position(l - l0, half);
      // (kd is constant: its value at any s is its offset)
      out_.append([&] { return make_sample(cursor_, kd, l - l0, omega, command); });
    }
    const Complex end = arc.half_turn(l_end - l0);
    cursor_.l_m = l_end;
    cursor_.q_NF = arc.frame(end);
    cursor_.r_N = arc.position(l_end - l0, end);
    cursor_.r_rounding.setZero();  // (the arc's positions are not sums)
  }

  // The unit complex a * b (|a| and |b| are 1 up to rounding, which unit_again keeps from
  // accumulating).
  static Complex unit_product(Complex a, Complex b) {
    return unit_again(
        {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()});
  }

  // Records the final sample at the very end of the path.
  void finish() {
    if (out_.empty() || out_.back().l_m < cursor_.l_m - 1e-9 * step_) {
      out_.append(
          [&] { return make_sample(cursor_, last_.kd, last_.s, last_.omega, last_.command); });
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
  bool substeps_;
  SampleOutput& out_;
  long long grid_index_ = 0;
  Last last_;
};

// Arclength that can be known before integrating (straights and turns), for reserving memory.
// A lower bound of a command's length, known before it is resolved [m]: a turn's or climb's
// angle at its held curvature plus a ramp, a helix's angle on its cylinder.
double least_length_m(const Command& command, const Defaults& defaults) {
  const CommandSettings settings = settings_for(command, defaults);
  if (const auto* straight = std::get_if<Straight>(&command.kind)) return straight->length_m;
  if (const auto* turn = std::get_if<Turn>(&command.kind)) {
    return std::abs(turn->angle_deg) * kDegToRad / settings.kmax_1pm + settings.ramp_m;
  }
  if (const auto* climb = std::get_if<Climb>(&command.kind); climb && climb->by_deg) {
    return std::abs(*climb->by_deg) * kDegToRad / settings.kmax_1pm + settings.ramp_m;
  }
  if (const auto* helix = std::get_if<Helix>(&command.kind)) {
    return std::abs(helix->angle_deg) * kDegToRad * helix->cylinder_radius_m;
  }
  return 0.0;
}

double known_length_m(const Script& script) {
  double length = 0.0;
  for (const Command& command : script.commands) length += least_length_m(command, script.defaults);
  return length;
}

// The samples of a path of length l_m on the grid l = i * step: the grid points before the end
// (one within 1e-9 step of it is the end) and the end itself.
double samples_up_to(double l_m, double step_m) {
  return std::ceil(l_m / step_m - 1e-9) + 1.0;
}

// Generates script's commands from `first` on into path (which holds those before), from the
// integrator's state at the start of command `first`.
void continue_path(const Script& script, const GenerateOptions& options, std::size_t first,
                   Integrator& integrator, Path& path) {
  const double step_m = path.step_m;
  if (options.checkpoints) options.checkpoints->at_command.resize(first);
  for (std::size_t i = first; i < script.commands.size(); ++i) {
    const Command& command = script.commands[i];
    const Cursor& at = integrator.cursor();
    if (options.checkpoints) {
      options.checkpoints->at_command.push_back({at, integrator.grid_index(), std::nullopt});
    }
    CommandStart command_start;
    command_start.state = {at.q_NF, at.filter};
    command_start.omega_before_1pm =
        path.commands.empty() ? script.defaults.omega_n_1pm : path.commands.back().omega_n_1pm;
    command_start.l_m = at.l_m;
    command_start.settled_start = i != 0 || !script.start.settled ? SettledStart::no
                                  : script.closed || script.commands.size() == 1
                                      ? SettledStart::steady
                                      : SettledStart::exact_end;
    command_start.ends_path = i + 1 == script.commands.size();
    command_start.step_scale = options.resolve_step_scale;
    command_start.max_length_m = (static_cast<double>(options.max_samples) - 1.0) * step_m - at.l_m;
    if (options.hints && !options.cache && i < options.hints->at_command.size() &&
        options.hints->at_command[i].hint) {
      command_start.hint = &*options.hints->at_command[i].hint;
    }
    // (The count is the path's up to this command's end, where it first exceeds the limit.)
    const auto refuse_beyond = [&](double l_end, const char* how_many) {
      const double samples_needed = samples_up_to(l_end, step_m);
      if (samples_needed > static_cast<double>(options.max_samples)) {
        throw InputError(command.where,
                         fmt::format("by the end of this command the path would need {}{:.4g} "
                                     "samples at step {} m, more than the limit of {}; expected a "
                                     "larger step_m or a shorter path",
                                     how_many, samples_needed, step_m, options.max_samples));
      }
    };
    refuse_beyond(at.l_m + least_length_m(command, script.defaults), "at least ");  // unsolved
    const ResolvedCommand resolved =
        options.cache ? options.cache->resolve(command, script.defaults, command_start)
                      : resolve_command(command, script.defaults, command_start);
    if (options.checkpoints) options.checkpoints->at_command.back().hint = resolved.hint;
    const double l_end = at.l_m + resolved.length_m();
    refuse_beyond(l_end, "");
    path.commands.push_back({command_name(command.kind), at.l_m, l_end, resolved.kmax_1pm,
                             resolved.omega_n_1pm, command.where, resolved.turn_rad});
    integrator.hand_over(command_start.omega_before_1pm, resolved.omega_n_1pm);
    if (resolved.settled_state) integrator.set_filter(*resolved.settled_state);
    for (const Segment& segment : resolved.segments) {
      integrator.run(segment, resolved.omega_n_1pm, static_cast<int>(i));
    }
  }
  integrator.finish();
  if (options.checkpoints) options.checkpoints->at_end = integrator.cursor();
}

// Gives path the script's name and closedness and the sampling step.
void name_path(Path& path, const Script& script, double step_m) {
  path.name = script.name;
  path.closed = script.closed;
  path.step_m = step_m;
}

// Makes path an empty path of the script (no samples, no commands), its samples reserved for
// the length known beforehand; memory it holds already is kept (a solver's next trial path).
void reset_path(Path& path, const Script& script, double step_m, const GenerateOptions& options) {
  name_path(path, script, step_m);
  path.samples.clear();
  path.commands.clear();
  const double known_samples = samples_up_to(known_length_m(script), step_m);
  if (known_samples <= static_cast<double>(options.max_samples) &&
      static_cast<double>(path.samples.capacity()) < known_samples) {
    path.samples.reserve(static_cast<std::size_t>(known_samples));
    // Every sample known beforehand will be written.
    prefault_large_buffer(path.samples.data(), path.samples.capacity() * sizeof(PathSample));
  }
}

// Generates the whole script from its start pose into path (its commands, its step) and out.
void generate_from_start(const Script& script, const GenerateOptions& options, Path& path,
                         SampleOutput& out) {
  Cursor start;
  start.r_N = script.start.position_m;
  start.q_NF = start_frame(script.start);
  Integrator integrator(start, 0, path.step_m, options.substeps, out);
  continue_path(script, options, 0, integrator, path);
}

// Runs generate(path, out) with the samples handed to sink in chunks of chunk_samples, never
// held (path holds the commands, and one chunk of samples at a time); returns the commands.
std::vector<CommandSpan> streamed(const Script& script, const GenerateOptions& options,
                                  const SampleChunkSink& sink, std::size_t chunk_samples,
                                  const std::function<void(Path&, SampleOutput&)>& generate) {
  const std::size_t chunk = std::max<std::size_t>(chunk_samples, 1);
  Path path;
  path.step_m = path_step_m(script, options);
  path.samples.reserve(chunk);
  SampleOutput out(path.samples, &sink, chunk);
  generate(path, out);
  out.flush();
  return path.commands;
}

}  // namespace

double path_step_m(const Script& script, const GenerateOptions& options) {
  const double step_m = options.step_m.value_or(script.defaults.step_m);
  if (!(step_m >= kMinStepM && step_m <= kMaxStepM)) {
    throw InputError(script.where, fmt::format("expected a step within [{:g}, {:g}] m, got {:g} m",
                                               kMinStepM, kMaxStepM, step_m));
  }
  return step_m;
}

Path generate_path(const Script& script, const GenerateOptions& options) {
  Path path;
  regenerate_path(script, options, path);
  return path;
}

void regenerate_path(const Script& script, const GenerateOptions& options, Path& path) {
  reset_path(path, script, path_step_m(script, options), options);
  SampleOutput out(path.samples);
  generate_from_start(script, options, path, out);
}

std::vector<CommandSpan> generate_path_streamed(const Script& script,
                                                const GenerateOptions& options,
                                                const SampleChunkSink& sink,
                                                std::size_t chunk_samples) {
  return streamed(script, options, sink, chunk_samples, [&](Path& path, SampleOutput& out) {
    generate_from_start(script, options, path, out);
  });
}

namespace {

// Whether a script's path can be generated from command `from` on, from a base path and its
// checkpoints (else it is generated from the start).
bool resumes(const Script& script, const Path& base, const PathCheckpoints& base_checkpoints,
             std::size_t from) {
  return from > 0 && from < script.commands.size() && from < base_checkpoints.at_command.size() &&
         from < base.commands.size();
}

// Generates script from command `from` on into path, which holds the samples and commands
// before it (a base path's), from the base's checkpoint there.
void continue_from(const Script& script, const GenerateOptions& options,
                   const PathCheckpoints& base_checkpoints, std::size_t from, Path& path) {
  const PathCheckpoints::At at = base_checkpoints.at_command[from];  // a copy: may be overwritten
  if (options.checkpoints && options.checkpoints != &base_checkpoints) {  // (else kept as they are)
    options.checkpoints->at_command.assign(
        base_checkpoints.at_command.begin(),
        base_checkpoints.at_command.begin() + static_cast<std::ptrdiff_t>(from));
  }
  SampleOutput out(path.samples);
  Integrator integrator(at.state, at.grid_index, path.step_m, options.substeps, out);
  continue_path(script, options, from, integrator, path);
}

}  // namespace

Path generate_path_from(const Script& script, const GenerateOptions& options, const Path& base,
                        const PathCheckpoints& base_checkpoints, std::size_t from) {
  if (!resumes(script, base, base_checkpoints, from)) return generate_path(script, options);
  Path path;
  reset_path(path, script, path_step_m(script, options), options);
  const auto before = static_cast<std::ptrdiff_t>(base_checkpoints.at_command[from].grid_index);
  path.samples.insert(path.samples.end(), base.samples.begin(), base.samples.begin() + before);
  path.commands.assign(base.commands.begin(),
                       base.commands.begin() + static_cast<std::ptrdiff_t>(from));
  continue_from(script, options, base_checkpoints, from, path);
  return path;
}

void regenerate_path_from(const Script& script, const GenerateOptions& options, Path& path,
                          const PathCheckpoints& checkpoints, std::size_t from) {
  if (!resumes(script, path, checkpoints, from) ||
      checkpoints.at_command[from].grid_index > static_cast<long long>(path.samples.size())) {
    return regenerate_path(script, options, path);  // (checkpoints of another path: whole)
  }
  name_path(path, script, path_step_m(script, options));
  path.samples.resize(static_cast<std::size_t>(checkpoints.at_command[from].grid_index));
  path.commands.resize(from);
  continue_from(script, options, checkpoints, from, path);
}

std::vector<CommandSpan> generate_path_streamed_from(const Script& script,
                                                     const GenerateOptions& options,
                                                     const Path& base,
                                                     const PathCheckpoints& base_checkpoints,
                                                     std::size_t from, const SampleChunkSink& sink,
                                                     std::size_t chunk_samples) {
  GenerateOptions unrecorded = options;
  unrecorded.checkpoints = nullptr;
  return streamed(script, unrecorded, sink, chunk_samples, [&](Path& path, SampleOutput& out) {
    if (!resumes(script, base, base_checkpoints, from)) {
      generate_from_start(script, unrecorded, path, out);
      return;
    }
    const PathCheckpoints::At& at = base_checkpoints.at_command[from];
    path.commands.assign(base.commands.begin(),
                         base.commands.begin() + static_cast<std::ptrdiff_t>(from));
    Integrator integrator(at.state, at.grid_index, path.step_m, options.substeps, out);
    continue_path(script, unrecorded, from, integrator, path);
  });
}

PathSample generate_path_end_from(const Script& script, const GenerateOptions& options,
                                  const Path& base, const PathCheckpoints& base_checkpoints,
                                  std::size_t from) {
  PathSample last;
  generate_path_streamed_from(
      script, options, base, base_checkpoints, from,
      [&last](std::span<const PathSample> chunk) { last = chunk.back(); }, 1024);
  return last;  // (the integrator's finish() records a final sample)
}

}  // namespace qpath
