#include "report/report.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <random>
#include <regex>
#include <set>

#include "export/json_trajectory.hpp"

namespace cfplan::report {
namespace {

Trajectory line() {
  Segment s;
  s.duration_s = 2.0;
  s.axes[0] = Polynomial::fromCoefficients({0, 0, 0, 0, 35.0 / 16, -84.0 / 32, 70.0 / 64, -20.0 / 128});
  s.axes[2] = Polynomial::constant(1.0);
  return Trajectory({s});
}

ReportInput input(const std::string& label) {
  ReportInput in;
  in.title = "test";
  in.vehicle = *Vehicle::fromPreset("cf21");
  Item item;
  item.label = label;
  item.status = "feasible";
  item.trajectory = line();
  item.trajectory_json = firmware::writeJsonTrajectory(item.trajectory, {});
  item.report = checkFeasibility(item.trajectory, in.vehicle, in.limits, std::nullopt);
  item.blob_starts_s = {0.0, 1.0};
  in.items.push_back(item);
  in.scene.waypoints.push_back({"a</script><b>", {1, 0, 1}, 2});
  return in;
}

std::string island(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"cfplan-data\">";
  const auto a = html.find(open) + open.size();
  return html.substr(a, html.find("</script>", a) - a);
}

TEST(Report, DataIslandHoldsTheTrajectoryObjectsAndSurvivesScriptTagsInNames) {
  const ReportInput in = input("</script>file");
  const std::string html = htmlReport(in);
  const auto doc = nlohmann::json::parse(island(html));  // the island ends where it should
  EXPECT_EQ(doc["format"], "cfplan-report");
  ASSERT_EQ(doc["trajectories"].size(), 1u);
  EXPECT_EQ(doc["trajectories"][0]["label"], "</script>file");
  EXPECT_EQ(doc["mission"]["waypoints"][0]["id"], "a</script><b>");
  const auto expected = nlohmann::json::parse(in.items[0].trajectory_json);
  EXPECT_EQ(doc["trajectories"][0]["pieces"], expected["pieces"]);
  EXPECT_EQ(doc["checks"][0].size(), in.items[0].report.checks.size());
  // the hand-over marker of the second blob, at t = 1 s on the curve
  bool blob = false;
  for (const auto& m : doc["trajectories"][0]["markers"]) blob |= m["kind"] == "blob" && m["time_s"] == 1.0;
  EXPECT_TRUE(blob);
  EXPECT_EQ(doc["simulation"], nullptr);
}

TEST(Report, DataIslandSurvivesAnyString) {
  // "<!--<script>" in an id stopped the page rendering: the browser then reads the rest of
  // the page as script data. Every "<" in the island is written as \u003c; invalid UTF-8
  // is replaced rather than thrown on.
  for (const std::string hostile : {"<!--<script>", "x<!--", "<script>alert(1)</script>", "</SCRIPT >", "bad\xff\xfeutf8"}) {
    ReportInput in = input(hostile);
    in.scene.waypoints.push_back({hostile, {2, 0, 1}, 1});
    const std::string text = dataIsland(in);
    EXPECT_EQ(text.find('<'), std::string::npos) << hostile;
    const auto doc = nlohmann::json::parse(text);
    if (hostile.find('\xff') == std::string::npos) {
      EXPECT_EQ(doc["trajectories"][0]["label"], hostile);
      EXPECT_EQ(doc["mission"]["waypoints"][1]["id"], hostile);
    }
    const std::string html = htmlReport(in);
    EXPECT_EQ(nlohmann::json::parse(island(html)), doc);
  }
}

TEST(Report, HtmlCarriesThreeJsAndProfilesWithLimitsAndPeaks) {
  const std::string html = htmlReport(input("x"));
  EXPECT_NE(html.find("THREE"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_NE(html.find("class=\"limit\""), std::string::npos);
  EXPECT_NE(html.find("class=\"peak\""), std::string::npos);
  EXPECT_NE(html.find("motor thrusts"), std::string::npos);
}

TEST(Report, SvgIsOneDocumentWithBothViewsAndTheProfiles) {
  const std::string svg = svgPicture(input("x"));
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("top (x-y)"), std::string::npos);
  EXPECT_NE(svg.find("side (x-z)"), std::string::npos);
  EXPECT_NE(svg.find("speed"), std::string::npos);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  EXPECT_EQ(svg.find("</script>"), std::string::npos);
}

std::array<int, 3> rgbOf(const std::string& hex) {
  const int v = std::stoi(hex.substr(1), nullptr, 16);
  return {(v >> 16) & 255, (v >> 8) & 255, v & 255};
}

double colourDistance(const std::string& a, const std::string& b) {
  const auto x = rgbOf(a), y = rgbOf(b);
  return std::sqrt(std::pow(x[0] - y[0], 2) + std::pow(x[1] - y[1], 2) + std::pow(x[2] - y[2], 2));
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Ticks, RoundValuesForAFlightOf14_89Seconds) {
  const Ticks t = niceTicks(0.0, 14.89, 8);
  EXPECT_DOUBLE_EQ(t.step, 2.0);
  EXPECT_EQ(t.values, (std::vector<double>{0, 2, 4, 6, 8, 10, 12, 14}));
  std::vector<std::string> labels;
  for (double v : t.values) labels.push_back(tickLabel(v, t.step));
  EXPECT_EQ(labels, (std::vector<std::string>{"0", "2", "4", "6", "8", "10", "12", "14"}));
}

TEST(Ticks, StepsOf1_2_2point5_And5TimesAPowerOfTen) {
  EXPECT_EQ(niceTicks(0.0, 1.5, 6).values, (std::vector<double>{0, 0.5, 1.0, 1.5}));  // a velocity limit's colour bar
  EXPECT_EQ(niceTicks(-0.13, 0.07, 8).values, (std::vector<double>{-0.125, -0.1, -0.075, -0.05, -0.025, 0, 0.025, 0.05}));
  EXPECT_DOUBLE_EQ(niceTicks(0.0, 0.2, 8).step, 0.05);   // a 20 cm wiggle
  EXPECT_DOUBLE_EQ(niceTicks(-2.0, 2.0, 8).step, 1.0);   // a 4 m room
  EXPECT_DOUBLE_EQ(niceTicks(0.0, 7000.0, 8).step, 1000.0);
  EXPECT_EQ(niceTicks(0.0, 1.0, 8).values, (std::vector<double>{0, 0.2, 0.4, 0.6, 0.8, 1.0}));  // 0.6, not 0.6000000000000001
  const Ticks one = niceTicks(3.0, 3.0, 8);  // a constant: a unit around it
  ASSERT_GE(one.values.size(), 2u);
  EXPECT_LE(one.values.front(), 3.0);
  EXPECT_GE(one.values.back(), 3.0);
  EXPECT_TRUE(niceTicks(0.0, std::numeric_limits<double>::infinity(), 8).values.empty());
  // Any range: at most max_ticks values, at least three, all inside, on multiples of a round step.
  std::mt19937 random(24);
  for (int k = 0; k < 2000; ++k) {
    const double span = (1.0 + static_cast<double>(random() % 1000)) * std::pow(10.0, static_cast<double>(random() % 14) - 8);
    const double a = (static_cast<double>(random() % 20001) - 10000.0) / 10.0 * span;
    const double b = a + span;
    const Ticks t = niceTicks(a, b, 8);
    ASSERT_GE(t.values.size(), 3u) << a << " " << b;
    ASSERT_LE(t.values.size(), 8u) << a << " " << b;
    const double mantissa = t.step / std::pow(10.0, std::floor(std::log10(t.step) + 1e-9));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 || std::abs(mantissa - 2.5) < 1e-9 || std::abs(mantissa - 5) < 1e-9)
        << t.step;
    for (double v : t.values) {
      EXPECT_GE(v, a - 1e-9 * t.step);
      EXPECT_LE(v, b + 1e-9 * t.step);
      EXPECT_NEAR(v / t.step, std::round(v / t.step), 1e-6);
    }
  }
}

TEST(Ticks, LabelsCarryTheDecimalsTheStepNeeds) {
  EXPECT_EQ(tickLabel(2.5, 2.5), "2.5");
  EXPECT_EQ(tickLabel(5.0, 2.5), "5.0");
  EXPECT_EQ(tickLabel(0.25, 0.25), "0.25");
  EXPECT_EQ(tickLabel(-0.125, 0.025), "-0.125");
  EXPECT_EQ(tickLabel(14.0, 2.0), "14");
  EXPECT_EQ(tickLabel(3000.0, 1000.0), "3000");
  EXPECT_EQ(tickLabel(-1e-17, 0.1), "0.0");  // never "-0.0"
  EXPECT_EQ(tickLabel(-0.0, 1.0), "0");
  EXPECT_EQ(tickLabel(3e-7, 1e-7), "0.0000003");  // small steps keep their digits
}

TEST(Palette, EveryMeaningHasAColourOfItsOwn) {
  const auto& all = meanings();
  std::set<std::string> keys;
  for (const auto& m : all) keys.insert(m.key);
  for (const char* k : {"waypoint_1", "waypoint_2", "waypoint_3", "waypoint_4", "start", "finish", "violation", "min_clearance", "closest_approach",
                        "blob", "position"}) {
    EXPECT_EQ(keys.count(k), 1u) << k;
  }
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (std::size_t j = i + 1; j < all.size(); ++j) {
      EXPECT_GE(colourDistance(all[i].colour, all[j].colour), 60.0) << all[i].key << " " << all[j].key;
    }
  }
  // What the issue found sharing a colour: priority 1 and violations, priority 2 and the
  // minimum clearance, the start and the blob hand-overs.
  EXPECT_GE(colourDistance(meaningColour("waypoint_1"), meaningColour("violation")), 100.0);
  EXPECT_GE(colourDistance(meaningColour("waypoint_2"), meaningColour("min_clearance")), 100.0);
  EXPECT_GE(colourDistance(meaningColour("start"), meaningColour("blob")), 100.0);
  EXPECT_EQ(priorityKey(1), "waypoint_1");
  EXPECT_EQ(priorityKey(9), "waypoint_4");
  EXPECT_EQ(priorityKey(0), "waypoint_1");
  for (std::size_t i = 0; i < 8; ++i) {
    for (std::size_t j = i + 1; j < 8; ++j) EXPECT_GE(colourDistance(trajectoryColour(i), trajectoryColour(j)), 50.0) << i << " " << j;
  }
  EXPECT_EQ(trajectoryColour(8), trajectoryColour(0));
}

TEST(Palette, SpeedColoursRunDarkToLightAndClampAtTheLimit) {
  EXPECT_EQ(speedColour(0.0), "#440154");
  EXPECT_EQ(speedColour(1.0), "#FDE725");
  EXPECT_EQ(speedColour(3.0), speedColour(1.0));
  EXPECT_EQ(speedColour(-1.0), speedColour(0.0));
  double previous = -1.0;
  for (int k = 0; k <= 32; ++k) {  // lightness grows with speed: readable in grey, too
    const auto c = rgbOf(speedColour(k / 32.0));
    const double luma = 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2];
    EXPECT_GT(luma, previous) << k;
    previous = luma;
  }
}

