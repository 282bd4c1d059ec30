#include "solvers/tsplib.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace cfplan::solvers {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// Headers write both `KEY: value` and `KEY : value`.
bool splitHeader(const std::string& line, std::string& key, std::string& value) {
  const auto colon = line.find(':');
  if (colon == std::string::npos) return false;
  key = trim(line.substr(0, colon));
  value = trim(line.substr(colon + 1));
  return true;
}

}  // namespace

DistanceMatrix TsplibInstance::roundedDistances() const {
  return DistanceMatrix::fromFunction(points.size(), [this](std::size_t i, std::size_t j) {
    return std::floor((points[i] - points[j]).norm() + 0.5);
  });
}

TsplibInstance readTsplib(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open TSPLIB file");
  TsplibInstance inst;
  std::size_t dimension = 0;
  std::string line;
  int line_no = 0;
  bool in_coords = false;
  std::vector<bool> seen;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t == "EOF") break;
    const auto where = path + ":" + std::to_string(line_no) + ": ";
    if (!in_coords) {
      if (t == "NODE_COORD_SECTION") {
        if (dimension == 0) throw InputError(where + "NODE_COORD_SECTION before DIMENSION");
        if (inst.edge_weight_type != "EUC_2D" && inst.edge_weight_type != "EUC_3D") {
          throw InputError(where + "unsupported EDGE_WEIGHT_TYPE '" + inst.edge_weight_type + "'");
        }
        inst.points.assign(dimension, Eigen::Vector3d::Zero());
        seen.assign(dimension, false);
        in_coords = true;
        continue;
      }
      std::string key, value;
      if (!splitHeader(t, key, value)) throw InputError(where + "expected KEY: value, got '" + t + "'");
      if (key == "NAME") inst.name = value;
      else if (key == "TYPE" && value != "TSP") throw InputError(where + "TYPE " + value + " is not TSP");
      else if (key == "DIMENSION") dimension = std::stoul(value);
      else if (key == "EDGE_WEIGHT_TYPE") inst.edge_weight_type = value;
      continue;
    }
    std::istringstream row(t);
    std::size_t id = 0;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    row >> id >> p.x() >> p.y();
    if (inst.edge_weight_type == "EUC_3D") row >> p.z();
    if (!row || id < 1 || id > dimension || seen[id - 1]) {
      throw InputError(where + "bad node line '" + t + "'");
    }
    seen[id - 1] = true;
    inst.points[id - 1] = p;
  }
  if (!in_coords) throw InputError(path + ": no NODE_COORD_SECTION");
  for (std::size_t i = 0; i < dimension; ++i) {
    if (!seen[i]) throw InputError(path + ": node " + std::to_string(i + 1) + " has no coordinates");
  }
  return inst;
}

std::vector<std::size_t> readTsplibTour(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open TSPLIB tour file");
  std::string line;
  bool in_tour = false;
  std::vector<std::size_t> tour;
  while (std::getline(in, line)) {
    const std::string t = trim(line);
    if (!in_tour) {
      in_tour = (t == "TOUR_SECTION");
      continue;
    }
    std::istringstream row(t);
    long id = 0;
    while (row >> id) {
      if (id == -1) return tour;
      if (id < 1) throw InputError(path + ": bad node id " + std::to_string(id));
      tour.push_back(static_cast<std::size_t>(id - 1));
    }
  }
  if (!in_tour) throw InputError(path + ": no TOUR_SECTION");
  return tour;
}

}  // namespace cfplan::solvers
