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

struct Checked {
  std::optional<int> status;
  std::string err;
};

Checked Check(const CLI::Validator& validator, const char* value) {
  CLI::App app{"test program"};
  std::string text;
  app.add_option("--value", text, "value")->check(validator);
  std::vector<const char*> args = {"sage_example", "--value", value};
  ::testing::internal::CaptureStderr();
  const std::optional<int> status =
      ParseCommandLine(app, static_cast<int>(args.size()), args.data());
  return {status, ::testing::internal::GetCapturedStderr()};
}

TEST(CommandLineTest, ThreadCountIsBounded) {
  for (const char* good : {"0", "1", "2", "256"}) {
    EXPECT_FALSE(Check(ThreadCount(), good).status.has_value()) << good;
  }
  for (const char* bad : {"-1", "257", "100000", "1.5", "two", ""}) {
    const Checked c = Check(ThreadCount(), bad);
    ASSERT_TRUE(c.status.has_value()) << bad;
    EXPECT_EQ(*c.status, kExitBadInput);
    EXPECT_NE(c.err.find("from 0 (all cores) to 256"), std::string::npos) << c.err;
  }
}

TEST(CommandLineTest, SeedsDoNotWrap) {
  for (const char* good : {"0", "42", "18446744073709551615"}) {
    EXPECT_FALSE(Check(Seed(), good).status.has_value()) << good;
  }
  for (const char* bad :
       {"-1", "18446744073709551616", "99999999999999999999", "1e3", "0x10", ""}) {
    const Checked c = Check(Seed(), bad);
    ASSERT_TRUE(c.status.has_value()) << bad;
    EXPECT_EQ(*c.status, kExitBadInput);
    EXPECT_NE(c.err.find("--value"), std::string::npos) << c.err;
  }
}

}  // namespace
}  // namespace sage
