// sarfid_bench: the SARFID benchmarks (scripts/bench_sarfid.sh runs them; docs/sarfid.md).
//
//   sarfid_bench real --gt ground_truth_tags.csv --conv DIR [--params F.yaml]
//       AdaRF real data (DIR/<experiment>/{R,P}.csv from scripts/adarf_to_sarfid.py): 2D errors of
//       SARFID uncalibrated, SARFID with the phase-centre offset calibrated on the other day
//       (181218 <-> 181219), and the plain per-channel hologram baseline, side by side.
//   sarfid_bench speed [--tags N] [--exhaustive N] [--params F.yaml]
//       synthetic robot reads: time per tag, ratio and agreement against an exhaustive 1 cm grid
//       over the same feasible volume (on the first --exhaustive tags, default 5: it is slow), a
//       210-tag round.
//   sarfid_bench paper
//       the paper's single tag at (-1.24, -0.88, 1.35) m, fixed vs rotating antennas.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "monitor_common/csv.h"
#include "monitor_common/options.h"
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

int Speed(int n_tags, int n_exhaustive, const SarfidOptions& options) {
  const monitor_sarfid::SyntheticPass pass = BenchPass();
  const SolverOptions o = BenchOptions(options.solver);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> ux(-0.5, 0.5), ud(0.3, 0.8), uz(0.9, 1.6);
  std::bernoulli_distribution side(0.5);
  struct Case {
    Eigen::Vector3d p;
    std::vector<Observation> reads;
  };
  std::vector<Case> cases;
  double n_reads = 0.0;
  for (int i = 0; i < n_tags; ++i) {
    const double y = (side(rng) ? 1.0 : -1.0) * ud(rng);
    Case c{Eigen::Vector3d(ux(rng), y, uz(rng)), {}};
    c.reads = monitor_sarfid::SimulateTagReads(c.p, pass, &rng);
    n_reads += c.reads.size();
    cases.push_back(std::move(c));
  }
  std::printf(
      "synthetic: %d tags, %.0f reads per tag on average, rotating arms, 0.10 m/s, phase "
      "noise %.2f rad, 4 channels\n",
      n_tags, n_reads / n_tags, pass.phase_noise_rad);
  std::vector<double> errors, times, ex_times;
  int agree = 0, compared = 0;
  for (const Case& c : cases) {
    auto start = Clock::now();
    const TagEstimate t = monitor_sarfid::SolveTag(c.reads, o);
    times.push_back(Seconds(start));
    errors.push_back((t.p_world - c.p).norm());
    if (compared >= n_exhaustive) continue;
    // Exhaustive 1 cm grid over the same feasible volume, same matching function.
    start = Clock::now();
    const std::vector<Observation> strong = monitor_sarfid::StrongReads(c.reads, o.rssi_window_db);
    monitor_sarfid::MatchingFunction f(strong, o);
    const Box box = monitor_sarfid::FeasibleBox(f, o, std::nullopt);
    double best = 0.0;
    const Eigen::Vector3d ex = monitor_sarfid::ExhaustiveGridSearch(f, o, box, 0.01, &best);
    ex_times.push_back(Seconds(start));
    ++compared;
    // Within 1 cm of the exhaustive optimum, or at least as good (a 1 cm grid cell is 1 cm wide).
    if ((ex - t.p_world).norm() <= 0.01 + 1e-9 || f.Evaluate(t.p_world) >= best) ++agree;
  }
  std::printf("SARFID: 3D error median %.2f cm, P90 %.2f cm, max %.2f cm\n",
              100 * Percentile(errors, 0.5), 100 * Percentile(errors, 0.9),
              100 * Percentile(errors, 1.0));
  std::printf(
      "time per tag (one core): median %.2f ms, P90 %.2f ms; exhaustive 1 cm grid median "
      "%.1f ms; ratio of medians %.0fx\n",
      1e3 * Percentile(times, 0.5), 1e3 * Percentile(times, 0.9), 1e3 * Percentile(ex_times, 0.5),
      Percentile(ex_times, 0.5) / Percentile(times, 0.5));
  std::printf(
      "optimum within 1 cm of the exhaustive one (or scoring at least as high): %d/%d "
      "(%.1f %%)\n",
      agree, compared, 100.0 * agree / compared);
  // A round: 210 tags solved one after the other.
  std::vector<Case> round;
  for (int i = 0; i < 210; ++i) round.push_back(cases[i % cases.size()]);
  const auto start = Clock::now();
  for (const Case& c : round) monitor_sarfid::SolveTag(c.reads, o);
  std::printf("210 tags solved in %.3f s (one core)\n", Seconds(start));
  return 0;
}

int Paper() {
  const Eigen::Vector3d tag(-1.24, -0.88, 1.35);
  for (const char* mode : {"fixed", "rotating"}) {
    monitor_sarfid::SyntheticPass pass = BenchPass();
    pass.motion.mode = mode;
    pass.max_range_m = 1.5;
    SolverOptions o;
    o.max_range_m = 1.5;
    std::mt19937 rng(7);
    const auto reads = monitor_sarfid::SimulateTagReads(tag, pass, &rng);
    const TagEstimate t = monitor_sarfid::SolveTag(reads, o);
    const Eigen::Vector3d e = t.p_world - tag;
    std::printf(
        "paper tag (-1.24, -0.88, 1.35) m, %-8s antennas: %zu reads, estimate (%.3f, %.3f, "
        "%.3f) m, error (%+.3f, %+.3f, %+.3f) m, sigma (%.3f, %.3f, %.3f) m, aperture "
        "(%.2f, %.2f, %.2f) m, status %s\n",
        mode, reads.size(), t.p_world.x(), t.p_world.y(), t.p_world.z(), e.x(), e.y(), e.z(),
        t.sigma.x(), t.sigma.y(), t.sigma.z(), t.aperture.x(), t.aperture.y(), t.aperture.z(),
        monitor_sarfid::StatusName(t.status));
  }
  return 0;
}

int Usage() {
  std::cerr << "usage: sarfid_bench real --gt GT.csv --conv DIR [--params F.yaml] [--verbose 1]\n"
               "       sarfid_bench speed [--tags N] [--exhaustive N] [--params F.yaml]\n"
               "       sarfid_bench paper\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return Usage();
  const std::string mode = argv[1];
  std::map<std::string, std::string> args;
  for (int i = 2; i < argc; i += 2) {
    if (i + 1 >= argc || std::string(argv[i]).rfind("--", 0) != 0) return Usage();
    args[argv[i]] = argv[i + 1];
  }
  try {
    SarfidOptions options;
    if (args.count("--params")) {
      options = monitor_common::OptionsFromYamlFile<SarfidOptions>(args["--params"]);
    }
    if (mode == "real") {
      if (!args.count("--gt") || !args.count("--conv")) return Usage();
      return Real(args["--gt"], args["--conv"], options,
                  args.count("--verbose") && args["--verbose"] == "1");
    }
    if (mode == "speed") {
      return Speed(args.count("--tags") ? std::stoi(args["--tags"]) : 100,
                   args.count("--exhaustive") ? std::stoi(args["--exhaustive"]) : 5, options);
    }
    if (mode == "paper") return Paper();
    return Usage();
  } catch (const std::exception& e) {
    std::cerr << "sarfid_bench: " << e.what() << std::endl;
    return 1;
  }
}
