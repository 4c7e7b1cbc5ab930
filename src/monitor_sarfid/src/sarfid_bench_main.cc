// sarfid_bench: the SARFID benchmarks (scripts/bench_sarfid.sh runs them; docs/sarfid.md).
//
//   sarfid_bench real --gt ground_truth_tags.csv --conv DIR [--params F.yaml]
//       AdaRF real data (DIR/<experiment>/{R,P}.csv from scripts/adarf_to_sarfid.py): 2D errors of
//       SARFID uncalibrated, SARFID with the phase-centre offset calibrated on the other day
//       (181218 <-> 181219), and the plain per-channel hologram baseline, side by side.
//   sarfid_bench speed [--tags N] [--exhaustive N] [--params F.yaml] [--verbose 1]
//       synthetic robot reads: time per tag, ratio and agreement against an exhaustive 1 cm grid
//       over the same feasible volume (on the first --exhaustive tags, default 5: it is slow), a
//       210-tag round.
//   sarfid_bench paper
//       the paper's single tag at (-1.24, -0.88, 1.35) m, fixed vs rotating antennas.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <initializer_list>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "monitor_common/command_line.h"
#include "monitor_common/csv.h"
#include "monitor_common/options.h"
#include "monitor_common/tool_main.h"
#include "monitor_sarfid/offline.h"
#include "monitor_sarfid/sarfid.h"
#include "monitor_sarfid/synthetic.h"

namespace {

using monitor_sarfid::Box;
using monitor_sarfid::Observation;
using monitor_sarfid::SarfidOptions;
using monitor_sarfid::SolverOptions;
using monitor_sarfid::TagEstimate;
using monitor_sarfid::TagStatus;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// CPU time of this thread [s]: "time on one core", insensitive to other processes sharing the
// machine (wall times are printed next to it).
double ThreadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const size_t j = std::min(v.size() - 1, i + 1);
  return v[i] + (pos - i) * (v[j] - v[i]);
}

double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / v.size();
}

double Std(const std::vector<double>& v) {
  const double m = Mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return v.size() < 2 ? 0.0 : std::sqrt(s / (v.size() - 1));
}

struct RealTag {
  std::string experiment, epc;
  Eigen::Vector3d truth;
  std::vector<Observation> reads;
};

struct Errors {
  std::vector<double> e2d, ex, ey;
  int failed = 0;
  void Add(const TagEstimate& t, const Eigen::Vector3d& truth) {
    if (t.status == TagStatus::kInsufficient) {
      ++failed;
      return;
    }
    ex.push_back(t.p_world.x() - truth.x());
    ey.push_back(t.p_world.y() - truth.y());
    e2d.push_back(std::hypot(ex.back(), ey.back()));
  }
  void Print(const char* name) const {
    std::printf(
        "%-44s n %3zu (failed %d)  2D error median %5.2f cm  P90 %5.2f cm  mean %5.2f cm  "
        "x bias %+5.2f (std %4.2f) cm  y bias %+5.2f (std %4.2f) cm\n",
        name, e2d.size(), failed, 100 * Percentile(e2d, 0.5), 100 * Percentile(e2d, 0.9),
        100 * Mean(e2d), 100 * Mean(ex), 100 * Std(ex), 100 * Mean(ey), 100 * Std(ey));
  }
};

