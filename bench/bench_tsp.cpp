// Waypoint-ordering GA against the TSPLIB instances with known optima (shared/data/tsplib):
// one class, closed tour, TSPLIB rounding (nint of the Euclidean distance). For each instance,
// 5 seeds; the table gives the median and worst gap to the optimum and the median wall time.
// Then the priority variant: the same instances with start = node 1 and the other nodes split
// into 3 classes by index blocks, against the best tour any of the runs found (plus one long run).
//
// Last, the ordered clustered TSP of Ahmed (2014) with its proven optima (shared/notes/tsp.md,
// table 2.3): depot = node 1, clusters by consecutive labels, closed tour.
//
// Usage: bench_tsp [--seeds N] [--plain | --priority | --octsp] [--open] [instance ...]
// (--open: the priority variant ends at the last waypoint instead of returning.)
// Targets (issue 6): median gap <= 0.05 % within 0.5 s up to 200 nodes, <= 0.5 % within 10 s
// for rat783 and pr1002. Measured on the shared 2-core machine (load ~3, Release, 12 Dec 2026):
// median gap 0.000 % on all 14 instances; worst single run 0.236 % (lin318); median times
// 0.04-0.14 s up to 200 nodes, 2.3 s (rat783) and 4.4 s (pr1002). Priority variant: median gap
// 0.000 % to the best known everywhere; the four proven OCTSP optima are hit by 19 of 20 runs.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "solvers/tsp.hpp"
#include "solvers/tsplib.hpp"

namespace {

using cfplan::solvers::RouteEnd;
using cfplan::solvers::solveTsp;
using cfplan::solvers::TspOptions;
using cfplan::solvers::TspProblem;

struct Instance {
  const char* name;
  double optimum;
};

// Known optima from shared/data/tsplib/README.md.
const Instance kInstances[] = {
    {"eil51", 426},     {"berlin52", 7542},  {"st70", 675},      {"eil101", 629},
    {"kroA100", 21282}, {"ch150", 6528},     {"kroA200", 29368}, {"a280", 2579},
    {"lin318", 42029},  {"pr439", 107217},   {"pcb442", 50778},  {"rat575", 6773},
    {"rat783", 8806},   {"pr1002", 259045},
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double budgetFor(std::size_t n) { return n <= 200 ? 0.5 : 10.0; }

struct Run {
  double length = 0.0;
  double seconds = 0.0;
  int generations = 0;
};

Run solveOnce(const TspProblem& p, std::uint64_t seed, double budget_s, int population = 0) {
  TspOptions o;
  o.seed = seed;
  o.time_limit_s = budget_s;
  o.population = population;
  const auto s = solveTsp(p, o);
  return {s.length_m, s.seconds, s.generations};
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 5;
  bool plain = false, priority = false, octsp = false, open_end = false;
  std::vector<std::string> only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc) seeds = std::atoi(argv[++i]);
    else if (a == "--plain") plain = true;
    else if (a == "--priority") priority = true;
    else if (a == "--octsp") octsp = true;
    else if (a == "--open") open_end = true;
    else only.push_back(a);
  }
  if (!plain && !priority && !octsp) plain = priority = octsp = true;
  const std::string dir = std::string(CFPLAN_SHARED_DIR) + "/data/tsplib/";
  const auto wanted = [&](const char* name) {
    return only.empty() || std::find(only.begin(), only.end(), name) != only.end();
  };

  if (plain) {
    std::printf("Plain TSP (closed tour, TSPLIB rounding), %d seeds per instance\n", seeds);
    std::printf("%-9s %5s %8s %10s %9s %9s %6s %8s %6s\n", "instance", "N", "opt", "median", "gap_med%",
                "gap_max%", "hits", "med_s", "gens");
    for (const auto& inst : kInstances) {
      if (!wanted(inst.name)) continue;
      const auto tsp = cfplan::solvers::readTsplib(dir + inst.name + ".tsp");
      const auto p = TspProblem::closedTour(tsp.roundedDistances());
      std::vector<double> gaps, times, lens, gens;
      int hits = 0;
      for (int s = 1; s <= seeds; ++s) {
        const Run r = solveOnce(p, static_cast<std::uint64_t>(s), budgetFor(tsp.points.size()));
        const double gap = 100.0 * (r.length - inst.optimum) / inst.optimum;
        gaps.push_back(gap);
        times.push_back(r.seconds);
        lens.push_back(r.length);
        gens.push_back(r.generations);
        hits += r.length <= inst.optimum + 0.5;
      }
      std::printf("%-9s %5zu %8.0f %10.1f %9.3f %9.3f %3d/%-2d %8.3f %6.0f\n", inst.name, tsp.points.size(),
                  inst.optimum, median(lens), median(gaps), *std::max_element(gaps.begin(), gaps.end()), hits,
                  seeds, median(times), median(gens));
      std::fflush(stdout);
    }
  }