TEST(Report, SpeedIsColouredAgainstTheVelocityLimitNotTheFlightsTopSpeed) {
  // The line peaks at 1.09 m/s. Against a limit of 2.5 m/s it never reaches the upper half
  // of the colours; against 1.1 m/s it reaches the top bin.
  ReportInput slow = input("x");
  slow.limits.velocity_mps = 2.5;
  const std::string a = svgPicture(slow);
  ReportInput fast = input("x");
  fast.limits.velocity_mps = 1.1;
  const std::string b = svgPicture(fast);
  const std::string top = "<path stroke=\"" + speedColour(15.5 / 16) + "\"";
  EXPECT_EQ(a.find(top), std::string::npos);
  EXPECT_NE(b.find(top), std::string::npos);
  for (int bin = 8; bin < 16; ++bin) EXPECT_EQ(a.find("<path stroke=\"" + speedColour((bin + 0.5) / 16) + "\""), std::string::npos) << bin;
  EXPECT_NE(a.find("<path stroke=\"" + speedColour(0.5 / 16) + "\""), std::string::npos);  // it starts at rest
  EXPECT_NE(a.find("data-limit=\"2.5\""), std::string::npos);  // the colour bar's end
  EXPECT_NE(a.find("speed (m/s)"), std::string::npos);
  const auto doc = nlohmann::json::parse(dataIsland(slow));
  EXPECT_EQ(doc["palette"]["speed_limit_mps"], 2.5);  // what the 3-D scene colours against
  EXPECT_EQ(doc["palette"]["meanings"]["violation"], meaningColour("violation"));
}

