// A GoogleTest fixture that turns every MuJoCo warning into a test failure (after MuJoCo's own
// test/fixture.h). Errors already throw through twin::InstallMujocoHooks.
#ifndef CONCHRC_TESTS_MUJOCO_FIXTURE_H_
#define CONCHRC_TESTS_MUJOCO_FIXTURE_H_

#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "twin/mujoco_hooks.h"

namespace conchrc::testing {

class MujocoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    twin::SetMujocoWarningSink(
        [](std::string_view message) { ADD_FAILURE() << "MuJoCo warning: " << message; });
  }
  void TearDown() override { twin::SetMujocoWarningSink(nullptr); }
};

}  // namespace conchrc::testing

#endif  // CONCHRC_TESTS_MUJOCO_FIXTURE_H_