int Real(const std::string& gt_path, const std::string& conv, const SarfidOptions& options,
         bool verbose) {
  // The plane of the tags: z = 0, y > 0 (DESIGN: --volume with zmin == zmax).
  Box volume;
  volume.min = Eigen::Vector3d(-0.5, 0.05, 0.0);
  volume.max = Eigen::Vector3d(1.5, 2.0, 0.0);
  monitor_common::CsvReader gt(gt_path, {"experiment", "epc", "x_m", "y_m", "z_m"});
  std::map<std::string, std::vector<std::pair<std::string, Eigen::Vector3d>>> truth;
  while (gt.Next()) {
    truth[gt.Str(gt.Column("experiment"))].emplace_back(
        gt.Str(gt.Column("epc")),
        Eigen::Vector3d(gt.Double(gt.Column("x_m")), gt.Double(gt.Column("y_m")),
                        gt.Double(gt.Column("z_m"))));
  }
  std::vector<RealTag> tags;
  for (const auto& [experiment, list] : truth) {
    const std::string dir = conv + "/" + experiment;
    const auto poses = monitor_sarfid::LoadAntennaPoses(dir + "/P.csv");
    monitor_sarfid::ReadCounts counts;
    auto reads = monitor_sarfid::LoadReads(dir + "/R.csv", poses, &counts);
    for (const auto& [epc, p] : list) {
      std::string key = epc;
      for (char& c : key) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      tags.push_back({experiment, key, p, reads[key]});
    }
  }
  std::printf(
      "AdaRF D1: %zu experiments, %zu tags, search plane z = 0, x in [%.2f, %.2f], y in "
      "[%.2f, %.2f] m\n",
      truth.size(), tags.size(), volume.min.x(), volume.max.x(), volume.min.y(), volume.max.y());

  // Uncalibrated SARFID and the hologram baseline.
  Errors sarfid, hologram;
  std::map<std::string, std::vector<double>> y_error_by_day;
  std::vector<TagEstimate> uncalibrated;
  double t_sarfid = 0.0, t_hologram = 0.0;
  for (const RealTag& tag : tags) {
    auto start = Clock::now();
    const TagEstimate t = monitor_sarfid::SolveTag(tag.reads, options.solver, volume);
    t_sarfid += Seconds(start);
    sarfid.Add(t, tag.truth);
    uncalibrated.push_back(t);
    if (t.status != TagStatus::kInsufficient) {
      y_error_by_day[tag.experiment.substr(0, 6)].push_back(t.p_world.y() - tag.truth.y());
    }
    start = Clock::now();
    const TagEstimate h = monitor_sarfid::SolveTagHologram(tag.reads, options.solver, volume);
    t_hologram += Seconds(start);
    hologram.Add(h, tag.truth);
    if (verbose) {
      std::printf(
          "  %s %s truth (%.2f, %.2f): SARFID error (%+.3f, %+.3f) q %.3f sigma (%.3f, "
          "%.3f) %s; hologram error (%+.3f, %+.3f)\n",
          tag.experiment.c_str(), tag.epc.substr(20).c_str(), tag.truth.x(), tag.truth.y(),
          t.p_world.x() - tag.truth.x(), t.p_world.y() - tag.truth.y(), t.quality, t.sigma.x(),
          t.sigma.y(), monitor_sarfid::StatusName(t.status), h.p_world.x() - tag.truth.x(),
          h.p_world.y() - tag.truth.y());
    }
  }
  // Phase-centre offset along the boresight, estimated on one day, applied to the other: moving
  // every antenna position by o along the boresight (+y here) moves the optimum by o, so the
  // estimate is minus the median y error of that day.
  std::map<std::string, double> offset_for_day;
  for (const auto& [day, errors] : y_error_by_day) {
    for (const auto& [other, other_errors] : y_error_by_day) {
      if (other != day) offset_for_day[other] = -Percentile(errors, 0.5);
    }
  }
  Errors calibrated;
  for (const RealTag& tag : tags) {
    SolverOptions o = options.solver;
    const std::string day = tag.experiment.substr(0, 6);
    o.phase_center_offset_m += offset_for_day.count(day) ? offset_for_day[day] : 0.0;
    calibrated.Add(monitor_sarfid::SolveTag(tag.reads, o, volume), tag.truth);
  }
  hologram.Print("hologram baseline (per channel, 1 mm grid)");
  sarfid.Print("SARFID, uncalibrated");
  for (const auto& [day, offset] : offset_for_day) {
    std::printf("phase-centre offset for day %s, estimated on the other day: %+.2f cm\n",
                day.c_str(), 100 * offset);
  }
  calibrated.Print("SARFID, phase centre calibrated (other day)");
  std::printf("time per tag: SARFID %.1f ms, hologram %.1f ms (%.0f reads per tag on average)\n",
              1e3 * t_sarfid / tags.size(), 1e3 * t_hologram / tags.size(), [&] {
                double n = 0;
                for (const auto& t : tags) n += t.reads.size();
                return n / tags.size();
              }());
  return 0;
}

