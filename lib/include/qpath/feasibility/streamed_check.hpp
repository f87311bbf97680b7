#pragma once
// The check of a script's path at one constant speed with the path streamed, never held whole
// (pathcheck --speed writing CSV, the design's check after a fit): its memory does not grow with
// the path.

#include <cstddef>
#include <functional>

#include "qpath/feasibility/feasibility.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/path/script.hpp"
#include "qpath/vehicle.hpp"

namespace qpath {

//! What check_streamed gives: the report, and the path without its samples but for the last.
struct StreamedCheck {
  CheckReport report;
  //! The path's name, closedness, step and commands, and its last sample (its length).
  Path outline;
};

//! check_constant_speed(generate_path(script, generate), vehicle, speed_mps, options), the path
//! generated in chunks of chunk_samples; each sample's requirement goes to `each` (if given) as
//! it comes.
StreamedCheck check_streamed(const Script& script, const GenerateOptions& generate,
                             const Vehicle& vehicle, double speed_mps, const CheckOptions& options,
                             const std::function<void(const Requirement&)>& each = {},
                             std::size_t chunk_samples = 16384);

}  // namespace qpath
