// parallax: ground control station for perception-aware exploration with consumer drones.
// With no subcommand it opens the desktop app (when built with the GUI); the subcommands run
// headless and never create a widget.

#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <exception>

#include "app/app_context.h"
#ifdef PARALLAX_WITH_GUI
#include "app/gui/gui_command.h"
#endif
#include "core/common/allocator.h"
#include "core/common/errors.h"

int main(int argc, char** argv) {
  parallax::keepLargeAllocationsInHeap();
  // A file that reaches the size limit (ulimit -f) fails its write, which names the file,
  // instead of killing the process with the record unwritten.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"Parallax: perception-aware exploration for consumer-grade UAVs"};
  app.require_subcommand(0, 1);
  app.fallthrough(false);
  parallax::app::addRenderCommand(app);
  parallax::app::addPairCommand(app);
  parallax::app::addFlyCommand(app);
  parallax::app::addFrontiersCommand(app);
  parallax::app::addRunCommand(app);
  parallax::app::addExperimentsCommand(app);
  parallax::app::addExportCommand(app);
  parallax::app::addMakeScenesCommand(app);
  int gui_exit = 0;
#ifdef PARALLAX_WITH_GUI
  parallax::app::addGuiCommand(app, argc, argv, &gui_exit);
  parallax::app::addReplayCommand(app, argc, argv, &gui_exit);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;  // usage errors: wrong option, missing value
  } catch (const parallax::InputError& e) {
    std::fprintf(stderr, "parallax: error: %s\n", e.what());
    return 1;
  } catch (const parallax::app::Interrupted& e) {
    return 128 + e.signal;  // the shell's convention; the outputs are written
  } catch (const std::exception& e) {
    std::fprintf(stderr, "parallax: internal error: %s\n", e.what());
    return 1;
  }
  if (app.get_subcommands().empty()) {
#ifdef PARALLAX_WITH_GUI
    try {
      return parallax::app::runGuiDefault(argc, argv);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "parallax: error: %s\n", e.what());
      return 1;
    }
#else
    std::fprintf(stderr, "%s", app.help().c_str());
    return 0;
#endif
  }
  return gui_exit;
}
