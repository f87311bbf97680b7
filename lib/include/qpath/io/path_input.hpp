#pragma once
// The path a tool is given: a path script (compiled on the fly) or a path CSV from pathc.

#include <optional>
#include <string>

#include "qpath/path/path.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/path/script.hpp"

namespace qpath {

//! True when text (named file) is a path CSV rather than a script: the name ends in .csv, or
//! the first line is a CSV header whose first column is l_m (quoted or not).
bool looks_like_path_csv(const std::string& file, const std::string& text);

//! Reads file ('-' = standard input) as a path CSV or compiles it as a script (its free values
//! solved, with options; the path is named after the file when the script has no name). Throws
//! InputError.
Path load_path_input(const std::string& file, const GenerateOptions& options = {});

//! A tool's path input, read: a path CSV parsed, or a script not yet compiled (which a tool
//! may generate streamed, generate_path_streamed).
struct PathInput {
  std::optional<Path> path;      //!< a path CSV's path
  std::optional<Script> script;  //!< a script (named after the file when it has no name)
};

//! Reads file ('-' = standard input) as a path CSV or a script. Throws InputError.
PathInput read_path_input(const std::string& file);

//! The input's path: the CSV's, or the script's compiled with options, its free values solved
//! (solved_script) as pathc solves them. Throws InputError for a CSV with options.step_m (its
//! samples are spaced already).
Path path_of(PathInput input, const GenerateOptions& options = {});

}  // namespace qpath
