#pragma once
/// @file
/// Running a program of the build from a test: its exit status, its output in a file.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace mmeloc::test_support {

/// Runs `program args` through the shell with stdout and stderr into `output`; its exit status,
/// or -1 when it did not exit normally.
inline int run_program(const std::string& program, const std::string& args,
                       const std::filesystem::path& output) {
  const std::string cmd = program + " " + args + " > " + output.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The whole text of a file ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace mmeloc::test_support
