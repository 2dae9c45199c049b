#pragma once
// The files of a folder output (simulate --frames DIR: frames and a video) written whole or
// not at all (issue 13, item 14): they are written into a temporary folder inside DIR
// (".safeplan.tmpPID"), and commit() moves each into DIR; a FolderOutput destroyed without
// commit() removes the temporary folder and what is in it, so a failure midway (a full disk,
// an error, SIGINT/SIGTERM) leaves no frames behind. Temporary folders of processes killed
// before their commit go when the next FolderOutput of the same DIR starts.
#include <string>

namespace safeplan {

class FolderOutput {
 public:
  /// Creates `folder` when missing, and the temporary folder in it. Throws InputError naming
  /// the folder and `field` when either cannot be made, or `folder` is not a folder.
  FolderOutput(std::string folder, std::string field);
  ~FolderOutput();
  FolderOutput(const FolderOutput&) = delete;
  FolderOutput& operator=(const FolderOutput&) = delete;

  /// Where to write the files.
  const std::string& path() const { return temporary_; }
  const std::string& folder() const { return folder_; }
  /// Moves each file of the temporary folder into the folder, replacing a file of the same
  /// name (only a regular file: anything else there is an InputError, and nothing moves),
  /// then removes the temporary folder. Sub-folders are not expected and not moved.
  void commit();

 private:
  std::string folder_, field_, temporary_;
  bool committed_ = false;
};

}  // namespace safeplan
