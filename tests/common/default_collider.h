// dexmpc's runs plan and simulate the fingertip-lip contacts with the exact sphere-cylinder
// collision by default (experiments/plant_factory.h: UseSphereCylinderCollider). The choice is
// MuJoCo's collision table, process-wide, and a test program is a program of its own: a test that
// includes this installs the default before main, as the command line does before a run.
#pragma once

#include "dexmpc/experiments/plant_factory.h"

namespace dexmpc::testing {

inline const bool kDefaultColliderInstalled = (UseSphereCylinderCollider(PlantOptions{}), true);

}  // namespace dexmpc::testing
