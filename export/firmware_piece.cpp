#include "export/firmware_piece.hpp"

namespace cfplan::firmware {

float firmwarePolyval(const std::array<float, 8>& p, float t) {
  float x = 0.0f;
  for (int k = 7; k >= 0; --k) x = x * t + p[static_cast<std::size_t>(k)];
  return x;
}

std::array<float, 4> firmwareEndValues(const FirmwarePiece& piece) {
  std::array<float, 4> end{};
  for (std::size_t a = 0; a < 4; ++a) end[a] = firmwarePolyval(piece.axes[a], piece.duration_s);
  return end;
}

Segment toSegment(const FirmwarePiece& piece) {
  Segment s;
  s.duration_s = piece.duration_s;
  for (std::size_t a = 0; a < 4; ++a) {
    for (std::size_t k = 0; k < 8; ++k) s.axes[a].c[k] = piece.axes[a][k];
  }
  return s;
}

Trajectory toTrajectory(const std::vector<FirmwarePiece>& pieces) {
  std::vector<Segment> segments;
  segments.reserve(pieces.size());
  for (const auto& p : pieces) segments.push_back(toSegment(p));
  return Trajectory(std::move(segments));
}

}  // namespace cfplan::firmware