monitor_sarfid::SyntheticPass BenchPass() {
  monitor_sarfid::SyntheticPass pass;
  pass.x_start_m = -3.0;
  pass.duration_s = 60.0;
  return pass;
}

// Options matched to the generator's geometry (maximum read range 1.2 m).
SolverOptions BenchOptions(SolverOptions o) {
  o.max_range_m = 1.2;
  return o;
}

// The exhaustive reference of one tag: the same matching function and feasible volume, a 1 cm
// grid, then the solver's refinement from the best cell.
struct Reference {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double value = 0.0;
  double seconds = 0.0;
};

Reference Exhaustive(const std::vector<Observation>& reads, const SolverOptions& o,
                     const std::optional<Box>& volume) {
  Reference r;
  const double start = ThreadCpuSeconds();
  const std::vector<Observation> strong = monitor_sarfid::SolverReads(reads, o);
  const monitor_sarfid::MatchingFunction f(strong, o);
  const Box box = monitor_sarfid::FeasibleBox(f, o, volume);
  double best = 0.0;
  const Eigen::Vector3d cell = monitor_sarfid::ExhaustiveGridSearch(f, o, box, 0.01, &best);
  r.p = monitor_sarfid::RefinePeak(f, o, box, cell, &r.value);
  r.seconds = ThreadCpuSeconds() - start;
  return r;
}

SolverOptions Unbalanced(SolverOptions o) {
  o.balanced_aperture.enabled = false;
  return o;
}

// Agreement of the solver's search optimum with the exhaustive one, over the tags compared.
struct Agreement {
  int compared = 0, within = 0, within_or_higher = 0;
  double solver_s = 0.0, exhaustive_s = 0.0;
  void Add(const TagEstimate& t, double solve_s, const Reference& r) {
    if (t.status == TagStatus::kInsufficient) return;
    ++compared;
    const bool close = (t.search_peak - r.p).norm() <= 0.01;
    within += close;
    within_or_higher += close || t.search_value >= r.value - 1e-6;
    solver_s += solve_s;
    exhaustive_s += r.seconds;
  }
  void Print() const {
    std::printf(
        "exhaustive 1 cm grid (same function and volume, then the same refinement): %.1f ms CPU "
        "per tag vs the search on every read (balanced aperture off) %.3f ms, ratio %.0fx; search "
        "optimum within 1 cm of the exhaustive one: %d/%d "
        "(%.1f %%), within 1 cm or scoring higher: %d/%d (%.1f %%)\n",
        1e3 * exhaustive_s / std::max(1, compared), 1e3 * solver_s / std::max(1, compared),
        exhaustive_s / std::max(1e-12, solver_s), within, compared,
        100.0 * within / std::max(1, compared), within_or_higher, compared,
        100.0 * within_or_higher / std::max(1, compared));
  }
};

