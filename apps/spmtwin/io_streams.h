// What every subcommand shares: input files (standard input when no path is given), the
// output files' life cycle, and the error guard that turns errors into exit codes:
//   2  bad input (a file, an option, a model, a controller)
//   4  an output could not be written (full disk, no permission, ...)
//   128 + n  stopped by signal n (130: SIGINT, 143: SIGTERM), outputs whole so far
#pragma once

#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "io/input_error.h"
#include "io/input_file.h"
#include "io/output_file.h"
#include "io/stop_request.h"

namespace spmtwin::app {

inline constexpr int kExitBadInput = 2;
inline constexpr int kExitOutputError = 4;

// An input file, or standard input for "" or "-".
class InputStream {
 public:
  explicit InputStream(const std::string& path) {
    if (path.empty() || path == "-") {
      name_ = "<stdin>";
      return;
    }
    name_ = path;
    file_ = io::OpenInputFile(path, "a CSV table");
  }
  std::istream& stream() { return file_.is_open() ? static_cast<std::istream&>(file_) : std::cin; }
  const std::string& name() const { return name_; }

 private:
  std::ifstream file_;
  std::string name_;
};

// Refuses an output path that names one of the run's input files (the same file, through
// any path or link): writing it would replace the data being read. "" and "-" are the
// standard streams.
// `option` names the output in the message.
inline void RefuseOutputOverInputs(const std::string& out, const std::vector<std::string>& inputs,
                                   const std::string& option = "--out") {
  if (out.empty() || out == "-") return;
  for (const std::string& in : inputs) {
    if (in.empty() || in == "-") continue;
    std::error_code error;
    if (std::filesystem::equivalent(out, in, error)) {
      throw io::InputError(fmt::format(
          "{} {}: that is an input of this run ({}): writing it would replace what is read; "
          "give another output path",
          option, out, in));
    }
  }
}

// Runs `body` writing into `out`, then commits it; when the body fails, what it wrote is
// kept as <out>.partial (the error goes on up).
template <typename Body>
void WriteThenCommit(io::OutputFile& out, Body&& body) {
  try {
    body();
  } catch (...) {
    out.KeepPartial();
    throw;
  }
  out.Commit();
}

// The error of a loop that stopped for SIGINT or SIGTERM (`where`: how far it got).
inline io::Interrupted Interruption(const std::string& where) {
  return io::Interrupted(fmt::format("interrupted by {} {}", io::StopSignalName(), where));
}

// Runs a command body; an error becomes one message on stderr and its exit code.
template <typename Body>
int Guarded(Body&& body) {
  try {
    return body();
  } catch (const io::Interrupted& stop) {
    fmt::print(stderr, "spmtwin: {}\n", stop.what());
    return 128 + io::StopSignal();
  } catch (const io::OutputError& error) {
    fmt::print(stderr, "spmtwin: error: {}\n", error.what());
    return kExitOutputError;
  } catch (const std::exception& error) {
    fmt::print(stderr, "spmtwin: error: {}\n", error.what());
    return kExitBadInput;
  }
}

}  // namespace spmtwin::app
