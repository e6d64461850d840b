#include "uuv/config/default_files.hpp"

#include <filesystem>
#include <fstream>
#include <system_error>

namespace uuv::config {
namespace fs = std::filesystem;

std::string executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return {};
  return exe.parent_path().string();
}

std::string data_dir() {
  const std::string dir = executable_dir();
  if (dir.empty()) return {};
  return (fs::path(dir) / ".." / "share" / "uuv").lexically_normal().string();
}

std::string default_file(const std::string& relative, const std::string& option, std::string& why) {
  const std::string dir = data_dir();
  if (dir.empty()) {
    why = "no " + option +
          " given and the location of this executable is unknown (/proc/self/exe); pass " + option +
          " FILE";
    return {};
  }
  const std::string path = (fs::path(dir) / relative).string();
  std::error_code ec;
  if (fs::is_regular_file(path, ec) && std::ifstream(path).good()) return path;
  why = "no " + option + " given and its default " + path +
        " does not exist (data files are looked up in <exe_dir>/../share/uuv); pass " + option +
        " FILE";
  return {};
}

bool resolve_default(std::string& path, const std::string& relative, const std::string& option,
                     std::string& why) {
  if (path.empty()) path = default_file(relative, option, why);
  return !path.empty();
}

std::string default_file_hint(const std::string& relative) {
  const std::string dir = data_dir();
  return (dir.empty() ? std::string("<exe_dir>/../share/uuv") : dir) + "/" + relative;
}

}  // namespace uuv::config
