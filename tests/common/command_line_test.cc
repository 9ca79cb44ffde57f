// The command-line contract shared by every program: --help exits 0, every parser error exits 2
// with one line on stderr that names the program and the option.
#include "common/command_line.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace sage {
namespace {

struct Parsed {
  std::optional<int> status;
  std::string err;
  double duration = -7.0;
};

Parsed Parse(std::vector<const char*> args) {
  CLI::App app{"test program"};
  Parsed p;
  app.add_option("--duration", p.duration, "seconds")->check(PositiveFinite());
  std::string out;
  app.add_option("--out", out, "folder")->required();
  args.insert(args.begin(), "/some/where/sage_example");
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  p.status = ParseCommandLine(app, static_cast<int>(args.size()), args.data());
  ::testing::internal::GetCapturedStdout();
  p.err = ::testing::internal::GetCapturedStderr();
  return p;
}

void ExpectBadInput(const Parsed& p, const std::string& names) {
  ASSERT_TRUE(p.status.has_value());
  EXPECT_EQ(*p.status, kExitBadInput);
  EXPECT_EQ(p.err.rfind("sage_example: ", 0), 0u) << p.err;
  EXPECT_EQ(p.err.find('\n'), p.err.size() - 1) << "not one line: " << p.err;
  EXPECT_NE(p.err.find(names), std::string::npos) << p.err;
}

TEST(CommandLineTest, GoodArgumentsGoOn) {
  const Parsed p = Parse({"--out", "x", "--duration", "0.25"});
  EXPECT_FALSE(p.status.has_value()) << p.err;
  EXPECT_EQ(p.duration, 0.25);
  EXPECT_TRUE(p.err.empty());
}

TEST(CommandLineTest, HelpExitsZero) {
  const Parsed p = Parse({"--help"});
  ASSERT_TRUE(p.status.has_value());
  EXPECT_EQ(*p.status, 0);
}

TEST(CommandLineTest, ParserErrorsAreBadInputOnOneLine) {
  ExpectBadInput(Parse({"--out", "x", "--no-such-option"}), "--no-such-option");
  ExpectBadInput(Parse({}), "--out");
  ExpectBadInput(Parse({"--out"}), "--out");
  ExpectBadInput(Parse({"--out", "x", "--duration", "soon"}), "--duration");
}

TEST(CommandLineTest, PositiveFiniteRejectsWhatIsNotAPositiveNumber) {
  for (const char* bad : {"-1", "0", "nan", "inf", "-inf", "1x", ""}) {
    SCOPED_TRACE(bad);
    const Parsed p = Parse({"--out", "x", "--duration", bad});
    ExpectBadInput(p, "--duration");
    EXPECT_NE(p.err.find("must be a positive number"), std::string::npos) << p.err;
    EXPECT_LT(p.err.size(), 120u) << "the message should be short: " << p.err;
  }
  const Parsed p = Parse({"--out", "x", "--duration", "1e-3"});
  EXPECT_FALSE(p.status.has_value()) << p.err;
  EXPECT_DOUBLE_EQ(p.duration, 1e-3);
}

}  // namespace
}  // namespace sage
