#include "mmeloc/app/main.hpp"

#include "mmeloc/config/reader.hpp"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace mmeloc::app {

int start_number_from_environment() {
  const char* text = std::getenv(kStartNumberVariable);
  if (text == nullptr) return 1;
  try {
    std::size_t used = 0;
    const int n = std::stoi(text, &used);
    return used == std::string(text).size() && n >= 1 ? n : 1;
  } catch (const std::exception&) {
    return 1;
  }
}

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
