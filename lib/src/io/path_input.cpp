#include "qpath/io/path_input.hpp"

#include <utility>

#include <fmt/format.h>

#include "qpath/io/csv/path_csv.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_solver.hpp"

namespace qpath {

bool looks_like_path_csv(const std::string& file, const std::string& text) {
  if (file.size() >= 4 && file.compare(file.size() - 4, 4, ".csv") == 0) return true;
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return false;
  return text.compare(first, 4, "l_m,") == 0 || text.compare(first, 6, "\"l_m\",") == 0;
}

PathInput read_path_input(const std::string& file) {
  const std::string name = file == "-" ? "<stdin>" : file;
  // A path CSV may be large; anything else is held to the limit of scripts.
  const std::string text = read_text_file(file, [&file](const std::string& head) {
    return looks_like_path_csv(file, head) ? kMaxPathCsvBytes : kMaxTextFileBytes;
  });
  reject_binary_input(text, name);
  PathInput input;
  if (looks_like_path_csv(file, text)) {
    input.path = parse_path_csv(text, name);
  } else {
    input.script = parse_script(text, name);
    if (input.script->name.empty()) input.script->name = name;
  }
  return input;
}

Path path_of(PathInput input, const GenerateOptions& options) {
  if (input.path && options.step_m) {
    throw InputError(
        fmt::format("a step spaces the samples of a script; {} is a path CSV with its own samples",
                    input.path->name));
  }
  if (input.path) return std::move(*input.path);
  return generate_path(solved_script(*input.script, options), options);
}

Path load_path_input(const std::string& file, const GenerateOptions& options) {
  return path_of(read_path_input(file), options);
}

}  // namespace qpath
