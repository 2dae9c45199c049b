#pragma once
// A file written whole or not at all: write to path() (a temporary beside the target), then
// commit() renames it over the target. An AtomicFile destroyed without commit() removes the
// temporary, so a failed or interrupted write never leaves a partial target behind. commit()
// flushes the file, then its folder, to disk around the rename; a writer removes the
// temporaries of its target left by processes killed before their rename.
#include <string>

namespace safeplan {

class AtomicFile {
 public:
  /// `field` names the option or setting that gave the target, for error messages.
  AtomicFile(std::string target, std::string field);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Where to write: ".NAME.tmpPID" in the target's folder.
  const std::string& path() const { return temporary_; }
  const std::string& target() const { return target_; }
  /// Moves the temporary into place; throws InputError naming the target when it cannot.
  void commit();

 private:
  std::string target_, field_, temporary_;
  bool committed_ = false;
};

/// Writes `text` to `target` through an AtomicFile: complete or absent. Throws InputError
/// naming the target and `field` when it cannot.
void writeFileAtomically(const std::string& target, const std::string& text, const std::string& field);

}  // namespace safeplan
