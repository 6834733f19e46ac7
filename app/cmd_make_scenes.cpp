// parallax make-scenes: regenerates the built-in procedural scenes, or writes seeded random
// scenes for sweeps (--random SEED... --kind indoor|outdoor).

#include <cstdio>

#include "app/app_context.h"
#include "drivers/sim/procedural_scenes.h"
#include "drivers/sim/random_scenes.h"

namespace parallax::app {

void addMakeScenesCommand(CLI::App& app) {
  struct Options {
    std::string out;
    std::vector<std::uint64_t> seeds;
    std::string kind;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "make-scenes", "Regenerate the built-in scenes into DIR/<name>/, or with --random write seeded random scenes into "
                     "DIR/<kind>-<seed>/");
  cmd->add_option("--out", o->out, "Folder to write the scenes into (e.g. resources/scenes)")->required();
  auto* random = cmd->add_option("--random", o->seeds, "Seeds of random scenes to write (one or more) instead of the built-in ones");
  std::vector<std::string> kinds;
  for (const auto& [name, kind] : sim::kRandomSceneKindNames) kinds.emplace_back(name);
  cmd->add_option("--kind", o->kind, "Kind of the random scenes")->check(CLI::IsMember(kinds))->needs(random);
  random->needs(cmd->get_option("--kind"));
  cmd->callback([o] {
    if (o->seeds.empty()) {
      for (const auto& name : sim::proceduralSceneNames()) {
        sim::writeProceduralScene(name, o->out);
        std::printf("wrote %s/%s\n", o->out.c_str(), name.c_str());
      }
      return;
    }
    sim::RandomSceneKind kind = sim::RandomSceneKind::kIndoor;
    for (const auto& [name, k] : sim::kRandomSceneKindNames)
      if (name == o->kind) kind = k;
    for (const std::uint64_t seed : o->seeds) {
      const auto folder = sim::writeRandomScene(kind, seed, o->out);
      std::printf("wrote %s\n", (folder / "scene.yaml").c_str());
    }
  });
}

}  // namespace parallax::app
