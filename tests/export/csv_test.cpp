#include "export/csv.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "support.hpp"

namespace cfplan::firmware {
namespace {

/// A data row of 33 values; `column` (0-based) gets `text` instead of its number.
std::string row(double duration, double x0 = 0.0, int column = -1, const std::string& text = "") {
  std::string r;
  for (int k = 0; k < 33; ++k) {
    if (k > 0) r += ",";
    r += k == column ? text : k == 0 ? std::to_string(duration) : k == 1 ? std::to_string(x0) : "0";
  }
  return r;
}

std::string messageOf(const std::string& text) {
  try {
    readCsv(text, "t.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(Csv, HeaderNamesEveryColumnInTheCrazyswarmOrder) {
  const std::string text = writeCsv(test::poly4dExample());
  const std::string header = text.substr(0, text.find('\n'));
  EXPECT_EQ(header.rfind("duration,x^0,x^1,", 0), 0u) << header;
  EXPECT_NE(header.find(",x^7,y^0,"), std::string::npos);
  EXPECT_NE(header.find(",z^7,yaw^0,"), std::string::npos);
  EXPECT_EQ(header.substr(header.size() - 6), ",yaw^7");
}

TEST(Csv, RoundTripGivesBackTheSameDoubles) {
  std::mt19937_64 rng(21);
  const Trajectory t = test::randomSmoothTrajectory(rng, 17);
  const Trajectory back = readCsv(writeCsv(t), "mem");
  ASSERT_EQ(back.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_EQ(back.segment(i), t.segment(i)) << i;
}

TEST(Csv, WritesAtLeastNineSignificantDigits) {
  Segment s;
  s.duration_s = 1.0;
  s[Axis::kX] = Polynomial::fromCoefficients({0.123456789012, 1e-7 / 3.0});
  const std::string text = writeCsv(Trajectory({s}));
  EXPECT_NE(text.find("0.123456789012"), std::string::npos) << text;
  EXPECT_NE(text.find("3.3333333333333334e-08"), std::string::npos) << text;
}

TEST(Csv, AcceptsTheHeaderVariantsInUse) {
  for (const std::string header : {"duration,x^0", "Duration,x^0,x^1", "# duration,x^0", "#duration"}) {
    const Trajectory t = readCsv(header + "\n" + row(1.5, 2.0) + "\n", "t.csv");
    ASSERT_EQ(t.size(), 1u) << header;
    EXPECT_EQ(t.segment(0).duration_s, 1.5);
    EXPECT_EQ(t.segment(0)[Axis::kX].c[0], 2.0);
  }
}

TEST(Csv, AcceptsTrailingCommasCrlfBlankLinesAndComments) {
  const std::string text = "duration,...\r\n" + row(1.0) + ",\r\n\r\n# a comment\n" + row(2.0) + ",\n";
  const Trajectory t = readCsv(text, "t.csv");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.duration_s(), 3.0);
}

TEST(Csv, ReadsAFileWithAUtf8ByteOrderMarkAndCrlf) {
  // As spreadsheet programs save "CSV UTF-8": the mark made the header unrecognised.
  const Trajectory t = readCsv("\xEF\xBB\xBF" "duration,x^0\r\n" + row(1.0) + "\r\n" + row(2.0) + "\r\n", "t.csv");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.duration_s(), 3.0);
}

TEST(Csv, ReadsASingleRowFileWithoutATrailingNewline) {
  EXPECT_EQ(readCsv("duration\n" + row(0.25), "t.csv").size(), 1u);
}

TEST(Csv, RefusesAFileWithoutAHeaderLine) {
  EXPECT_NE(messageOf(row(1.0) + "\n").find("t.csv:1: expected the header line"), std::string::npos);
}

TEST(Csv, RefusesAWrongNumberOfValuesNamingTheLine) {
  const std::string m = messageOf("duration\n" + row(1.0) + "\n" + row(1.0) + ",5\n");
  EXPECT_NE(m.find("t.csv:3: piece 1"), std::string::npos) << m;
  EXPECT_NE(m.find("34 values, expected 33"), std::string::npos) << m;
}

TEST(Csv, RefusesATruncatedLastRow) {
  std::string r = row(1.0);
  r.resize(r.size() - 8);
  const std::string m = messageOf("duration\n" + row(1.0) + "\n" + r);
  EXPECT_NE(m.find("t.csv:3: piece 1"), std::string::npos) << m;
}

TEST(Csv, RefusesTextNanAndInfinityWithLineAndColumn) {
  for (const std::string bad : {"abc", "nan", "inf", "-inf", "1e999", "1.5x"}) {
    const std::string r = row(1.0, 0.0, 2, bad);  // column 3: x^1
    const std::string m = messageOf("duration\n" + r + "\n");
    EXPECT_NE(m.find("t.csv:2:"), std::string::npos) << bad << ": " << m;
    EXPECT_NE(m.find("column 3 (x^1"), std::string::npos) << bad << ": " << m;
  }
}

TEST(Csv, RefusesAnEmptyFieldInTheMiddle) {
  EXPECT_NE(messageOf("duration\n" + row(1.0, 0.0, 5, "") + "\n").find("is not a number"), std::string::npos);
}

TEST(Csv, RefusesNonPositiveDurations) {
  for (double d : {0.0, -1.0}) {
    EXPECT_NE(messageOf("duration\n" + row(d) + "\n").find("column 1 (duration"), std::string::npos) << d;
  }
}

TEST(Csv, RefusesAnEmptyFileAndAHeaderWithoutRows) {
  EXPECT_NE(messageOf("").find("empty file"), std::string::npos);
  EXPECT_NE(messageOf("duration,x^0\n\n").find("no pieces"), std::string::npos);
}

}  // namespace
}  // namespace cfplan::firmware
