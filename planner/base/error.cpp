#include "safeplan/base/error.hpp"

#include <cstdio>

#include "safeplan/base/utf8.hpp"

namespace safeplan {
namespace {

std::string formatInputError(const std::string& raw_source, int line, const std::string& raw_field,
                             const std::string& raw_message) {
  const std::string source = printableLine(raw_source), field = printableLine(raw_field),
                    message = printableLine(raw_message);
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

std::string printableLine(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto b = static_cast<unsigned char>(text[i]);
    const std::size_t n = utf8SequenceLength(text, i);
    if (n > 1 || (n == 1 && b >= 0x20 && b != 0x7F)) {
      out.append(text.substr(i, n));
      i += n;
      continue;
    }
    if (b == '\n') {
      out += "\\n";
    } else if (b == '\t') {
      out += "\\t";
    } else if (b == '\r') {
      out += "\\r";
    } else {
      out += "\\x";
      out += kHex[b >> 4];
      out += kHex[b & 0xF];
    }
    ++i;
  }
  return out;
}

std::string numberText(double value) {
  char text[32];
  const int n = std::snprintf(text, sizeof text, "%g", value);
  return std::string(text, n > 0 ? static_cast<std::size_t>(n) : 0);
}

InputError::InputError(std::string source, int line, std::string field, const std::string& message)
    : std::runtime_error(formatInputError(source, line, field, message)),
      source_(std::move(source)),
      line_(line),
      field_(std::move(field)) {}

SettingError::SettingError(std::string setting, const std::string& message)
    : std::invalid_argument(setting + ": " + message), setting_(std::move(setting)), problem_(message) {}

}  // namespace safeplan
