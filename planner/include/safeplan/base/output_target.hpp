#pragma once
// Where a command's output goes, checked before the work (issue 13, items 13 and 14): a
// file, never anything else, or standard output ("-") for the text outputs.
#include <string>

namespace safeplan {

/// The output name that means standard output (PLAN.json, SIM.json, the awareness grid's CSV,
/// an imported scenario, a hull's STL).
inline const std::string kStandardOutput = "-";

inline bool isStandardOutput(const std::string& target) { return target == kStandardOutput; }

/// The one rule of every output: only a regular file is ever replaced. Throws InputError
/// naming `path` and `field` when anything else is there (a device, a FIFO, a folder, a
/// symbolic link: the link itself is looked at, not what it points to). Checked before the
/// work (checkOutputFile) and again at each commit (AtomicFile, FolderOutput).
void refuseToReplaceNonRegular(const std::string& path, const std::string& field);

/// Whether `target` can take a new file, checked before any work so that a bad output costs
/// nothing: its folder exists and a file can be made there (one is made and removed), and
/// what is at `target` now, if anything, is a regular file (a device, a folder, a FIFO or a
/// symbolic link is never replaced). "-" passes where `standard_output_allowed`, else is
/// refused. Throws InputError naming `target` and `field`. A check, not a reservation: the
/// write itself (AtomicFile) still reports what changes in between.
void checkOutputFile(const std::string& target, const std::string& field, bool standard_output_allowed);

/// Writes a text output whole: on standard output for "-" (flushed, InputError when that
/// fails), else through writeFileAtomically().
void writeTextOutput(const std::string& target, const std::string& text, const std::string& field);

}  // namespace safeplan
