#pragma once
// The exception types for bad input. InputError: a file or a command-line value, its
// message a single line (printableLine() of each part) "<source>[:<line>]: <field>: <what is wrong>", ready to print as
// is. SettingError: a library setting out of its range, named as the library knows it
// (e.g. "time"); each front end says where the setting came from (the command line's
// main() prints "command line: --time: ...").
#include <stdexcept>
#include <string>
#include <string_view>

namespace safeplan {

/// `text` made safe to print as (part of) one line: control characters (a newline in a YAML
/// key or a URDF attribute) and bytes that are not valid UTF-8 are written as \n, \t, \r or
/// \xNN. Text without either is returned unchanged, so applying it twice changes nothing
/// (issue 13, item 16).
std::string printableLine(std::string_view text);

/// A number as a message shows it: six significant digits, an exponent where one is shorter
/// ("0.01", "1.79769e+308", "nan"). std::to_string writes fixed notation, "0.010000" and
/// 309 digits for the largest double (issue 13, item 18).
std::string numberText(double value);

class InputError : public std::runtime_error {
 public:
  /// `source` names the file (or "command line"); `line` is 1-based, 0 when unknown;
  /// `field` names the element, key or option at fault (may be empty).
  InputError(std::string source, int line, std::string field, const std::string& message);

  const std::string& source() const { return source_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }

 private:
  std::string source_;
  int line_ = 0;
  std::string field_;
};

/// Where a value of an input file came from, kept for errors found after the file was read
/// (e.g. a start configuration the planner's model finds in collision).
struct InputLocation {
  std::string source;  ///< file path
  int line = 0;        ///< 1-based, 0 when unknown
  std::string field;   ///< dotted field path

  [[noreturn]] void fail(const std::string& message) const { throw InputError(source, line, field, message); }
};

class SettingError : public std::invalid_argument {
 public:
  SettingError(std::string setting, const std::string& message);
  const std::string& setting() const { return setting_; }
  /// The message without the setting's name.
  const std::string& problem() const { return problem_; }

 private:
  std::string setting_, problem_;
};

}  // namespace safeplan
