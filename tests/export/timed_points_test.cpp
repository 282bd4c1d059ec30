// export/timed_points: the lenient reader of `cfplan fit`'s input and its exact refusals.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "export/timed_points.hpp"

namespace cfplan::firmware {
namespace {

std::string messageOf(const std::string& text) {
  try {
    readTimedPoints(text, "p.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TimedPoints, ReadsAPlainFileWithYaw) {
  const TimedPoints p = readTimedPoints("t,x,y,z,yaw\n0,1,2,3,0.5\n0.5,1.5,2,3,0.25\n", "p.csv");
  ASSERT_EQ(p.points.size(), 2u);
  EXPECT_TRUE(p.has_yaw);
  EXPECT_DOUBLE_EQ(p.points[1].t_s, 0.5);
  EXPECT_EQ(p.points[1].p_W, Eigen::Vector3d(1.5, 2, 3));
  EXPECT_DOUBLE_EQ(p.points[1].yaw_rad, 0.25);
}

TEST(TimedPoints, HeaderNamesAreMatchedInAnyOrderWithUnitsAndExtraColumns) {
  const TimedPoints p = readTimedPoints("\"Frame\",\"Pos_Z (m)\",\"Time [s]\",\"pos-x\",\"Position.Y\",\"qw\"\r\n"
                                        "1, 3, 0, 1, 2, 1\r\n2, 3.5, 0.01, 1, 2, 1\r\n",
                                        "p.csv");
  ASSERT_EQ(p.points.size(), 2u);
  EXPECT_FALSE(p.has_yaw);
  EXPECT_EQ(p.points[1].p_W, Eigen::Vector3d(1, 2, 3.5));
  EXPECT_DOUBLE_EQ(p.points[1].t_s, 0.01);
  EXPECT_EQ(p.ignored, (std::vector<std::string>{"\"Frame\"", "\"qw\""}));
}

TEST(TimedPoints, TabsSpacesSemicolonsCommentsAndTrailingSeparators) {
  EXPECT_EQ(readTimedPoints("# recorded 2026\n\nt\tx\ty\tz\n0\t0\t0\t1\n# pause\n1\t1\t0\t1\n", "p.csv").points.size(), 2u);
  EXPECT_EQ(readTimedPoints("t;x;y;z;\n0;0;0;1;\n1;1;0;1;\n", "p.csv").points.size(), 2u);
  EXPECT_EQ(readTimedPoints("# t, x, y, z\n0, 0, 0, 1\n1, +1, 0, 1\n", "p.csv").points.size(), 2u);
  EXPECT_EQ(readTimedPoints("0 0 0 1 0.1\n1 1 0 1 0.2\n", "p.csv").points.size(), 2u);  // no header: t x y z yaw
}

TEST(TimedPoints, RefusalsNameTheLineThePointAndTheColumn) {
  EXPECT_EQ(messageOf("t,x,y,z\n0,0,0,1\n1,0,0\n"), "p.csv:3: point 1, column 4 (z): missing (3 values, expected at least 4)");
  EXPECT_EQ(messageOf("t,x,y,z\n0,0,0,1\n1,inf,0,1\n"), "p.csv:3: point 1, column 2 (x): inf is not a finite number");
  EXPECT_EQ(messageOf("t,x,y,z\n0,0,0,1\n1,0,0,\n"), "p.csv:3: point 1, column 4 (z): missing (3 values, expected at least 4)");
  EXPECT_EQ(messageOf("t,x,y,z\n0,0,0,1\n1,0,,1\n"), "p.csv:3: point 1, column 3 (y): empty, expected a number");
  EXPECT_NE(messageOf("t,x,y,z\n0,0,0,1\n0.0000001,0,0,1\n").find("p.csv:3: point 1, t: 1e-07 s does not come after"), std::string::npos);
  EXPECT_NE(messageOf("a,b,c\n1,2,3\n").find("p.csv:1: the header `a,b,c` has no column t"), std::string::npos);
  EXPECT_NE(messageOf("1,2,3\n").find("p.csv:1: expected a header line"), std::string::npos);
  EXPECT_NE(messageOf("   \r\n\n").find("p.csv: empty file"), std::string::npos);
}

}  // namespace
}  // namespace cfplan::firmware
