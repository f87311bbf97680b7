// pathc: compile a path script into a sampled, arclength-parameterized C3 path (CSV).
#include <optional>
#include <string>

#include "../common/tool_main.hpp"
#include "qpath/io/path_csv.hpp"
#include "qpath/io/script_yaml.hpp"
#include "qpath/path_generator.hpp"
#include "qpath/path_summary.hpp"

namespace {

struct Options {
  std::string script = "-";
  std::string output = "-";
  std::optional<double> step_m;
  std::size_t max_samples = qpath::GenerateOptions{}.max_samples;
  bool quiet = false;
  bool no_output = false;
};

void setup(CLI::App& app, Options& o) {
  app.description(
      "Compile a path script (YAML turn commands) into a sampled path: desired curvature ->\n"
      "critically damped filter -> parallel-transport frame -> position. Writes one CSV row\n"
      "per sample (l_m, position, q_NF, T, N1, N2, curvatures and their derivatives) and a\n"
      "summary on stderr.\n\n"
      "Examples:\n"
      "  pathc paths/race_track.yaml -o race_track.csv\n"
      "  pathc paths/helix.yaml --step 0.05 | head\n"
      "  cat my.yaml | pathc - > my.csv\n\n"
      "Exit codes: 0 ok, 2 usage or input error (message names file:line:column), "
      "3 internal error.");
  app.add_option("script", o.script, "Path script (YAML); '-' reads standard input")
      ->required();
  app.add_option("-o,--output", o.output,
                 "Write the path CSV here ('-' = standard output, the default). The file is "
                 "written under a temporary name and renamed when complete.");
  app.add_option("--step", o.step_m, "Sample spacing in arclength [m] (default: script's step_m, "
                                     "else 0.01)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-samples", o.max_samples,
                 "Refuse paths with more samples than this (about 120 bytes each in memory)")
      ->capture_default_str();
  app.add_flag("--no-output", o.no_output, "Compile and summarize only; write no CSV");
  app.add_flag("-q,--quiet", o.quiet, "No summary on stderr");
}

int run(const Options& o) {
  const qpath::Script script = qpath::load_script(o.script);
  qpath::GenerateOptions generate;
  generate.step_m = o.step_m;
  generate.max_samples = o.max_samples;
  const qpath::Path path = qpath::generate_path(script, generate);
  if (!o.no_output) {
    qpath::OutputFile out(o.output);
    qpath::write_path_csv(path, out);
    out.commit();
  }
  if (!o.quiet) {
    const std::string name = script.name.empty() ? script.where.file : script.name;
    fmt::print(stderr, "{}", qpath::format_summary(qpath::summarize(path), name));
  }
  return qpath::apps::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"", "pathc"};
  Options options;
  setup(app, options);
  return qpath::apps::tool_main(app, argc, argv, [&] { return run(options); });
}
