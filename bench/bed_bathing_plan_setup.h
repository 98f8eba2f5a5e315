// What the bed-bathing plan-run benches share: the bundled bed_bathing scene
// and the four wipe motions learned once for the straight arm at tau 2 (the
// work of `teachbench dmp run --tau 2 --arm straight`, without start-up).
#pragma once

#include "engine/scene/scene.h"
#include "engine/scene/simulation.h"
#include "engine/workflows/bed_bathing/task.h"

namespace tb::bench {

struct BedBathingPlanSetup {
  SceneDesc desc;
  BedBathingPlan plan;
};

inline BedBathingPlanSetup MakeBedBathingPlanSetup() {
  BedBathingPlanSetup s;
  s.desc = LoadScene(ResolveScenePath("bed_bathing"));
  const Simulation probe(s.desc);
  const WipePairsFile pairs = LoadWipePairs(BundledWipePairsPath());
  BedBathingPlanOptions po;
  po.tau_scale = 2.0;
  s.plan = MakeBedBathingPlan(LoadWipeDemo(BundledWipeDemoPath(), pairs),
                              MakeWipeMotions(probe.scene().person(), /*flexed=*/false), po);
  return s;
}

}  // namespace tb::bench
