#include "qpath/path/frame_integration.hpp"

#include <algorithm>
#include <cmath>

namespace qpath {

namespace {

// Below this the transient's remaining rotation is beneath double precision [rad].
constexpr double kSettledArea = 1e-17;
// A transient longer than this many 1/omega_n has decayed below kSettledArea (e^-45 * 46).
constexpr double kSettleLengths = 45.0;
// Below this a transient's remaining rotation can be applied as one rotation: the commutator it
// leaves out is of second order, below 1e-13 rad [rad].
constexpr double kSmallTail = 3e-7;
// Steps are at most this fraction of the shortest length scale (1/omega_n, 1/|k|, 1/rate), which
// keeps RK4's rotation error near 1e-12 rad per radian turned.
constexpr double kStepPerScale = 0.01;
// And at most this long [m].
constexpr double kMaxStep_m = 0.01;
// In a decaying transient's tail steps grow up to this many times (settle_frame).
constexpr double kLongestTailStep = 8.0;

}  // namespace

double fastest_scale(const Segment& segment, const FilterState& filter, double omega) {
  const DesiredCurvature& kd = segment.kd;
  double scale = std::max({omega, std::abs(kd.rate_1pm),
                           std::abs(kd.offset) + std::abs(kd.slope) * segment.length_m +
                               std::abs(kd.phasor) * std::abs(filter_gain(omega, kd.rate_1pm)) +
                               std::abs(filter.k())});
  for (const Transient& t : filter.inherited) scale = std::max(scale, t.omega_n_1pm);
  return scale;
}

namespace {

// Size of a transient as the rotation it still has to give [rad].
double transient_size(const CurvatureState& x, double omega) {
  return std::abs(x.k) / omega + std::abs(x.dk) / (omega * omega);
}

// Whether a transient is below `area`: transient_size, with its hypot only where the cheap
// lower bound max(|re|, |im|) <= |z| leaves the question open (the same answer, bit for bit).
bool settled(const CurvatureState& x, double omega, double area) {
  const auto lower = [](Complex z) { return std::max(std::abs(z.real()), std::abs(z.imag())); };
  if (lower(x.k) / omega + lower(x.dk) / (omega * omega) >= area) return false;
  return transient_size(x, omega) < area;
}

// The part of a transient across the unit complex direction, as a rotation [rad].
double off_direction(const CurvatureState& x, double omega, Complex direction) {
  return std::abs((x.k * std::conj(direction)).imag()) / omega +
         std::abs((x.dk * std::conj(direction)).imag()) / (omega * omega);
}

}  // namespace

bool is_constant(const DesiredCurvature& kd) {
  return kd.slope == Complex(0.0, 0.0) && kd.phasor == Complex(0.0, 0.0);
}

bool settled_on(const FilterState& filter, Complex k_desired, double omega_n_1pm, double area_rad) {
  return filter.inherited.empty() &&
         settled({filter.active.k - k_desired, filter.active.dk}, omega_n_1pm, area_rad);
}

Complex FilterState::k() const {
  Complex total = active.k;
  for (const Transient& t : inherited) total += t.x.k;
  return total;
}

Complex FilterState::dk() const {
  Complex total = active.dk;
  for (const Transient& t : inherited) total += t.x.dk;
  return total;
}

Complex FilterState::ddk(Complex k_desired, double omega_n_1pm) const {
  Complex total = curvature_second_derivative(active, k_desired, omega_n_1pm);
  for (const Transient& t : inherited) {
    total += curvature_second_derivative(t.x, 0.0, t.omega_n_1pm);
  }
  return total;
}

FilterState hand_over(FilterState filter, double omega_before, double omega_new) {
  std::erase_if(filter.inherited, [](const Transient& t) {
    return transient_size(t.x, t.omega_n_1pm) < kSettledArea;
  });
  if (omega_new == omega_before) return filter;
  if (transient_size(filter.active, omega_before) >= kSettledArea) {
    filter.inherited.push_back({filter.active, omega_before});
  }
  filter.active = {};
  return filter;
}

std::vector<FilterStep> inherited_half_steps(const FilterState& filter, double ds_m) {
  std::vector<FilterStep> steps;
  for (const Transient& t : filter.inherited) steps.emplace_back(t.omega_n_1pm, 0.5 * ds_m);
  return steps;
}

Complex advance_inherited(FilterState& filter, const std::vector<FilterStep>& half_steps,
                          Complex middle_k) {
  const DesiredCurvature none;
  for (std::size_t j = 0; j < filter.inherited.size(); ++j) {
    CurvatureState& x = filter.inherited[j].x;
    const CurvatureState middle = half_steps[j].advance(x, none, 0.0);
    middle_k += middle.k;
    x = half_steps[j].advance(middle, none, 0.0);
  }
  return middle_k;
}

Complex pending_area(const CurvatureState& x, double omega_n_1pm) {
  return (x.dk + 2.0 * omega_n_1pm * x.k) / (omega_n_1pm * omega_n_1pm);
}

Complex pending_area(const FilterState& filter, double omega_n_1pm) {
  Complex total = pending_area(filter.active, omega_n_1pm);
  for (const Transient& t : filter.inherited) total += pending_area(t.x, t.omega_n_1pm);
  return total;
}

double out_of_plane(const FilterState& filter, double omega, Complex direction) {
  double total = off_direction(filter.active, omega, direction);
  for (const Transient& t : filter.inherited) total += off_direction(t.x, t.omega_n_1pm, direction);
  return total;
}

Eigen::Quaterniond rotate_by_constant_curvature(const Eigen::Quaterniond& q_NF, Complex k,
                                                double s_m) {
  const double magnitude = std::abs(k);
  if (magnitude == 0.0 || s_m == 0.0) return q_NF;
  const Eigen::Vector3d axis_F(0.0, -k.imag() / magnitude, k.real() / magnitude);
  return (q_NF * Eigen::Quaterniond(Eigen::AngleAxisd(magnitude * s_m, axis_F))).normalized();
}

FrameState integrate_frame(FrameState x, const std::vector<Segment>& segments, double omega,
                           double step_scale) {
  for (const Segment& segment : segments) {
    if (!(segment.length_m > 0.0)) continue;
    FilterState& f = x.filter;
    const double h =
        step_scale * std::min(kMaxStep_m, kStepPerScale / fastest_scale(segment, f, omega));
    const auto steps = static_cast<long long>(std::ceil(segment.length_m / h));
    const double ds = segment.length_m / static_cast<double>(steps);
    const FilterStep half(omega, 0.5 * ds);
    const std::vector<FilterStep> inherited_half = inherited_half_steps(f, ds);
    const bool constant = is_constant(segment.kd);
    const SteadyResponse steady(segment.kd, omega);
    CurvatureState p_start = steady.at(0.0);
    double s = 0.0;
    for (long long i = 0; i < steps; ++i) {
      if (constant && settled_on(f, segment.kd.offset, omega, kSettledArea)) {
        // Settled on a constant input: the rest is a rotation about a fixed axis.
        x.q_NF = rotate_by_constant_curvature(x.q_NF, segment.kd.offset, segment.length_m - s);
        f.active = {segment.kd.offset, 0.0};
        break;
      }
      const Complex k0 = f.k();
      const double s_next = static_cast<double>(i + 1) * ds;
      const CurvatureState p_middle = steady.at(0.5 * (s + s_next));
      const CurvatureState p_end = steady.at(s_next);
      const CurvatureState middle = half.advance(f.active, p_start, p_middle);
      f.active = half.advance(middle, p_middle, p_end);
      p_start = p_end;
      const Complex km = advance_inherited(f, inherited_half, middle.k);
      x.q_NF = frame_rk4_step(x.q_NF, k0, km, f.k(), ds);
      s = s_next;
    }
  }
  return x;
}

FrameState settle_frame(const FrameState& x, double omega, double step_scale) {
  const Complex area = pending_area(x.filter, omega);
  // The transients (A + B s) e^(-w s) stay in one plane when all their k and k' are parallel.
  const Complex direction = std::abs(area) > 0.0 ? area / std::abs(area) : Complex(1.0, 0.0);
  double slowest = omega;
  for (const Transient& t : x.filter.inherited) slowest = std::min(slowest, t.omega_n_1pm);
  if (out_of_plane(x.filter, omega, direction) < kSettledArea) {
    return {rotate_by_constant_curvature(x.q_NF, area, 1.0), {}};
  }
  // Integrate until the transients are small, then give the rest as one rotation: what that
  // leaves out is of second order in the rest (below 1e-13 rad).
  const auto size_of = [omega](const FrameState& f) {
    double size = transient_size(f.filter.active, omega);
    for (const Transient& t : f.filter.inherited) size += transient_size(t.x, t.omega_n_1pm);
    return size;
  };
  FrameState settled = x;
  const double chunk_m = 2.0 / slowest;
  const double first_size = size_of(x);
  double size = first_size;
  for (double s = 0.0; s < kSettleLengths / slowest; s += chunk_m) {
    // RK4's error in a step grows as h^5 times the curvature, which falls with the transient:
    // as it decays the steps may grow by the fifth root of the decay for the same error per
    // step (at most kLongestTailStep times).
    const double longer = std::clamp(std::pow(first_size / size, 0.2), 1.0, kLongestTailStep);
    settled = integrate_frame(settled, {{{}, chunk_m}}, omega, step_scale * longer);
    size = size_of(settled);
    if (size < kSmallTail) break;
  }
  return {rotate_by_constant_curvature(settled.q_NF, pending_area(settled.filter, omega), 1.0), {}};
}

}  // namespace qpath
