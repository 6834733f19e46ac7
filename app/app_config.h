#pragma once
// The whole configuration of a `parallax` run, as one strict parameter tree. Grows with the
// modules: each adds its group here.

#include "core/common/params.h"
#include "core/exploration/exploration_map.h"
#include "drivers/sim/sim_world.h"

namespace parallax::app {

struct AppConfig {
  sim::SimParams sim;
  exploration::ExplorationMapParams exploration;

  void visit(ParamVisitor& v) {
    visitGroup(v, "sim", sim);
    visitGroup(v, "exploration", exploration);
  }
  void validate() const {
    validateGroup("sim", sim);
    validateGroup("exploration", exploration);
  }
};

}  // namespace parallax::app