  if (priority) {
    std::printf("\nPriority variant (start = node 1, 3 classes by index blocks, %s), %d seeds\n",
                open_end ? "open end" : "return", seeds);
    std::printf("%-9s %5s %12s %10s %9s %9s %6s %8s\n", "instance", "N", "ref", "median", "gap_med%", "gap_max%",
                "hits", "med_s");
    for (const auto& inst : kInstances) {
      if (!wanted(inst.name)) continue;
      const auto tsp = cfplan::solvers::readTsplib(dir + inst.name + ".tsp");
      const std::size_t n = tsp.points.size();
      std::vector<int> pr(n - 1);
      for (std::size_t i = 0; i < n - 1; ++i) pr[i] = 1 + static_cast<int>(3 * i / (n - 1));
      const auto p = TspProblem::fromMatrix(tsp.roundedDistances(),
                                            open_end ? RouteEnd::kOpen : RouteEnd::kReturnToStart, pr);
      std::vector<double> lens, times;
      for (int s = 1; s <= seeds; ++s) {
        const Run r = solveOnce(p, static_cast<std::uint64_t>(s), budgetFor(n));
        lens.push_back(r.length);
        times.push_back(r.seconds);
      }
      // Reference: the best of these runs and of one long run with a larger population.
      const Run long_run = solveOnce(p, 1000, 4 * budgetFor(n), 300);
      const double ref = std::min(long_run.length, *std::min_element(lens.begin(), lens.end()));
      std::vector<double> gaps;
      int hits = 0;
      for (double l : lens) {
        gaps.push_back(100.0 * (l - ref) / ref);
        hits += l <= ref + 0.5;
      }
      std::printf("%-9s %5zu %12.1f %10.1f %9.3f %9.3f %3d/%-2d %8.3f\n", inst.name, n, ref, median(lens),
                  median(gaps), *std::max_element(gaps.begin(), gaps.end()), hits, seeds, median(times));
      std::fflush(stdout);
    }
  }
  if (octsp) {
    struct Clustered {
      const char* name;
      std::vector<int> sizes;
      double optimum;
    };
    const Clustered cases[] = {{"berlin52", {25, 26}, 10422},
                               {"st70", {34, 35}, 916},
                               {"kroA100", {24, 25, 25, 25}, 45543},
                               {"eil101", {25, 25, 25, 25}, 1080}};
    std::printf("\nOrdered clustered TSP (Ahmed 2014 clusters, proven optima), %d seeds\n", seeds);
    std::printf("%-9s %12s %8s %10s %9s %9s %6s %8s\n", "instance", "clusters", "opt", "median", "gap_med%",
                "gap_max%", "hits", "med_s");
    for (const auto& c : cases) {
      if (!wanted(c.name)) continue;
      const auto tsp = cfplan::solvers::readTsplib(dir + c.name + ".tsp");
      std::vector<int> pr;
      std::string label;
      for (std::size_t k = 0; k < c.sizes.size(); ++k) {
        pr.insert(pr.end(), static_cast<std::size_t>(c.sizes[k]), static_cast<int>(k) + 1);
        if (k > 0) label += ',';
        label += std::to_string(c.sizes[k]);
      }
      const auto p = TspProblem::fromMatrix(tsp.roundedDistances(), RouteEnd::kReturnToStart, pr);
      std::vector<double> gaps, lens, times;
      int hits = 0;
      for (int s = 1; s <= seeds; ++s) {
        const Run r = solveOnce(p, static_cast<std::uint64_t>(s), budgetFor(tsp.points.size()));
        lens.push_back(r.length);
        times.push_back(r.seconds);
        gaps.push_back(100.0 * (r.length - c.optimum) / c.optimum);
        hits += r.length <= c.optimum + 0.5;
      }
      std::printf("%-9s %12s %8.0f %10.1f %9.3f %9.3f %3d/%-2d %8.3f\n", c.name, label.c_str(), c.optimum,
                  median(lens), median(gaps), *std::max_element(gaps.begin(), gaps.end()), hits, seeds,
                  median(times));
      std::fflush(stdout);
    }
  }
  return 0;
}
