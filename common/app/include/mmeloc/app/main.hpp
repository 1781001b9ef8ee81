#pragma once
// The same main() for every program: typed exit codes, and fail-fast reporting of configuration
// and start-up errors as one clear line on stderr.

#include <functional>

namespace mmeloc::app {

/// Process exit codes shared by every mmE-Loc program.
enum class ExitCode : int {
  kOk = 0,
  kRuntimeError = 1,  ///< failed while running (I/O, DDS entity creation, ...)
  kConfigError = 2,   ///< bad command line or configuration file: fix the input and rerun
  kInputError = 3,    ///< a data file given on the command line cannot be used
  /// A transient failure that a fresh start cures (EX_TEMPFAIL): a DDS security handshake that
  /// never completed. Restart policies (mmeloc-launch, compose on-failure) start it again.
  kRestart = 75,
};

/// Runs `body`, mapping exceptions to exit codes: config::ConfigError and CLI errors to
/// kConfigError, any other std::exception to kRuntimeError, each printed as one line naming the
/// program. `body` returns its own exit code.
int run_main(const char* program, const std::function<ExitCode()>& body);

}  // namespace mmeloc::app
