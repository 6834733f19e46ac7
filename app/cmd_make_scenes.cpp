// parallax make-scenes: regenerates the built-in procedural scenes.

#include <cstdio>

#include "app/app_context.h"
#include "drivers/sim/procedural_scenes.h"

namespace parallax::app {

void addMakeScenesCommand(CLI::App& app) {
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("make-scenes", "Regenerate the built-in scenes (developers)");
  cmd->add_option("--out", *out, "Folder to write the scenes into (e.g. resources/scenes)")->required();
  cmd->callback([out] {
    for (const auto& name : sim::proceduralSceneNames()) {
      sim::writeProceduralScene(name, *out);
      std::printf("wrote %s/%s\n", out->c_str(), name.c_str());
    }
  });
}

}  // namespace parallax::app
