#include "mmeloc/app/main.hpp"

#include "mmeloc/config/reader.hpp"

#include <cstdio>
#include <exception>

namespace mmeloc::app {

int run_main(const char* program, const std::function<ExitCode()>& body) {
  try {
    return static_cast<int>(body());
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "%s: configuration error: %s\n", program, e.what());
    return static_cast<int>(ExitCode::kConfigError);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return static_cast<int>(ExitCode::kRuntimeError);
  }
}

}  // namespace mmeloc::app
