#pragma once
// What SIGINT and SIGTERM clean up before the process ends (issue 13, item 15): the
// temporaries of outputs not yet committed (AtomicFile, FolderOutput) and the child
// processes still running (runProgram). Each registers itself while it exists, whether or
// not a front end installs the clean-up; only installInterruptCleanup() acts on them.
#include <string>

#include <sys/types.h>

namespace safeplan {

/// From main(), before any other thread starts: SIGINT and SIGTERM are blocked in the calling
/// thread (so in every thread started after it) and awaited by a thread of its own, which on
/// either removes every registered temporary (files, and folders with what is in them),
/// kills every registered child, prints "interrupted by SIGINT: ..." as one line on stderr and
/// ends the process with status 128 + the signal's number (130, 143), as a shell reports it.
/// Not for a process that handles the signals itself (the batch runner). Once per process.
void installInterruptCleanup();

namespace internal {
// The registry; the owners of temporaries and children call these.
void registerTemporary(const std::string& path, bool folder);
void unregisterTemporary(const std::string& path);
void registerChild(pid_t pid);
void unregisterChild(pid_t pid);
}  // namespace internal

}  // namespace safeplan
