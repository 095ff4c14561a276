// What built this spmtwin: its version, the git commit of the source tree ("+dirty" when the
// tree had changes; "unknown" outside a git checkout) and the compiler. Generated at build
// time (cmake/write_build_info.cmake); `spmtwin --version` prints it and every
// summary.json records it with the MuJoCo version and the scenario file's digest.
#pragma once

#include <string>

namespace spmtwin::io {

struct BuildInfoData {
  std::string version;   // e.g. "0.1.0"
  std::string commit;    // e.g. "90845e3a1b2c" or "90845e3a1b2c+dirty"
  std::string compiler;  // e.g. "GNU 12.2.0"
};

const BuildInfoData& BuildInfo();

// FNV-1a 64-bit digest of `bytes` as 16 hex digits (a fingerprint, not a cryptographic hash).
std::string Fnv1a64(const std::string& bytes);

}  // namespace spmtwin::io
