// The object's radius: found on the lift's model, changed from the radii it was found with (so
// changes do not add up), and a clear error, or nothing, for a body without a cylinder.
#include "dexmpc/core/object_radius.h"

#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"

namespace dexmpc {
namespace {

const std::string kModels = std::string(DEXMPC_SOURCE_DIR) + "/models/";

TEST(ObjectRadius, ChangesAreFromTheRadiiFoundAndLeaveOtherGeoms) {
  const ModelPtr model = LoadModel(kModels + "phantom/planning.xml");
  mjModel* m = model.get();
  const ObjectRadius radius(m, mj_name2id(m, mjOBJ_BODY, "object"), "planning.xml");
  EXPECT_EQ(radius.main_cylinder(), mj_name2id(m, mjOBJ_GEOM, "object_body"));
  EXPECT_EQ(radius.radius(), 0.035);
  EXPECT_EQ(radius.smallest_radius(), 0.035);  // body and side; the lip is 0.043
  const int lip = mj_name2id(m, mjOBJ_GEOM, "object_lip"), tip = mj_name2id(m, mjOBJ_GEOM, "arm0_tip");
  const double tip_radius = m->geom_size[3 * tip];
  radius.Apply(m, 0.002);
  radius.Apply(m, 0.003);
  EXPECT_EQ(m->geom_size[3 * lip], 0.043 + 0.003);
  EXPECT_EQ(m->geom_size[3 * radius.main_cylinder()], 0.035 + 0.003);
  EXPECT_EQ(m->geom_size[3 * tip], tip_radius);
  radius.Apply(m, 0);
  EXPECT_EQ(m->geom_size[3 * lip], 0.043);
}

TEST(ObjectRadius, ABodyWithoutACylinderHasNone) {
  const ModelPtr cartpole = LoadModel(kModels + "cartpole/task.xml");
  const int pole = mj_name2id(cartpole.get(), mjOBJ_BODY, "pole");  // a capsule, no cylinder
  ASSERT_GE(pole, 0);
  EXPECT_FALSE(ObjectRadius::Find(cartpole.get(), pole).has_value());
  EXPECT_FALSE(ObjectRadius::Find(cartpole.get(), -1).has_value());  // no body at all
  const ModelPtr planning = LoadModel(kModels + "phantom/planning.xml");
  const int object = mj_name2id(planning.get(), mjOBJ_BODY, "object");
  const std::optional<ObjectRadius> found = ObjectRadius::Find(planning.get(), object);
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->main_cylinder(), mj_name2id(planning.get(), mjOBJ_GEOM, "object_body"));
  try {
    ObjectRadius radius(cartpole.get(), pole, "cartpole.xml");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cartpole.xml: <body name=\"pole\">: has no cylinder"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace dexmpc
