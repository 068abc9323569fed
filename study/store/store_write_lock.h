// The process-wide lock of store writes, for a clean stop on SIGTERM/SIGINT.
//
// Every ResultStore write (a journal record, a results.h5 checkpoint, the open and its rebuilds)
// holds StoreWriteMutex() while it runs. The signal thread (app/stop_signals.h) takes it
// before it ends the process: the write in progress, if any, finishes first, none starts after,
// and the temporary files (results.h5.tmp, results.journal.tmp) of the stores that are open can
// be removed with nothing writing them.
//
// Global state, because a signal can come at any moment from outside and must find every open
// store; the registry holds only directory names and is guarded by the same mutex.
#pragma once

#include <mutex>
#include <string>
#include <vector>

namespace interlock {

// Recursive: a store write may call another (Append checkpoints; Finish appends, then
// checkpoints).
std::recursive_mutex& StoreWriteMutex();

// The directories of the stores open for writing, in the order they were opened. Call with
// StoreWriteMutex() held.
const std::vector<std::string>& OpenStoreDirectories();
// Called by a store opened for writing, and when it closes (with the mutex held).
void RegisterOpenStore(const std::string& directory);
void UnregisterOpenStore(const std::string& directory);

// Removes DIR/results.h5.tmp and DIR/results.journal.tmp of every open store, ignoring errors.
// Call with StoreWriteMutex() held, just before the process ends.
void RemoveTemporaryFilesOfOpenStores();

}  // namespace interlock
