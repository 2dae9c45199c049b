#pragma once
// What a fuzz target may see: the project's bad-input exceptions (the command line turns
// them into one line and exit status 2). Anything else escaping a reader (a yaml-cpp or
// nlohmann exception, std::ios_base::failure, a crash) is a finding: libFuzzer reports the
// uncaught exception as a deadly signal and saves the input.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "safeplan/base/error.hpp"

namespace safeplan::fuzz {

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Runs `read`; the errors a reader is allowed to throw for bad input end the run quietly.
template <class F>
int expectOnlyInputErrors(F&& read) {
  try {
    read();
  } catch (const InputError&) {
  } catch (const SettingError&) {
  } catch (const std::invalid_argument&) {  // a library precondition on an input value (exit 2 too)
  }
  return 0;
}

}  // namespace safeplan::fuzz
