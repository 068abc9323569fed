// SIGTERM and SIGINT end `interlock` cleanly: the store write in progress finishes, no
// temporary file is left, one line says what is stored where and how to resume, and the exit
// status is 128 + the signal (143 for SIGTERM, 130 for SIGINT).
//
// Design: BlockStopSignals() blocks both signals in the main thread before any other thread
// exists (MPI, OpenMP and --jobs threads inherit the mask), so no thread is ever interrupted in
// the middle of a write. StartStopSignalThread() then starts one thread that sigwait()s for
// them; on a signal it takes StoreWriteMutex() (study/store/store_write_lock.h), which every
// store write holds, so that no write is in progress and none can start; removes the
// temporary files of the open stores, prints the line and _exit()s. Journal records already
// written are in the page cache and survive the exit; results.h5 may be a checkpoint behind,
// which `--resume` (and `report`) handle as after kill -9.
//
// Under mpirun only rank 0 (which owns the store) uses the thread; the worker ranks restore
// the default actions (UnblockStopSignals), so a signal simply ends them.
#pragma once

#include <string>

namespace interlock::cli {

void BlockStopSignals();
void UnblockStopSignals();
void StartStopSignalThread();

// How to continue, for the stop line ("interlock run CONFIG --resume --out DIR"); set by the
// command before it opens a store. Thread-safe.
void SetResumeHint(const std::string& command);

}  // namespace interlock::cli