int Speed(int n_tags, int n_exhaustive, const SarfidOptions& options, bool verbose) {
  const SolverOptions o = BenchOptions(options.solver);
  std::uniform_real_distribution<double> ux(-0.5, 0.5), ud(0.3, 0.8), uz(0.9, 1.6);
  std::bernoulli_distribution side(0.5);
  struct Case {
    Eigen::Vector3d p;
    std::vector<Observation> reads;
  };
  auto make = [&](int n, int reads_per_tag, unsigned seed) {
    monitor_sarfid::SyntheticPass pass = BenchPass();
    pass.reads_per_tag = reads_per_tag;
    std::mt19937 rng(seed);
    std::vector<Case> cases;
    for (int i = 0; i < n; ++i) {
      const double y = (side(rng) ? 1.0 : -1.0) * ud(rng);
      Case c{Eigen::Vector3d(ux(rng), y, uz(rng)), {}};
      c.reads = monitor_sarfid::SimulateTagReads(c.p, pass, &rng);
      cases.push_back(std::move(c));
    }
    return cases;
  };
  // The paper's sample: 172 reads per tag.
  const std::vector<Case> cases = make(n_tags, 172, 2024);
  double n_reads = 0.0;
  for (const Case& c : cases) n_reads += c.reads.size();
  std::printf(
      "synthetic: %d tags, %.0f reads per tag on average, rotating arms, 0.10 m/s, phase "
      "noise %.2f rad, 4 channels, max_range_m %.1f\n",
      n_tags, n_reads / n_tags, BenchPass().phase_noise_rad, o.max_range_m);
  std::vector<double> errors, times, wall;
  Agreement agreement;
  double evaluations = 0.0;
  for (const Case& c : cases) {
    const auto start = Clock::now();
    const double cpu_start = ThreadCpuSeconds();
    const TagEstimate t = monitor_sarfid::SolveTag(c.reads, o);
    times.push_back(ThreadCpuSeconds() - cpu_start);
    wall.push_back(Seconds(start));
    evaluations += t.evaluations;
    errors.push_back((t.p_world - c.p).norm());
    if (verbose && errors.back() > 0.1) {
      const Reference r = Exhaustive(c.reads, o, std::nullopt);
      std::printf(
          "  tag %zu at (%.3f, %.3f, %.3f) m: error %.1f cm, status %s%s%s, quality %.4f, search "
          "optimum %.4f; exhaustive optimum %.4f at %.1f cm from the truth\n",
          errors.size() - 1, c.p.x(), c.p.y(), c.p.z(), 100 * errors.back(),
          monitor_sarfid::StatusName(t.status), t.reason.empty() ? "" : ": ", t.reason.c_str(),
          t.quality, t.search_value, r.value, 100 * (r.p - c.p).norm());
    }
    if (agreement.compared < n_exhaustive) {
      // The search is compared on every read (the balanced-aperture re-solve changes the reads
      // and the volume).
      const double cpu = ThreadCpuSeconds();
      const TagEstimate search = monitor_sarfid::SolveTag(c.reads, Unbalanced(o));
      const double search_s = ThreadCpuSeconds() - cpu;
      agreement.Add(search, search_s, Exhaustive(c.reads, o, std::nullopt));
    }
  }
  std::printf("SARFID: 3D error median %.2f cm, P90 %.2f cm, max %.2f cm\n",
              100 * Percentile(errors, 0.5), 100 * Percentile(errors, 0.9),
              100 * Percentile(errors, 1.0));
  std::printf(
      "time per tag (172 reads, CPU time on one core): median %.3f ms, P90 %.3f ms, mean %.3f "
      "ms (wall median %.3f ms); %.0f evaluations per tag\n",
      1e3 * Percentile(times, 0.5), 1e3 * Percentile(times, 0.9), 1e3 * Mean(times),
      1e3 * Percentile(wall, 0.5), evaluations / cases.size());
  if (n_exhaustive > 0) agreement.Print();
  // A round of setup A or B: 210 tags of ~175 reads solved one after the other.
  const std::vector<Case> round = make(210, 175, 2025);
  const auto start = Clock::now();
  const double cpu_start = ThreadCpuSeconds();
  for (const Case& c : round) monitor_sarfid::SolveTag(c.reads, o);
  std::printf("round: 210 tags x 175 reads solved in %.3f s CPU time on one core (%.3f s wall)\n",
              ThreadCpuSeconds() - cpu_start, Seconds(start));
  return 0;
}

