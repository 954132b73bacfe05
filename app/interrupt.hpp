// What the command-line program does when it is interrupted (Ctrl-C, SIGTERM, SIGHUP): a thread
// of its own waits for the signal (every other thread has it blocked), removes the temporary
// files and folders not yet renamed into place (engine::remove_tracked_temp_paths), prints what
// was kept, and exits 128 + the signal's number (130 for Ctrl-C). Nothing already written is
// lost, and nothing hidden is left behind for the next run to clean up.
#pragma once

#include <functional>
#include <string>

namespace egompc::app {

// Blocks the signals in this thread (and so in every thread started after it) and starts the
// watcher. Call once, first thing in main().
void install_interrupt_handling();

// A line to print when interrupted ("20 of 30 runs finished and kept; run the same command again
// to resume"), or none (an empty function). Set by the command that knows.
void set_interrupt_note(std::function<std::string()> note);

}  // namespace egompc::app
