#include "twin/mujoco_handles.h"

#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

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

// The pages of a buffer that hold only zeros leave memory (mincore: not resident), the others
// stay, and everything reads back as it was.
TEST(ReleaseZeroPages, GivesBackZeroPagesAndKeepsTheRest) {
  const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  constexpr std::size_t kPages = 16;
  void* memory =
      mmap(nullptr, kPages * page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(memory, MAP_FAILED);
  auto* bytes = static_cast<unsigned char*>(memory);
  std::memset(bytes, 0, kPages * page);  // all resident, as mj_makeData leaves its buffer
  bytes[3 * page + 17] = 42;
  bytes[9 * page] = 7;
  // from the middle of page 0 to the middle of page 15: pages 1 .. 14 are whole, 3 and 9 not zero
  EXPECT_EQ(ReleaseZeroPages(bytes + page / 2, (kPages - 1) * page), 12 * page);
  std::vector<unsigned char> resident(kPages);
  ASSERT_EQ(mincore(memory, kPages * page, resident.data()), 0);
  for (std::size_t p = 0; p < kPages; ++p) {
    const bool kept = p == 0 || p == 3 || p == 9 || p == 15;
    EXPECT_EQ((resident[p] & 1) != 0, kept) << "page " << p;
  }
  std::size_t nonzero = 0;
  for (std::size_t i = 0; i < kPages * page; ++i) nonzero += bytes[i] != 0;
  EXPECT_EQ(nonzero, 2u);
  EXPECT_EQ(bytes[3 * page + 17], 42);
  EXPECT_EQ(bytes[9 * page], 7);
  munmap(memory, kPages * page);
}

// MakeData gives back its buffer's zero pages; the data then steps exactly as one that kept them.
TEST_F(MujocoHandlesTest, DataWithItsZeroPagesGivenBackStepsTheSame) {
  // rows for 1000 constraints (12 MB of efc arrays), a box that falls onto the floor uses a few
  MjModelPtr model = LoadModelFromString(R"(
<mujoco>
  <size njmax="1000" nconmax="100"/>
  <worldbody>
    <geom type="plane" size="1 1 0.1"/>
    <body pos="0 0 0.3" euler="0.3 0.2 0"><freejoint/><geom type="box" size="0.1 0.1 0.1"/></body>
  </worldbody>
  <keyframe><key name="home" qpos="0 0 0.3 1 0 0 0"/></keyframe>
</mujoco>)");
  MjDataPtr released = MakeData(*model, 0);
  MjDataPtr kept(mj_makeData(model.get()));
  mj_resetDataKeyframe(model.get(), kept.get(), 0);
  mj_forward(model.get(), kept.get());
  for (int i = 0; i < 500; ++i) {
    mj_step(model.get(), released.get());
    mj_step(model.get(), kept.get());
  }
  EXPECT_EQ(std::memcmp(released->buffer, kept->buffer, static_cast<std::size_t>(kept->nbuffer)),
            0);
}

}  // namespace
}  // namespace conchrc::twin