// A simulator export (sim_export --out DIR): every tag of DIR/reads.csv solved on the
// ground-truth antenna poses, 3D errors against DIR/tags_ground_truth.csv, time, and (exhaustive)
// the agreement with the exhaustive grid over all tags.
int Sim(const std::string& dir, bool exhaustive, bool verbose, const SarfidOptions& options,
        const std::string& only_epcs) {
  const auto poses = monitor_sarfid::LoadAntennaPoses(dir + "/antenna_poses.csv");
  monitor_sarfid::ReadCounts counts;
  const auto reads = monitor_sarfid::LoadReads(dir + "/reads.csv", poses, &counts);
  std::map<std::string, Eigen::Vector3d> truth;
  monitor_common::CsvReader gt(dir + "/tags_ground_truth.csv", {"epc", "x", "y", "z"});
  while (gt.Next()) {
    std::string epc = gt.Str(gt.Column("epc"));
    for (char& c : epc) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    truth[epc] = Eigen::Vector3d(gt.Double(gt.Column("x")), gt.Double(gt.Column("y")),
                                 gt.Double(gt.Column("z")));
  }
  std::vector<double> e3, ez, times;
  int ok = 0, ambiguous = 0, insufficient = 0;
  double n_reads = 0.0, total_s = 0.0;
  Agreement agreement;
  for (const auto& [epc, tag_reads] : reads) {
    const auto it = truth.find(epc);
    if (it == truth.end()) continue;
    if (!only_epcs.empty() && only_epcs.find(epc) == std::string::npos) continue;
    n_reads += tag_reads.size();
    const double start = ThreadCpuSeconds();
    const TagEstimate t = monitor_sarfid::SolveTag(tag_reads, options.solver);
    times.push_back(ThreadCpuSeconds() - start);
    total_s += times.back();
    (t.status == TagStatus::kOk          ? ok
     : t.status == TagStatus::kAmbiguous ? ambiguous
                                         : insufficient)++;
    if (t.status != TagStatus::kInsufficient) {
      e3.push_back((t.p_world - it->second).norm());
      ez.push_back(std::abs(t.p_world.z() - it->second.z()));
    }
    if (verbose) {
      std::map<int, int> per_antenna;
      for (const Observation& o : tag_reads) ++per_antenna[o.antenna];
      std::string antennas;
      for (const auto& [a, c] : per_antenna) {
        antennas += (antennas.empty() ? "" : " ") + std::to_string(a) + ":" + std::to_string(c);
      }
      const Eigen::Vector3d e = t.p_world - it->second;
      std::printf(
          "  tag %s %-12s error %6.1f cm (%+.1f, %+.1f, %+.1f) sigma (%.1f, %.1f, %.1f) cm, "
          "quality %.4f, reads %zu (used %d; per antenna %s), aperture (%.2f, %.2f, %.2f) m%s%s\n",
          epc.c_str(), monitor_sarfid::StatusName(t.status),
          t.status == TagStatus::kInsufficient ? 0.0 : 100 * e.norm(), 100 * e.x(), 100 * e.y(),
          100 * e.z(), 100 * t.sigma.x(), 100 * t.sigma.y(), 100 * t.sigma.z(), t.quality,
          tag_reads.size(), t.n_reads, antennas.c_str(), t.aperture.x(), t.aperture.y(),
          t.aperture.z(), t.reason.empty() ? "" : "; ", t.reason.c_str());
    }
    if (exhaustive) {
      const double cpu = ThreadCpuSeconds();
      const TagEstimate search = monitor_sarfid::SolveTag(tag_reads, Unbalanced(options.solver));
      const double search_s = ThreadCpuSeconds() - cpu;
      const Reference r = Exhaustive(tag_reads, options.solver, {});
      agreement.Add(search, search_s, r);
      if (verbose && search.status != TagStatus::kInsufficient &&
          (search.search_peak - r.p).norm() > 0.01) {
        std::printf(
            "  %s: search optimum %.4f at %.1f cm from the exhaustive one %.4f (truth error %.1f "
            "vs %.1f cm), %d evaluations, box %.2f x %.2f x %.2f m\n",
            epc.c_str(), search.search_value, 100 * (search.search_peak - r.p).norm(), r.value,
            100 * (search.search_peak - it->second).norm(), 100 * (r.p - it->second).norm(),
            search.evaluations, search.search_box.max.x() - search.search_box.min.x(),
            search.search_box.max.y() - search.search_box.min.y(),
            search.search_box.max.z() - search.search_box.min.z());
      }
    }
  }
  const int n = ok + ambiguous + insufficient;
  std::printf(
      "%s: %d tags (%d ok, %d ambiguous, %d insufficient), %.0f reads per tag; 3D error median "
      "%.2f cm, mean %.2f cm, P95 %.2f cm, max %.2f cm; |z error| median %.2f cm, max %.2f cm; "
      "CPU time per tag median %.3f ms, max %.3f ms, total %.3f s (one core)\n",
      dir.c_str(), n, ok, ambiguous, insufficient, n_reads / std::max(1, n),
      100 * Percentile(e3, 0.5), 100 * Mean(e3), 100 * Percentile(e3, 0.95),
      100 * Percentile(e3, 1.0), 100 * Percentile(ez, 0.5), 100 * Percentile(ez, 1.0),
      1e3 * Percentile(times, 0.5), 1e3 * Percentile(times, 1.0), total_s);
  if (exhaustive) agreement.Print();
  return 0;
}

