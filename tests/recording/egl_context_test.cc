#include "harness/recording/egl_context.h"

#include <EGL/egl.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "harness/recording/recording_error.h"

namespace sage {
namespace {

// Sets an environment variable for one test and restores the previous value.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    const char* old = getenv(name);
    had_ = old != nullptr;
    if (had_) old_ = old;
    setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (had_) {
      setenv(name_, old_.c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }

 private:
  const char* name_;
  bool had_ = false;
  std::string old_;
};

TEST(EglContext, MakesAHeadlessOpenGlContextAndSaysWhich) {
  EglContext gl;
  EXPECT_TRUE(gl.IsCurrent());
  // "<platform...>: EGL <major>.<minor>, <vendor>, <surface>, <renderer>"
  EXPECT_NE(gl.Description().find("platform"), std::string::npos) << gl.Description();
  EXPECT_NE(gl.Description().find("EGL 1."), std::string::npos) << gl.Description();
  EXPECT_EQ(eglQueryAPI(), static_cast<EGLenum>(EGL_OPENGL_API));
}

TEST(EglContext, DestructorReleasesTheContext) {
  {
    EglContext gl;
    ASSERT_TRUE(gl.IsCurrent());
    ASSERT_NE(eglGetCurrentContext(), EGL_NO_CONTEXT);
  }
  EXPECT_EQ(eglGetCurrentContext(), EGL_NO_CONTEXT);
}

TEST(EglContext, MovesOwnershipAndTheMovedFromObjectRefusesWork) {
  EglContext first;
  const EGLContext handle = eglGetCurrentContext();
  EglContext second(std::move(first));
  EXPECT_TRUE(second.IsCurrent());
  EXPECT_EQ(eglGetCurrentContext(), handle);
  EXPECT_FALSE(first.IsCurrent());  // NOLINT(bugprone-use-after-move): that is the test
  EXPECT_THROW(first.MakeCurrent(), RecordingError);

  EglContext third;  // current now
  EXPECT_TRUE(third.IsCurrent());
  second.MakeCurrent();
  EXPECT_TRUE(second.IsCurrent());
  third = std::move(second);  // releases third's own context, takes second's
  EXPECT_TRUE(third.IsCurrent());
  EXPECT_EQ(eglGetCurrentContext(), handle);
}

TEST(EglContext, TwoContextsCanTakeTurns) {
  EglContext a;
  EglContext b;
  EXPECT_TRUE(b.IsCurrent());
  a.MakeCurrent();
  EXPECT_TRUE(a.IsCurrent());
  EXPECT_FALSE(b.IsCurrent());
}

TEST(EglContext, EnvironmentVariableDisablesEglWithAClearError) {
  ScopedEnv env("SAGE_DISABLE_EGL", "1");
  try {
    EglContext gl;
    FAIL() << "made a context although SAGE_DISABLE_EGL=1";
  } catch (const RecordingError& error) {
    EXPECT_STREQ(error.what(), "EGL: disabled by SAGE_DISABLE_EGL=1");
  }
}

TEST(EglContext, ZeroDoesNotDisable) {
  ScopedEnv env("SAGE_DISABLE_EGL", "0");
  EXPECT_NO_THROW(EglContext gl);
}

// A machine without any EGL driver, as glvnd sees it when pointed at no vendor file: the
// failure names every platform tried. Run in a fresh process, since glvnd loads its vendors
// once per process.
TEST(EglContextDeathTest, NoEglDriverGivesOneLineNamingWhatWasTried) {
  ::testing::FLAGS_gtest_death_test_style = "threadsafe";
  ScopedEnv env("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/egl_vendor.json");
  EXPECT_EXIT(
      {
        try {
          EglContext gl;
        } catch (const RecordingError& error) {
          std::fprintf(stderr, "%s\n", error.what());
          std::exit(0);
        }
        std::exit(1);
      },
      ::testing::ExitedWithCode(0),
      "EGL: no OpenGL context: device platform \\(not supported\\), surfaceless platform "
      "\\(not supported\\)\n");
}

TEST(EglContext, OptionDisablesEglWithAClearError) {
  EglOptions options;
  options.disable = true;
  try {
    EglContext gl(options);
    FAIL() << "made a context although EglOptions::disable";
  } catch (const RecordingError& error) {
    EXPECT_STREQ(error.what(), "EGL: disabled by EglOptions::disable");
  }
}

}  // namespace
}  // namespace sage
