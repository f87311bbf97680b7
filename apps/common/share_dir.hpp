#pragma once
// Where a tool finds qpath's share/ folder (the plot scripts): $QPATH_SHARE_DIR if it is set,
// else share/qpath beside an installed tool (found from the tool's own place, so that an
// installed tree may be moved), else the share/ of the checkout it was built from.

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace qpath::apps {

//! The share folder (see above).
inline std::string share_dir() {
  if (const char* env = std::getenv("QPATH_SHARE_DIR"); env && *env) return env;
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed = self.parent_path() / QPATH_INSTALLED_SHARE_DIR;
    if (std::filesystem::exists(installed / "plot" / "qpath-plot", error)) {
      return installed.lexically_normal().string();
    }
  }
  return QPATH_SOURCE_SHARE_DIR;
}

}  // namespace qpath::apps