int Paper() {
  const Eigen::Vector3d tag(-1.24, -0.88, 1.35);
  struct Case {
    const char* mode;
    std::vector<int> ports;
    const char* name;
  };
  for (const Case& c : {Case{"fixed", {1, 2, 3, 4}, "all four antennas"},
                        Case{"rotating", {1, 2, 3, 4}, "all four antennas"},
                        Case{"fixed", {3}, "upper right antenna #3 only"},
                        Case{"rotating", {3}, "upper right antenna #3 only"}}) {
    monitor_sarfid::SyntheticPass pass = BenchPass();
    pass.motion.mode = c.mode;
    pass.max_range_m = 1.5;
    pass.ports = c.ports;
    SolverOptions o;
    o.max_range_m = 1.5;
    std::mt19937 rng(7);
    const auto reads = monitor_sarfid::SimulateTagReads(tag, pass, &rng);
    const TagEstimate t = monitor_sarfid::SolveTag(reads, o);
    const Eigen::Vector3d e = t.p_world - tag;
    std::printf(
        "paper tag (-1.24, -0.88, 1.35) m, synthetic, %-8s arms, %s: %zu reads, error (%+.3f, "
        "%+.3f, %+.3f) m, sigma (%.3f, %.3f, %.3f) m, aperture (%.2f, %.2f, %.2f) m, status %s\n",
        c.mode, c.name, reads.size(), e.x(), e.y(), e.z(), t.sigma.x(), t.sigma.y(), t.sigma.z(),
        t.aperture.x(), t.aperture.y(), t.aperture.z(), monitor_sarfid::StatusName(t.status));
  }
  return 0;
}

// The paper's single tag in the simulator (test/paper_single_tag.yaml exported with
// sim_export --antennas fixed and rotating into FIXED_DIR and ROT_DIR): the reads of the straight
// leg (antenna y within 0.5 m of the leg at y = 3.0 m: one pass, as in the paper), which antennas
// read the tag, and the estimate with its error, sigma and status.
int PaperSim(const std::string& fixed_dir, const std::string& rotating_dir,
             const SarfidOptions& options) {
  for (const auto& [mode, dir] : {std::pair<std::string, std::string>{"fixed", fixed_dir},
                                  std::pair<std::string, std::string>{"rotating", rotating_dir}}) {
    const auto poses = monitor_sarfid::LoadAntennaPoses(dir + "/antenna_poses.csv");
    monitor_sarfid::ReadCounts counts;
    const auto reads = monitor_sarfid::LoadReads(dir + "/reads.csv", poses, &counts);
    monitor_common::CsvReader gt(dir + "/tags_ground_truth.csv", {"epc", "x", "y", "z"});
    if (!gt.Next()) throw std::runtime_error(dir + "/tags_ground_truth.csv: no tag");
    std::string epc = gt.Str(gt.Column("epc"));
    for (char& c : epc) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    const Eigen::Vector3d truth(gt.Double(gt.Column("x")), gt.Double(gt.Column("y")),
                                gt.Double(gt.Column("z")));
    std::vector<Observation> leg;
    std::map<int, std::pair<int, double>> per_antenna;  // reads, mean height
    if (reads.count(epc)) {
      for (const Observation& o : reads.at(epc)) {
        if (std::abs(o.p_world_antenna.y() - 3.0) > 0.5) continue;
        leg.push_back(o);
        per_antenna[o.antenna].first += 1;
        per_antenna[o.antenna].second += o.p_world_antenna.z();
      }
    }
    std::string antennas;
    for (const auto& [port, c] : per_antenna) {
      char text[64];
      std::snprintf(text, sizeof(text), "%s#%d %d reads (z %.2f m)", antennas.empty() ? "" : ", ",
                    port, c.first, c.second / c.first);
      antennas += text;
    }
    const TagEstimate t = monitor_sarfid::SolveTag(leg, options.solver);
    const Eigen::Vector3d e = t.p_world - truth;
    std::printf(
        "paper tag, simulator, %-8s antennas: %zu reads on the straight leg (%s); estimate "
        "(%.3f, %.3f, %.3f) m, error (%+.3f, %+.3f, %+.3f) m, 3D %.3f m, sigma (%.3f, %.3f, "
        "%.3f) m, aperture (%.2f, %.2f, %.2f) m, status %s%s%s\n",
        mode.c_str(), leg.size(), antennas.c_str(), t.p_world.x(), t.p_world.y(), t.p_world.z(),
        e.x(), e.y(), e.z(), e.norm(), t.sigma.x(), t.sigma.y(), t.sigma.z(), t.aperture.x(),
        t.aperture.y(), t.aperture.z(), monitor_sarfid::StatusName(t.status),
        t.reason.empty() ? "" : ": ", t.reason.c_str());
  }
  return 0;
}

