#pragma once
// `parallax gui` (and `parallax` with no subcommand): the desktop app on the built-in
// simulator; `parallax replay LOG.mcap`: the same window on a recorded mission. The only place
// a QApplication is created.

#include <CLI/CLI.hpp>

namespace parallax::app {

/// Registers `gui`; its callback runs the event loop and stores the exit code.
void addGuiCommand(CLI::App& app, int argc, char** argv, int* exit_code);
/// Registers `replay`.
void addReplayCommand(CLI::App& app, int argc, char** argv, int* exit_code);
/// The desktop app with default options (no subcommand given).
int runGuiDefault(int argc, char** argv);

}  // namespace parallax::app
