#pragma once
// A few numbers that describe a path, for the tools' summaries on stderr.

#include <span>
#include <string>

#include "qpath/path/path.hpp"

namespace qpath {

struct PathSummary {
  double length_m = 0.0;
  std::size_t samples = 0;
  std::size_t commands = 0;
  double max_curvature_1pm = 0.0;        //!< max sqrt(k1^2 + k2^2) [1/m]
  double max_curvature_rate_1pm2 = 0.0;  //!< max sqrt(k1'^2 + k2'^2) [1/m^2]
  Eigen::Vector3d end_position_m = Eigen::Vector3d::Zero();
  double end_heading_deg = 0.0;  //!< [deg] in (-180, 180]
  double end_climb_deg = 0.0;    //!< [deg]
  bool closed = false;
  ClosureError closure;  //!< end pose against start pose
};

//! Summary of a path.
PathSummary summarize(const Path& path);

//! The summary of a path whose samples come in chunks (a streamed path, generate_path_streamed),
//! the same as summarize's of the whole path.
class PathSummarizer {
 public:
  //! Takes the next samples, in order.
  void add(std::span<const PathSample> samples);
  //! The summary of the samples added, for a path of these commands.
  PathSummary summary(std::size_t commands, bool closed) const;

 private:
  std::size_t samples_ = 0;
  double max_curvature_1pm_ = 0.0, max_curvature_rate_1pm2_ = 0.0;
  PathSample first_, last_;
};

//! v rounded to `decimals` places, without a minus sign on a value that prints as zero (for
//! messages: "-0.000" reads as an error).
double display_value(double v, int decimals);

//! The summary as a few human-readable lines (each ending in '\n').
std::string format_summary(const PathSummary& summary, const std::string& name);

}  // namespace qpath
