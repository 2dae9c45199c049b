#include "safeplan/base/error.hpp"

namespace safeplan {
namespace {
std::string formatInputError(const std::string& source, int line, const std::string& field,
                             const std::string& message) {
  std::string text = source;
  if (line > 0) {
    text += ':';  // two appends: GCC 12 -O3 reports a false -Wrestrict on ":" + to_string()
    text += std::to_string(line);
  }
  text += ": ";
  if (!field.empty()) text += field + ": ";
  text += message;
  return text;
}
}  // namespace

InputError::InputError(std::string source, int line, std::string field, const std::string& message)
    : std::runtime_error(formatInputError(source, line, field, message)),
      source_(std::move(source)),
      line_(line),
      field_(std::move(field)) {}

SettingError::SettingError(std::string setting, const std::string& message)
    : std::invalid_argument(setting + ": " + message), setting_(std::move(setting)), problem_(message) {}

}  // namespace safeplan
