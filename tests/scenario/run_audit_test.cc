// The end-of-run audit (app/scenario/run_audit.h): where each object really is.
#include "app/scenario/run_audit.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "control/attachment.h"
#include "twin/cell.h"
#include "twin/mujoco_handles.h"
#include "twin/yaml_reader.h"

namespace conchrc::app {
namespace {

struct Final {
  std::string where, why;
};

// Puts object `index`'s free joint at `position` (upright).
void Place(const twin::Cell& cell, mjData* data, int index, double x, double y, double z) {
  const int joint = cell.objects()[static_cast<std::size_t>(index)].joint;
  double* q = data->qpos + cell.model().jnt_qposadr[joint];
  q[0] = x;
  q[1] = y;
  q[2] = z;
  q[3] = 1;
  q[4] = q[5] = q[6] = 0;
}

TEST(RunAuditTest, SaysWhereEachObjectReallyIs) {
  twin::CellConfig config = twin::LoadCellConfig(twin::DefaultCellPath());
  twin::ApplyOverride(&config, "objects.labels=FAULTY,NON_FAULTY,NA,NA,FAULTY,NA");
  const twin::Cell cell = twin::Cell::Build(config);
  // the welds live in the model (MuJoCo 2.2.2): a copy the test may switch
  twin::MjModelPtr owned(mj_copyModel(nullptr, &cell.model()));
  ASSERT_NE(owned, nullptr);
  mjModel* model = owned.get();
  twin::MjDataPtr data = cell.MakeHomeData();
  Place(cell, data.get(), 0, 0.45, 0.78, 0.05);   // in the non-faulty box: wrong for a faulty one
  Place(cell, data.get(), 2, 3.0, 2.5, 0.02);     // lying on the floor
  Place(cell, data.get(), 3, 0.8, 0.0, 0.80);     // standing on the table
  Place(cell, data.get(), 5, 2.24, 1.48, 0.144);  // dropped onto the youBot's base (seed 1022)
  mj_forward(model, data.get());
  // object 1 in Baxter's right gripper, object 4 in the operator's right hand, wherever they are
  ASSERT_TRUE(control::Attach(model, *data, cell.WeldId("right_gripper_site", 1)));
  ASSERT_TRUE(control::Attach(model, *data, cell.WeldId("operator_right_hand_site", 4)));

  EXPECT_EQ(Holder(cell, *model, 1), "baxter_right");
  EXPECT_EQ(Holder(cell, *model, 4), "operator");
  EXPECT_EQ(Holder(cell, *model, 0), "");

  std::vector<Final> finals;
  const std::vector<std::string> wrong =
      AuditObjects(cell, *model, *data, [&](const std::string& type, nlohmann::json fields) {
        ASSERT_EQ(type, "object_final");
        finals.push_back({fields["where"], fields["why"]});
      });
  ASSERT_EQ(finals.size(), 6u);
  // every one is wrong somehow (na objects too: on the floor, the table or the youBot is no box),
  // and the run's reason names each by index with its why
  ASSERT_EQ(wrong.size(), 6u);
  for (std::size_t i = 0; i < wrong.size(); ++i) {
    EXPECT_EQ(wrong[i], "object " + std::to_string(i) + " " + finals[i].why);
  }
  EXPECT_EQ(finals[0].where, "non_faulty_box");
  EXPECT_EQ(finals[0].why, "in the wrong box");
  EXPECT_EQ(finals[1].where, "baxter_right");
  EXPECT_NE(finals[1].why.find("held by baxter_right's gripper"), std::string::npos)
      << finals[1].why;
  EXPECT_EQ(finals[2].where, "floor");
  EXPECT_NE(finals[2].why.find("(at 3.000, 2.500, 0.020"), std::string::npos) << finals[2].why;
  EXPECT_EQ(finals[3].where, "table");
  EXPECT_EQ(finals[4].where, "operator");
  EXPECT_NE(finals[4].why.find("operator's hand"), std::string::npos) << finals[4].why;
  EXPECT_EQ(finals[5].where, "elsewhere");

  // released, object 1 is nobody's
  ASSERT_TRUE(control::DetachObject(model, cell.objects()[1].body) == 1);
  EXPECT_EQ(Holder(cell, *model, 1), "");
}

}  // namespace
}  // namespace conchrc::app