TEST(Report, ProfilesHaveRoundTicksLabelledAxesAndPositionAndYaw) {
  ReportInput in = input("x");
  Segment s;
  s.duration_s = 14.89;
  s.axes[0] = Polynomial::constant(0.5);
  s.axes[2] = Polynomial::constant(1.0);
  in.items[0].trajectory = Trajectory({s});
  in.items[0].report = checkFeasibility(in.items[0].trajectory, in.vehicle, in.limits, std::nullopt);
  const std::string html = htmlReport(in);
  for (const char* chart : {"position", "yaw", "speed", "acceleration", "tilt", "motor thrust"}) {
    EXPECT_NE(html.find("data-chart=\"" + std::string(chart) + "\""), std::string::npos) << chart;
  }
  EXPECT_NE(html.find(">time (s)</text>"), std::string::npos);
  EXPECT_NE(html.find(">speed (m/s)</text>"), std::string::npos);
  EXPECT_NE(html.find("class=\"tick\" x=\""), std::string::npos);
  EXPECT_NE(html.find(">14</text>"), std::string::npos);  // the last round tick
  EXPECT_EQ(html.find(">14.89"), std::string::npos);
  EXPECT_EQ(html.find(">7.445"), std::string::npos);
  // Every profile carries a cursor the slider moves, and where its time axis lies.
  EXPECT_EQ(count(html, "<line class=\"cursor\""), count(html, "<svg class=\"profile\""));
  EXPECT_NE(html.find("data-t1=\"14.89\""), std::string::npos);
  EXPECT_NE(html.find("id=\"time-slider\" min=\"0\" max=\"14.89\""), std::string::npos);
  // The slider reaches the end of a long flight (not 4 digits short of it).
  s.duration_s = 123.456789;
  in.items[0].trajectory = Trajectory({s});
  const std::string long_flight = htmlReport(in);
  EXPECT_NE(long_flight.find("max=\"123.456789\""), std::string::npos);
  EXPECT_NE(long_flight.find("data-t1=\"123.456789\""), std::string::npos);
}

