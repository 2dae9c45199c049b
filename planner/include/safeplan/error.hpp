#pragma once
// The one exception type for bad input (files, command-line values). Its message is a
// single line: "<source>[:<line>]: <field>: <what is wrong>", ready to print as is.
#include <stdexcept>
#include <string>

namespace safeplan {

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

}  // namespace safeplan
