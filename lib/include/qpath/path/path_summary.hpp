#pragma once
// A few numbers that describe a path, for the tools' summaries on stderr.

#include <optional>
#include <span>
#include <string>

#include "qpath/path/path.hpp"
#include "qpath/path/path_generator.hpp"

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
  ClosureError closure;    //!< end pose against start pose
  bool ends_meet = false;  //!< the ends meet as a closed path's do (ends_meet, path.hpp)
  //! Where the end direction settles once the curvature filter's remaining lag has been turned,
  //! with no further turning asked for (where a straight after the path would point): what the
  //! commands turn the start direction to. Unset where unknown (a path read from a file) and for
  //! closed paths.
  std::optional<double> settled_heading_deg, settled_climb_deg;
  double turn_to_settle_deg = 0.0;  //!< angle from the end direction to the settled one [deg]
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
  double step_m_ = 0.0;  // the first two samples' spacing
  PathSample first_, last_;
};

//! Adds where the path's end direction settles (settle_frame) to its summary, from the generator's
//! state at the end (PathCheckpoints::at_end) and the last command's omega_n. Not for closed paths,
//! which go on into their start.
void add_settled_end(PathSummary& summary, const GeneratorState& end, double omega_n_1pm);

//! The settled end direction as "heading H deg, climb C deg" to `decimals` places, where the path
//! still has a turn to settle that shows at that many places of a degree; none where it has not
//! or it is unknown.
std::optional<std::string> settled_end_text(const PathSummary& summary, int decimals);

//! v rounded to `decimals` places, without a minus sign on a value that prints as zero (for
//! messages: "-0.000" reads as an error).
double display_value(double v, int decimals);

//! A heading rounded as display_value rounds it, in (-180, 180] (a heading that rounds to -180
//! shows as 180) [deg].
double display_heading(double heading_deg, int decimals);

//! The summary as a few human-readable lines (each ending in '\n').
std::string format_summary(const PathSummary& summary, const std::string& name);

}  // namespace qpath
