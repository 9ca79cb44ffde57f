// The code version that keys result caches: the running test binary's own SHA-256.
#include "common/code_version.h"

#include <gtest/gtest.h>

#include <string>

namespace sage {
namespace {

TEST(CodeVersion, IsTheSha256OfTheRunningBinaryAndStable) {
  const std::string version = ExecutableCodeVersion();
  ASSERT_EQ(version.rfind("sha256:", 0), 0u) << version;
  const std::string hex = version.substr(7);
  EXPECT_EQ(hex.size(), 64u);
  EXPECT_EQ(hex.find_first_not_of("0123456789abcdef"), std::string::npos) << hex;
  EXPECT_EQ(ExecutableCodeVersion(), version);
}

}  // namespace
}  // namespace sage
