#pragma once
// A folder of its own for one test's files (mkdtemp under the system's temporary folder),
// removed when the test ends, so that tests run side by side (ctest -j) never share a file
// name. GALM_KEEP_TEST_FILES=1 keeps the folders, to look at what a failing test wrote.
#include <stdlib.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace galm::testing {

/// A unique temporary folder, deleted with its contents on destruction.
class ScratchDir {
 public:
  /// Makes the folder; `stem` (letters, digits, '_') starts its name, for a reader of /tmp.
  explicit ScratchDir(const std::string& stem = "galm_test") {
    std::string pattern = (std::filesystem::temp_directory_path() / (stem + "_XXXXXX")).string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
    path_ = pattern;
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ~ScratchDir() {
    const char* keep = std::getenv("GALM_KEEP_TEST_FILES");
    if (keep && std::string(keep) == "1") return;
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  /// The folder.
  const std::filesystem::path& path() const { return path_; }
  /// A file name inside the folder, as a string.
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace galm::testing

namespace galm::testing {

/// The test process's own scratch folder (made on first use, removed at exit): ctest runs
/// each test case in its own process, so each case writes into a folder of its own.
inline const ScratchDir& scratch() {
  static const ScratchDir dir("galm_test");
  return dir;
}

}  // namespace galm::testing
