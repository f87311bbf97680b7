#pragma once
// Turn a script into a sampled path (share/doc/path-generation.md): piecewise desired curvature
// -> critically damped curvature filter (eq 11, exact) -> parallel-transport frame (eq 10) ->
// position (eq 9), both integrated with RK4 on the exact filtered curvature.

#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "qpath/path/command_geometry.hpp"
#include "qpath/path/frame_integration.hpp"
#include "qpath/path/path.hpp"
#include "qpath/path/script.hpp"

namespace qpath {

//! The integrator's state while walking along the path.
struct GeneratorState {
  double l_m = 0.0;  //!< arclength reached [m]
  Eigen::Vector3d r_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d r_rounding = Eigen::Vector3d::Zero();  //!< what the compensated sum of r owes
  Eigen::Quaterniond q_NF = Eigen::Quaterniond::Identity();
  FilterState filter;
};

//! Where generate_path stood at the start of each command, so that a script that differs from
//! one command on can be generated from there (generate_path_from), and at the path's end.
struct PathCheckpoints {
  struct At {
    GeneratorState state;
    long long grid_index = 0;         //!< the next sample's index on the grid l = i * step
    std::optional<ResolveHint> hint;  //!< where the command's Newton ended, if it had one
  };
  std::vector<At> at_command;            //!< one per command
  std::optional<GeneratorState> at_end;  //!< at the last sample (with the filter still running)
};

struct GenerateOptions {
  //! Sample spacing [m]; unset: the script's defaults.step_m.
  std::optional<double> step_m;
  //! Refuse paths with more samples than this (each sample takes 128 bytes).
  std::size_t max_samples = 50'000'000;
  //! Where to remember resolved commands across calls (see ResolveCache); none by default.
  ResolveCache* cache = nullptr;
  //! Steps of the integrations that resolve the commands, relative to the exact ones (see
  //! CommandStart::step_scale): 1, unless a search polishes at 1 afterwards.
  double resolve_step_scale = 1.0;
  //! Split the steps of a sample grid coarser than the path's length scales (kGridStepPerScale in
  //! path_generator.cpp), so that the path does not depend on how densely it is sampled. Off for
  //! a search that wants its coarse grid fast and polishes at the fine one afterwards.
  bool substeps = true;
  //! Where to record the state at the start of every command; none by default.
  PathCheckpoints* checkpoints = nullptr;
  //! A neighbouring path's checkpoints (the same script but for a value or two, e.g. a solver's
  //! probe of its base): each command's Newton starts where that path's ended (CommandStart::
  //! hint). Faster; the path then differs from a cold one in the last bits of the commands that
  //! needed a Newton. Not with the cache (whose results do not depend on hints); none: cold.
  const PathCheckpoints* hints = nullptr;
};

//! The sample spacing of script's path with options: options.step_m, or the script's
//! defaults.step_m [m]. Throws InputError (at the script) unless it is a positive length.
double path_step_m(const Script& script, const GenerateOptions& options = {});

//! Compile a script into a path. Throws InputError (pointing at the command) for geometry that
//! cannot be built, e.g. a turn axis parallel to the direction, or too many samples.
Path generate_path(const Script& script, const GenerateOptions& options = {});

//! generate_path(script, options) into path, in the memory its samples hold already: for a
//! solver's trial paths (memory the process has not touched yet is slow to fault in). If it
//! throws, path holds part of a path.
void regenerate_path(const Script& script, const GenerateOptions& options, Path& path);

//! Where generate_path_streamed hands the samples: the next ones in order.
using SampleChunkSink = std::function<void(std::span<const PathSample>)>;

//! The path of generate_path(script, options), sample for sample, handed to sink in chunks of
//! chunk_samples (the last one shorter) instead of held: its memory does not grow with the
//! path (pathc writing CSV). Returns the path's commands (its samples went to sink).
std::vector<CommandSpan> generate_path_streamed(const Script& script,
                                                const GenerateOptions& options,
                                                const SampleChunkSink& sink,
                                                std::size_t chunk_samples = 16384);

//! The same path as generate_path(script, options), computed from command `from` on only: base
//! is the path of a script whose commands before `from` are script's, generated with the same
//! options and its checkpoints recorded in base_checkpoints. Records script's checkpoints if
//! options ask for them. For solvers that change one command at a time.
Path generate_path_from(const Script& script, const GenerateOptions& options, const Path& base,
                        const PathCheckpoints& base_checkpoints, std::size_t from);

//! generate_path_from(script, options, path, checkpoints, from) in place: path's samples before
//! command `from` are kept, the rest generated again in the memory they held. checkpoints must
//! be path's (else the whole path is generated again); options.checkpoints may be the same
//! object (recorded over), options.hints may not. If it throws, path and *options.checkpoints
//! hold part of a path.
void regenerate_path_from(const Script& script, const GenerateOptions& options, Path& path,
                          const PathCheckpoints& checkpoints, std::size_t from);

//! The samples of generate_path_from(script, options, base, base_checkpoints, from) from command
//! `from` on (all of them where it cannot resume there), handed to sink in chunks as
//! generate_path_streamed does, never held; records no checkpoints. Returns the path's commands.
//! For a fit's trial windows: the path from one command on, exactly as the whole path has it.
std::vector<CommandSpan> generate_path_streamed_from(const Script& script,
                                                     const GenerateOptions& options,
                                                     const Path& base,
                                                     const PathCheckpoints& base_checkpoints,
                                                     std::size_t from, const SampleChunkSink& sink,
                                                     std::size_t chunk_samples = 16384);

//! The last sample of generate_path_from(script, options, base, base_checkpoints, from), without
//! holding the path (streamed; records no checkpoints). For solvers that need the end only.
PathSample generate_path_end_from(const Script& script, const GenerateOptions& options,
                                  const Path& base, const PathCheckpoints& base_checkpoints,
                                  std::size_t from);

}  // namespace qpath
