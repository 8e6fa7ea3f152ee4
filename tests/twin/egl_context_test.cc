#include "twin/egl_context.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <memory>
#include <span>
#include <string>
#include <thread>

namespace conchrc::twin {
namespace {

// These tests run headless: scripts/test.sh and CI have no display server. Run them by hand with
// `env -u DISPLAY -u WAYLAND_DISPLAY` to prove it on a desktop.

TEST(EglContextTest, CreatesDesktopOpenGlHeadlessAndIsCurrent) {
  EglContext context;
  EXPECT_TRUE(context.IsCurrent());
  EXPECT_FALSE(context.gl_renderer().empty());
  // Desktop OpenGL: an OpenGL ES context reports "OpenGL ES ..." as its version.
  EXPECT_EQ(context.gl_version().find("OpenGL ES"), std::string::npos) << context.gl_version();
  EXPECT_NE(context.description().find(std::string(ToString(context.route()))), std::string::npos)
      << context.description();
  ::testing::Test::RecordProperty("egl_context", context.description());
}

TEST(EglContextTest, WithoutADisplayServerTheDeviceOrSurfacelessRouteIsUsed) {
  if (std::getenv("DISPLAY") != nullptr || std::getenv("WAYLAND_DISPLAY") != nullptr) {
    GTEST_SKIP() << "a display server is set; run with env -u DISPLAY -u WAYLAND_DISPLAY";
  }
  EglContext context;
  EXPECT_NE(context.route(), EglRoute::kDefaultDisplay) << context.description();
}

TEST(EglContextTest, EachHeadlessRouteWorksOnItsOwnOnMesa) {
  // Mesa (the expected EGL vendor on these machines) offers both headless platforms; each is
  // tried alone so the fallback order is exercised, not only its first step.
  for (EglRoute route : {EglRoute::kDevice, EglRoute::kSurfaceless}) {
    const std::array<EglRoute, 1> only = {route};
    EglContext context(only);
    EXPECT_EQ(context.route(), route);
    EXPECT_TRUE(context.IsCurrent()) << ToString(route);
  }
}

TEST(EglContextTest, FailureNamesEveryRouteTriedAndWhy) {
  if (std::getenv("DISPLAY") != nullptr || std::getenv("WAYLAND_DISPLAY") != nullptr) {
    GTEST_SKIP() << "a display server is set: the default display may work here";
  }
  // Without a display server the default display cannot be initialized.
  const std::array<EglRoute, 1> only_default = {EglRoute::kDefaultDisplay};
  try {
    EglContext context(only_default);
    FAIL() << "expected EglError, got " << context.description();
  } catch (const EglError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("routes tried"), std::string::npos) << message;
    EXPECT_NE(message.find("default display"), std::string::npos) << message;
    EXPECT_NE(message.find("failed"), std::string::npos) << message;
    EXPECT_NE(message.find("DISPLAY"), std::string::npos) << message;
  }
}

TEST(EglContextTest, EmptyRouteListIsInvalid) {
  EXPECT_THROW(EglContext(std::span<const EglRoute>{}), std::invalid_argument);
}

TEST(EglContextTest, TwoContextsCoexistOnOneDisplay) {
  // The display is shared: destroying one context must not terminate it under the other.
  auto first = std::make_unique<EglContext>();
  EglContext second;
  EXPECT_TRUE(second.IsCurrent());
  EXPECT_FALSE(first->IsCurrent());
  first.reset();
  EXPECT_TRUE(second.IsCurrent());
  second.ReleaseCurrent();
  EXPECT_FALSE(second.IsCurrent());
  second.MakeCurrent();
  EXPECT_TRUE(second.IsCurrent());
}

TEST(EglContextTest, ContextMovesBetweenThreadsOnlyWhenReleased) {
  EglContext context;
  bool current_elsewhere_while_held = true;
  std::thread([&] { current_elsewhere_while_held = context.IsCurrent(); }).join();
  EXPECT_FALSE(current_elsewhere_while_held);

  bool refused = false;
  std::thread([&] {
    try {
      context.MakeCurrent();  // still current on the test thread: EGL refuses (EGL_BAD_ACCESS)
    } catch (const EglError&) {
      refused = true;
    }
  }).join();
  EXPECT_TRUE(refused);

  context.ReleaseCurrent();
  bool moved = false;
  std::thread([&] {
    context.MakeCurrent();
    moved = context.IsCurrent();
    context.ReleaseCurrent();
  }).join();
  EXPECT_TRUE(moved);
  context.MakeCurrent();
  EXPECT_TRUE(context.IsCurrent());
}

}  // namespace
}  // namespace conchrc::twin
