// The object's radius: found on the lift's model, changed from the radii it was found with (so
// changes do not add up), and a clear error, or nothing, for a model without the object.
#include "dexmpc/core/object_radius.h"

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
  const ObjectRadius radius(m, "planning.xml");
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

TEST(ObjectRadius, AModelWithoutTheObjectHasNone) {
  const ModelPtr cartpole = LoadModel(kModels + "cartpole/task.xml");
  EXPECT_FALSE(ObjectRadius::Find(cartpole.get()).has_value());
  EXPECT_TRUE(ObjectRadius::Find(LoadModel(kModels + "phantom/planning.xml").get()).has_value());
  try {
    ObjectRadius radius(cartpole.get(), "cartpole.xml");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cartpole.xml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dexmpc
