// How `interlock` reports a StoreError: one line, and the exit status that says whose problem
// it is. A StoreIoError (the file system refused: full disk, read-only file system, no
// permission, a failed read) is a run failure, exit status 1, with what to do about it. Any
// other StoreError is about what the user asked for (a directory that already holds a store,
// without --resume or --force; another study's store; a damaged or foreign file): bad input,
// exit status 2.
#pragma once

#include <string>

#include "study/store/result_store.h"

namespace interlock::cli {

// Prints "error: ..." to stderr and returns the exit status. `resume_command` is how to
// continue the study once the problem is fixed ("interlock run CONFIG --resume ..."; "" if
// there is nothing to resume, as for `report`).
int ReportStoreError(const StoreError& error, const std::string& resume_command);

}  // namespace interlock::cli
