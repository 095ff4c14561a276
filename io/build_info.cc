#include "io/build_info.h"

#include <cstdint>

#include <fmt/format.h>

namespace spmtwin::io {

std::string Fnv1a64(const std::string& bytes) {
  std::uint64_t hash = 14695981039346656037ULL;  // the FNV-1a 64 offset basis
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 1099511628211ULL;
  }
  return fmt::format("{:016x}", hash);
}

}  // namespace spmtwin::io
