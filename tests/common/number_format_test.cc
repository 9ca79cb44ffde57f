#include "common/number_format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace sage {
namespace {

std::string Printf(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}

TEST(NumberFormatTest, PrintsWhatPrintfsSixSignificantDigitsPrint) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> values = {0.0,
                                -0.0,
                                1.0,
                                -1.0,
                                0.1,
                                1e-5,
                                1e-4,
                                123456.,
                                1234567.,
                                999999.5,
                                9999995.,
                                0.000123456,
                                1e300,
                                -1e-300,
                                5e-324,
                                inf,
                                -inf,
                                2.5,
                                3.14159265358979,
                                -42.4242424,
                                1e6,
                                1e-7};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-12, 12);
  for (int i = 0; i < 20000; ++i) values.push_back(mantissa(rng) * std::pow(10.0, exponent(rng)));
  for (const double v : values) EXPECT_EQ(FormatNumber(v), Printf(v)) << v;
  EXPECT_EQ(FormatNumber(std::nan("")), Printf(std::nan("")));
}

TEST(NumberFormatTest, AppendsWithoutTouchingWhatIsThere) {
  std::string out = "x=";
  AppendNumber(out, 0.25);
  out += ',';
  AppendNumber(out, -1234567.0);
  EXPECT_EQ(out, "x=0.25,-1.23457e+06");
}

}  // namespace
}  // namespace sage
