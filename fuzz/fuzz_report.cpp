// libFuzzer: the report writers with arbitrary ids, names, labels and statuses. Whatever the
// strings, the page's markup must be what it is for harmless strings: the data island holds
// no '<' (so no "</script", "<!--" or "<script" can end or change it), the HTML has as many
// "<script", "</script" and "<!--" as with plain names, and the SVG as many tags.
#include <fuzzer/FuzzedDataProvider.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/trajectory.hpp"
#include "report/report.hpp"

namespace {

using cfplan::report::ReportInput;

std::size_t count(std::string_view text, std::string_view what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string_view::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

cfplan::Trajectory hover(double z_m) {
  cfplan::Segment s;
  s.duration_s = 2.0;
  s.axes[0] = cfplan::Polynomial::fromCoefficients({0.0, 0.5});  // 0.5 m/s along x
  s.axes[2] = cfplan::Polynomial::constant(z_m);
  return cfplan::Trajectory({s});
}

/// The same report shape for any strings: `name(k)` gives the k-th string.
template <typename Names>
ReportInput reportWith(Names&& name) {
  ReportInput in;
  in.title = name(0);
  in.scene.mission_name = name(1);
  for (int k = 0; k < 3; ++k) {
    cfplan::report::SceneWaypoint w;
    w.id = name(2 + k);
    w.position_W = {0.3 * k, 0.2, 1.0};
    w.priority = 1 + k;
    in.scene.waypoints.push_back(w);
    in.scene.order.push_back(w.id);
  }
  cfplan::report::SceneObstacle box;
  box.id = name(5);
  box.kind = "box";
  box.center_W = {0.5, 0.5, 0.5};
  box.size_m = {0.2, 0.2, 0.2};
  in.scene.obstacles.push_back(box);
  for (int k = 0; k < 2; ++k) {
    cfplan::report::Item item;
    item.label = name(6 + 2 * k);
    item.status = name(7 + 2 * k);
    item.trajectory = hover(1.0 + 0.5 * k);
    cfplan::report::Marker m;
    m.kind = "violation";
    m.label = name(10 + k);
    m.time_s = 1.0;
    m.position_W = {0.5, 0.0, 1.0};
    item.markers.push_back(m);
    in.items.push_back(std::move(item));
  }
  return in;
}

std::string islandOf(const std::string& html) {
  const std::string open = "id=\"cfplan-data\">";
  const std::size_t from = html.find(open);
  if (from == std::string::npos) std::abort();
  const std::size_t to = html.find("</script>", from);
  if (to == std::string::npos) std::abort();
  return html.substr(from + open.size(), to - from - open.size());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  std::string names[12];
  for (std::string& n : names) n = in.ConsumeRandomLengthString(64);
  const ReportInput hostile = reportWith([&](int k) { return names[k]; });
  // The reference page and its counts, once: the page embeds three.js (0.6 MB).
  static const ReportInput plain = reportWith([](int k) { return "name" + std::to_string(k); });
  static const std::string reference = cfplan::report::htmlReport(plain);
  static const std::string svg_reference = cfplan::report::svgPicture(plain);
  static constexpr std::string_view kTags[] = {"<script", "</script", "<!--", "<SCRIPT", "</SCRIPT"};
  static const auto reference_counts = [] {
    std::array<std::size_t, std::size(kTags)> n{};
    for (std::size_t k = 0; k < n.size(); ++k) n[k] = count(reference, kTags[k]);
    return n;
  }();

  const std::string html = cfplan::report::htmlReport(hostile);
  if (islandOf(html).find('<') != std::string::npos) std::abort();
  for (std::size_t k = 0; k < std::size(kTags); ++k) {
    if (count(html, kTags[k]) != reference_counts[k]) std::abort();
  }
  const std::string svg = cfplan::report::svgPicture(hostile);
  if (count(svg, "<") != count(svg_reference, "<")) std::abort();
  return 0;
}