TEST(Report, OneScaleForTheViewsAndTheSceneTickedInMetres) {
  ReportInput in = input("x");
  in.scene.workspace = Workspace{{-2, -1, 0}, {2, 1, 2}};
  const std::string svg = svgPicture(in);
  std::vector<std::string> scales;
  const std::regex scale("data-scale=\"([0-9.]+)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), scale); it != std::sregex_iterator(); ++it) {
    scales.push_back((*it)[1]);
  }
  ASSERT_EQ(scales.size(), 2u);
  EXPECT_EQ(scales[0], scales[1]);
  // The workspace keeps its proportions: 4 m by 2 m from above, 4 m by 2 m from the side.
  std::vector<std::pair<double, double>> boxes;
  const std::regex rect("<rect x=\"[^\"]+\" y=\"[^\"]+\" width=\"([0-9.]+)\" height=\"([0-9.]+)\" fill=\"none\" stroke=\"#888\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), rect); it != std::sregex_iterator(); ++it) {
    boxes.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
  }
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_NEAR(boxes[0].first / boxes[0].second, 2.0, 0.01);
  EXPECT_NEAR(boxes[1].first / boxes[1].second, 2.0, 0.01);
  EXPECT_NEAR(boxes[0].first, boxes[1].first, 0.01);
  EXPECT_NE(svg.find(">x (m)</text>"), std::string::npos);
  EXPECT_NE(svg.find(">y (m)</text>"), std::string::npos);
  EXPECT_NE(svg.find(">z (m)</text>"), std::string::npos);
  EXPECT_NE(svg.find("class=\"floor\""), std::string::npos);
  // The 3-D frame: one step on every axis, the floor at the workspace's.
  const auto frame = nlohmann::json::parse(dataIsland(in))["frame"];
  EXPECT_EQ(frame["step_m"], 1.0);
  EXPECT_EQ(frame["floor_z"], 0.0);
  EXPECT_EQ(frame["ticks"]["x"], nlohmann::json::parse("[-2, -1, 0, 1, 2]"));
  EXPECT_EQ(frame["ticks"]["y"], nlohmann::json::parse("[-1, 0, 1]"));
  EXPECT_EQ(frame["ticks"]["z"], nlohmann::json::parse("[0, 1, 2]"));
  EXPECT_EQ(frame["labels"]["x"][0], "-2");
  // A 20 cm wiggle in a 4 m room is drawn at the room's scale: the scale does not change.
  ReportInput wiggle = in;
  Segment s;
  s.duration_s = 2.0;
  s.axes[0] = Polynomial::fromCoefficients({0, 0.1});
  s.axes[2] = Polynomial::constant(1.0);
  wiggle.items[0].trajectory = Trajectory({s});
  const std::string w = svgPicture(wiggle);
  EXPECT_NE(w.find("data-scale=\"" + scales[0] + "\""), std::string::npos);
}

