#pragma once

// Ctrl-C (SIGINT) and SIGTERM for the whole program, installed first thing in main(), before
// Qt or any plugin (docs/cli.md, "Signals").
//
// A command that can stop cleanly (`run`, `render`) calls setGraceful(): the first signal then
// only raises stopFlag(), which the planning loop and the renderer poll, and the command writes
// truthful outputs (status `interrupted`). A second signal ends the process at once: before it
// does, the handler writes the emergency file the command prepared (armEmergency(): for `run`,
// a metrics.json saying what was on disk when it stopped), with the same temporary-file-and-
// rename as every output, so the run folder is left consistent. Every other command (or `run`
// before setGraceful()) ends at the first signal with the default action.

#include <atomic>
#include <string>

namespace protoplan::app::cli {

/// Installs the handlers (idempotent). Call before anything else in main().
void installSignalHandlers();
/// Raised by the first signal once graceful.
const std::atomic<bool>& stopFlag();
/// The number of the first signal received (SIGINT, SIGTERM), 0 if none.
int stopSignal();
/// From now on the first signal only raises stopFlag(); a signal that came before this call
/// counts as that first one.
void setGraceful();
/// What a second signal writes before ending the process: `content` to `path` (a file in the
/// run folder), atomically; replaces what was armed before. The strings are copied now; the
/// handler only makes system calls.
void armEmergency(const std::string& path, const std::string& content);
/// Nothing to write any more (the final outputs are on disk).
void disarmEmergency();
/// The exit status a second signal ends the process with (run: 3, interrupted).
void setEmergencyExitCode(int code);

}  // namespace protoplan::app::cli
