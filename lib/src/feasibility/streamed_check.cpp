#include "qpath/feasibility/streamed_check.hpp"

#include <span>

namespace qpath {

StreamedCheck check_streamed(const Script& script, const GenerateOptions& generate,
                             const Vehicle& vehicle, double speed_mps, const CheckOptions& options,
                             const std::function<void(const Requirement&)>& each,
                             std::size_t chunk_samples) {
  require_check_inputs("check", options.margin, speed_mps);
  CheckAccumulator check(vehicle, options);
  const Progression motion{speed_mps, 0.0, 0.0};
  StreamedCheck result;
  Path& outline = result.outline;
  outline.commands = generate_path_streamed(
      script, generate,
      [&](std::span<const PathSample> samples) {
        for (const PathSample& sample : samples) {
          const Requirement& r = check.add(geometry_of(sample), motion);
          if (each) each(r);
        }
        outline.samples.assign(1, samples.back());
      },
      chunk_samples);
  outline.name = script.name;
  outline.closed = script.closed;
  outline.step_m = path_step_m(script, generate);
  result.report = check.finish();
  return result;
}

}  // namespace qpath