TEST(Report, SeveralFilesAreNamedWithTheirVerdictsAndEachHasItsProfiles) {
  ReportInput in = input("first.csv");
  Item second = in.items[0];
  second.label = "<!--<script>second.csv";
  second.status = "infeasible";
  in.items.push_back(second);
  const std::string svg = svgPicture(in);
  EXPECT_NE(svg.find("first.csv: feasible</text>"), std::string::npos);
  EXPECT_NE(svg.find("&lt;!--&lt;script&gt;second.csv: infeasible</text>"), std::string::npos);
  EXPECT_EQ(svg.find("<!--"), std::string::npos);
  EXPECT_NE(svg.find("<title>first.csv: speed</title>"), std::string::npos);
  EXPECT_NE(svg.find("<title>&lt;!--&lt;script&gt;second.csv: speed</title>"), std::string::npos);
  EXPECT_NE(svg.find("data-chart=\"x\""), std::string::npos);
  EXPECT_NE(svg.find("stroke=\"" + trajectoryColour(1) + "\""), std::string::npos);
  const std::string html = htmlReport(in);
  EXPECT_EQ(count(html, "class=\"legend-file\""), 2);
  EXPECT_NE(html.find("data-status=\"infeasible\""), std::string::npos);
  EXPECT_NE(html.find("data-item=\"1\""), std::string::npos);  // the second file's profiles
  EXPECT_EQ(html.find("<!--<script>second"), std::string::npos);
}

TEST(Report, TheLegendNamesWhatIsDrawnInItsColours) {
  ReportInput in = input("x");
  in.scene.start_W = Eigen::Vector3d(0, 0, 1);
  in.items[0].markers.push_back({"min_clearance", "minimum clearance", 0.5, {0.1, 0, 1}});
  const std::string html = htmlReport(in);
  for (const char* key : {"waypoint_2", "start", "min_clearance", "blob", "position"}) {
    EXPECT_NE(html.find("data-meaning=\"" + std::string(key) + "\" data-colour=\"" + meaningColour(key) + "\""), std::string::npos) << key;
  }
  EXPECT_NE(html.find("data-meaning=\"violation\""), std::string::npos);  // 1.09 m/s against 1 m/s
  EXPECT_EQ(html.find("data-meaning=\"closest_approach\""), std::string::npos);  // none here
  EXPECT_NE(html.find("id=\"speed-bar\""), std::string::npos);
  const std::string svg = svgPicture(in);
  EXPECT_NE(svg.find("fill=\"" + meaningColour("blob") + "\""), std::string::npos);
  EXPECT_NE(svg.find("fill=\"" + meaningColour("waypoint_2") + "\""), std::string::npos);
  EXPECT_NE(svg.find("fill=\"" + meaningColour("min_clearance") + "\""), std::string::npos);
}

TEST(Report, SameInputSameBytes) {
  ReportInput in = input("x");
  in.scene.workspace = Workspace{{-2, -1, 0}, {2, 1, 2}};
  EXPECT_EQ(htmlReport(in), htmlReport(in));
  EXPECT_EQ(svgPicture(in), svgPicture(in));
}

}  // namespace
}  // namespace cfplan::report
