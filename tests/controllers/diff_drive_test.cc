// Wheel-speed maps of a differential-drive base against hand-computed values.
#include "controllers/diff_drive.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace sage {
namespace {

const DiffDriveParams kRobot{/*wheel_radius=*/0.10, /*track_width=*/0.44,
                             /*wheel_max_speed=*/32.0};

TEST(DiffDriveTest, WheelSpeedsByHand) {
  // v = 1 m/s, omega = 0.5 rad/s: the wheels are 0.22 m from the centre, so
  // they move at 1 -+ 0.11 m/s, i.e. 8.9 and 11.1 rad/s on 0.1 m wheels.
  const WheelSpeeds w = WheelSpeedsFromBody(1.0, 0.5, kRobot);
  EXPECT_NEAR(w.left, 8.9, 1e-12);
  EXPECT_NEAR(w.right, 11.1, 1e-12);
  // Turning on the spot: opposite wheel speeds.
  const WheelSpeeds spin = WheelSpeedsFromBody(0.0, -1.0, kRobot);
  EXPECT_NEAR(spin.left, 2.2, 1e-12);
  EXPECT_NEAR(spin.right, -2.2, 1e-12);
}

TEST(DiffDriveTest, BodyFromWheelsInvertsWheelsFromBody) {
  const BodyVelocity b = BodyFromWheelSpeeds({8.9, 11.1}, kRobot);
  EXPECT_NEAR(b.v, 1.0, 1e-12);
  EXPECT_NEAR(b.omega, 0.5, 1e-12);
  const BodyVelocity r = BodyFromWheelSpeeds(WheelSpeedsFromBody(-0.7, 2.3, kRobot), kRobot);
  EXPECT_NEAR(r.v, -0.7, 1e-12);
  EXPECT_NEAR(r.omega, 2.3, 1e-12);
}

TEST(DiffDriveTest, RejectsNonPositiveOrNonFiniteParameters) {
  EXPECT_NO_THROW(ValidateDiffDriveParams(kRobot));
  EXPECT_THROW(ValidateDiffDriveParams(DiffDriveParams{}), std::invalid_argument);
  DiffDriveParams p = kRobot;
  p.wheel_radius = 0.0;
  EXPECT_THROW(ValidateDiffDriveParams(p), std::invalid_argument);
  p = kRobot;
  p.track_width = -0.44;
  EXPECT_THROW(ValidateDiffDriveParams(p), std::invalid_argument);
  p = kRobot;
  p.wheel_max_speed = std::numeric_limits<double>::infinity();
  try {
    ValidateDiffDriveParams(p);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wheel_max_speed"), std::string::npos);
  }
}

}  // namespace
}  // namespace sage
