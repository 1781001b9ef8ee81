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

/// Environment variable with the how-many-th start of this service a process is (1, 2, ...);
/// mmeloc-launch sets it for every start. A service may decline to ask for yet another restart.
inline constexpr const char* kStartNumberVariable = "MMELOC_START_NUMBER";

/// The start number from the environment: 1 when unset or not a positive integer.
int start_number_from_environment();

/// A line a service writes to its output, followed by a service's label ("A/optimizer"), to ask
/// mmeloc-launch to restart that service (its security handshakes keep stalling with this one).
inline constexpr const char* kRestartPeerLine = "@mmeloc restart-peer ";

/// Runs `body`, mapping exceptions to exit codes: config::ConfigError and CLI errors to
/// kConfigError, any other std::exception to kRuntimeError, each printed as one line naming the
/// program. `body` returns its own exit code.
int run_main(const char* program, const std::function<ExitCode()>& body);

}  // namespace mmeloc::app