constexpr const char* kUsage =
    "usage: sarfid_bench real --gt GT.csv --conv DIR [--params F.yaml] [--verbose 1]\n"
    "       sarfid_bench speed [--tags N] [--exhaustive N] [--params F.yaml] [--verbose 1]\n"
    "       sarfid_bench sim --dir DIR [--exhaustive 0|1] [--params F.yaml] [--verbose 1]\n"
    "                        [--epc EPC,EPC...]  (only those tags)\n"
    "       sarfid_bench paper\n"
    "       sarfid_bench paper-sim --fixed DIR --rotating DIR [--params F.yaml]";

// The flags a mode needs, as a usage error naming the first one missing.
void Require(const monitor_common::ParsedArgs& args, const std::string& mode,
             std::initializer_list<const char*> flags) {
  for (const char* f : flags) {
    if (!args.Has(f)) throw monitor_common::UsageError(mode + " needs " + f);
  }
}

}  // namespace

int main(int argc, char** argv) {
  // The mode comes first and takes the place of the program name for the flags (argv + 1);
  // without one (no argument, or a flag first: --help) the command line is parsed as it is.
  const bool has_mode = argc >= 2 && argv[1][0] != '-';
  const std::string mode = has_mode ? argv[1] : "";
  return monitor_common::RunTool(
      {"sarfid_bench",
       kUsage,
       {"--gt", "--conv", "--params", "--verbose", "--tags", "--exhaustive", "--dir", "--fixed",
        "--rotating", "--epc"}},
      has_mode ? argc - 1 : argc, has_mode ? argv + 1 : argv,
      [&](const monitor_common::ParsedArgs& args) {
        SarfidOptions options;
        if (args.Has("--params")) {
          options = monitor_common::OptionsFromYamlFile<SarfidOptions>(args.Get("--params"));
        }
        const bool verbose = args.Get("--verbose") == "1";
        if (mode == "real") {
          Require(args, mode, {"--gt", "--conv"});
          return Real(args.Get("--gt"), args.Get("--conv"), options, verbose);
        }
        if (mode == "speed") {
          return Speed(args.Integer("--tags", 100, 1, 100000),
                       args.Integer("--exhaustive", 5, 0, 100000), options, verbose);
        }
        if (mode == "sim") {
          Require(args, mode, {"--dir"});
          std::string epcs = args.Get("--epc", "");
          for (char& c : epcs) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
          return Sim(args.Get("--dir"), args.Get("--exhaustive") == "1", verbose, options, epcs);
        }
        if (mode == "paper") return Paper();
        if (mode == "paper-sim") {
          Require(args, mode, {"--fixed", "--rotating"});
          return PaperSim(args.Get("--fixed"), args.Get("--rotating"), options);
        }
        throw monitor_common::UsageError(mode.empty() ? "a mode is required"
                                                      : "unknown mode '" + mode + "'");
      });
}
