#pragma once
// Turn a script into a sampled path (share/doc/path-generation.md): piecewise desired curvature
// -> critically damped curvature filter (eq 11, exact) -> parallel-transport frame (eq 10) ->
// position (eq 9), both integrated with RK4 on the exact filtered curvature.

#include <cstddef>

#include "qpath/command_geometry.hpp"
#include "qpath/path.hpp"
#include "qpath/script.hpp"

namespace qpath {

struct GenerateOptions {
  //! Sample spacing [m]; unset: the script's defaults.step_m.
  std::optional<double> step_m;
  //! Refuse paths with more samples than this (each sample takes about 120 bytes).
  std::size_t max_samples = 50'000'000;
  //! Where to remember resolved commands across calls (see ResolveCache); none by default.
  ResolveCache* cache = nullptr;
  //! Steps of the integrations that resolve the commands, relative to the exact ones (see
  //! CommandStart::step_scale): 1, unless a search polishes at 1 afterwards.
  double resolve_step_scale = 1.0;
};

//! Compile a script into a path. Throws InputError (pointing at the command) for geometry that
//! cannot be built, e.g. a turn axis parallel to the direction, or too many samples.
Path generate_path(const Script& script, const GenerateOptions& options = {});

}  // namespace qpath
