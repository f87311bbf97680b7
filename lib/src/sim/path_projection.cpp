#include "qpath/sim/path_projection.hpp"

#include <algorithm>
#include <cmath>

#include "qpath/rounding.hpp"

namespace qpath::sim {

PathProjector::PathProjector(const Path& path)
    : path_(path),
      count_(path.closed && path.samples.size() > 1 ? path.samples.size() - 1
                                                    : path.samples.size()) {}

std::size_t PathProjector::index_of(double l_m) const {
  if (count_ == 0) return 0;
  // round(l / step) clamped to [0, top], 0 where it is not finite. Clamped before the rounding
  // (the same: top is a whole number), which keeps the conversion in range (UBSan).
  const double q = l_m / path_.step_m;
  if (!(q > 0.0) || !std::isfinite(q)) return 0;
  const double top = static_cast<double>(path_.closed ? count_ * 1024 : count_);
  const auto i = static_cast<std::size_t>(round_half_away(std::min(q, top)));
  if (path_.closed) return i < count_ ? i : i % count_;
  return std::min(i, count_ - 1);
}

std::size_t PathProjector::descend(const Eigen::Vector3d& r_N, std::size_t i) const {
  const auto& s = path_.samples;
  const auto next = [&](std::size_t j, int dir) -> std::size_t {
    if (path_.closed) return dir > 0 ? (j + 1 == count_ ? 0 : j + 1) : (j == 0 ? count_ : j) - 1;
    if (dir > 0) return j + 1 < count_ ? j + 1 : j;
    return j > 0 ? j - 1 : j;
  };
  double best = (s[i].r_N - r_N).squaredNorm();
  for (int dir : {1, -1}) {
    bool moved = false;
    for (std::size_t n = 0; n < count_; ++n) {
      const std::size_t j = next(i, dir);
      const double d = (s[j].r_N - r_N).squaredNorm();
      if (j == i || d >= best) break;
      best = d;
      i = j;
      moved = true;
    }
    if (moved) break;
  }
  return i;
}

Projection PathProjector::refine(const Eigen::Vector3d& r_N, std::size_t i) const {
  const auto& s = path_.samples;
  double best2 = (s[i].r_N - r_N).squaredNorm();  // the best distance squared
  double best_l = s[i].l_m;
  // Chords to both neighbours (on a closed path the chord after the last distinct sample ends in
  // the repeated first sample, which sits at l = length).
  const auto chord = [&](std::size_t a, std::size_t b) {
    const Eigen::Vector3d ab = s[b].r_N - s[a].r_N;
    const double len2 = ab.squaredNorm();
    if (len2 <= 0.0) return;
    const double u = std::clamp((r_N - s[a].r_N).dot(ab) / len2, 0.0, 1.0);
    const double d2 = (s[a].r_N + u * ab - r_N).squaredNorm();
    if (nearer_by_root(d2, best2)) {
      best_l = s[a].l_m + u * (s[b].l_m - s[a].l_m);
      best2 = d2;
    }
  };
  if (i + 1 < s.size()) chord(i, i + 1);
  if (i > 0)
    chord(i - 1, i);
  else if (path_.closed && count_ > 1)
    chord(count_ - 1, count_);
  if (path_.closed && best_l >= path_.length_m()) best_l -= path_.length_m();
  return {best_l, std::sqrt(best2)};
}

Projection PathProjector::project(const Eigen::Vector3d& r_N, double l_hint_m) {
  if (count_ == 0) return {};
  const std::size_t a = descend(r_N, std::min(last_, count_ - 1));
  // A second descent from the hint only when it starts somewhere else (more than 0.5 m away):
  // then the two may end in different local minima and the nearer one wins.
  const std::size_t h = index_of(l_hint_m);
  std::size_t gap = a > h ? a - h : h - a;
  if (path_.closed) gap = std::min(gap, count_ - gap);
  const Projection pa = refine(r_N, a);
  last_ = a;
  if (static_cast<double>(gap) * path_.step_m <= 0.5) return pa;
  const std::size_t b = descend(r_N, h);
  const Projection pb = refine(r_N, b);
  if (pb.distance_m < pa.distance_m) {
    last_ = b;
    return pb;
  }
  return pa;
}

}  // namespace qpath::sim
