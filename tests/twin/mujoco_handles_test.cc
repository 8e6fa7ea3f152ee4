#include "twin/mujoco_handles.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/mujoco_fixture.h"
#include "twin/mujoco_hooks.h"

namespace conchrc::twin {
namespace {

using MujocoHandlesTest = testing::MujocoTest;

constexpr const char* kPendulum = R"(
<mujoco>
  <worldbody>
    <body name="arm" pos="0 0 1">
      <joint name="hinge" type="hinge" axis="0 1 0"/>
      <geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.05"/>
    </body>
  </worldbody>
  <keyframe><key name="home" qpos="0.3"/></keyframe>
</mujoco>)";

TEST_F(MujocoHandlesTest, CompilesInlineModelAndResetsToKeyframe) {
  MjModelPtr model = LoadModelFromString(kPendulum);
  ASSERT_NE(model, nullptr);
  EXPECT_EQ(model->njnt, 1);
  MjDataPtr data = MakeData(*model, 0);
  EXPECT_DOUBLE_EQ(data->qpos[0], 0.3);
}

TEST_F(MujocoHandlesTest, CompileErrorIsInvalidArgumentWithMujocosText) {
  try {
    LoadModelFromString("<mujoco><worldbody><geom type='sphere'/></worldbody></mujoco>",
                        "cell.yaml");
    FAIL() << "expected ModelError";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("cell.yaml"), std::string::npos) << message;
    EXPECT_NE(message.find("size"), std::string::npos) << message;
  }
}

TEST_F(MujocoHandlesTest, AssetsComeFromTheVirtualFileSystem) {
  Vfs vfs;
  vfs.AddFile("main.xml", R"(<mujoco><include file="body.xml"/></mujoco>)");
  vfs.AddFile("body.xml",
              R"(<mujoco><worldbody><geom name="g" type="sphere" size="0.1"/></worldbody>
                 </mujoco>)");
  MjModelPtr model = LoadModel(vfs, "main.xml", "test");
  EXPECT_EQ(mj_name2id(model.get(), mjOBJ_GEOM, "g"), 0);
  EXPECT_THROW(vfs.AddFile("body.xml", "x"), std::logic_error);
}

TEST_F(MujocoHandlesTest, MujocoErrorsThrowInsteadOfExiting) {
  InstallMujocoHooks();
  // mju_error exits the process by default; with the hook it must throw.
  EXPECT_THROW(mju_error("deliberate test error"), MujocoError);
}

TEST_F(MujocoHandlesTest, WarningsAreCountedAndDescribed) {
  MjModelPtr model = LoadModelFromString(kPendulum);
  MjDataPtr data = MakeData(*model);
  EXPECT_EQ(DescribeWarnings(*data), "");
  data->warning[mjWARN_BADQACC].number = 2;
  EXPECT_EQ(DescribeWarnings(*data), "mjWARN_BADQACC x2");
  ClearWarnings(data.get());
  EXPECT_EQ(DescribeWarnings(*data), "");
}

TEST_F(MujocoHandlesTest, NoLogFileIsWrittenInTheWorkingDirectory) {
  SetMujocoWarningSink([](std::string_view) {});
  mju_warning("deliberate test warning");
  EXPECT_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));
  SetMujocoWarningSink(nullptr);
}

}  // namespace
}  // namespace conchrc::twin
