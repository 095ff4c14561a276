#include "io/input_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "io/input_error.h"

namespace spmtwin::io {

std::ifstream OpenInputFile(const std::string& path, std::string_view kind) {
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) {
    throw InputError(fmt::format("{}: {}", path,
                                 errno == ENOENT
                                     ? std::string("no such file")
                                     : std::string("cannot read: ") + std::strerror(errno)));
  }
  if (S_ISDIR(info.st_mode)) throw InputError(path + ": is a folder, not a file");
  if (!S_ISREG(info.st_mode) && !S_ISFIFO(info.st_mode)) {
    throw InputError(
        fmt::format("{}: is not a regular file (a device or a socket): expected {}", path, kind));
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw InputError(
        fmt::format("{}: cannot open the file for reading: {}", path, std::strerror(errno)));
  }
  return file;
}

}  // namespace spmtwin::io
