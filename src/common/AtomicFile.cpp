#include "common/AtomicFile.h"

#include <unistd.h>

#include <fstream>

#include <filesystem>
#include <system_error>

#include "common/Error.h"

namespace galm {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(std::string target) : target_(std::move(target)) {
  fs::path dir = fs::path(target_).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throwInput(target_ + ": output folder '" + dir.string() + "' does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throwInput(target_ + ": output folder '" + dir.string() + "' is not writable");
  // Keep the extension last: some writers (Gmsh) choose the format by extension.
  fs::path t(target_);
  // Built by append: GCC 12 warns (-Wrestrict, a false positive) on "." + std::string.
  std::string name(1, '.');
  name.append(t.stem().string()).append(".tmp-").append(std::to_string(::getpid()));
  name.append(t.extension().string());
  temp_ = (dir / name).string();
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) throwInput(target_ + ": cannot rename the finished file into place: " + ec.message());
  committed_ = true;
}

void writeTextAtomically(const std::string& path, const std::string& text) {
  AtomicFile file(path);
  {
    std::ofstream out(file.tempPath());
    out << text;
    if (!out) throwInput(std::string(path).append(": cannot write"));
  }
  file.commit();
}

}  // namespace galm
