// carmen_noisy_odom --in LOG[.gz] --out LOG2[.gz] --seed S [--level default|harsh] [--params
// F.yaml] Rewrites the pose and odom fields of every laser line with corrupted odometry (noise
// model in monitor_map/odometry_noise.h); every other line is copied unchanged.
#include <zlib.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "monitor_common/atomic_file.h"
#include "monitor_common/csv.h"
#include "monitor_common/options.h"
#include "monitor_common/tool_main.h"
#include "monitor_map/carmen_log.h"
#include "monitor_map/odometry_noise.h"

namespace {

constexpr char kUsage[] =
    "usage: carmen_noisy_odom --in LOG[.gz] --out LOG2[.gz] --seed S "
    "[--level default|harsh] [--params F.yaml]";

std::string Gzip(const std::string& data) {
  z_stream z{};
  if (deflateInit2(&z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
    throw std::runtime_error("zlib initialization failed");
  }
  std::string out(deflateBound(&z, data.size()) + 64, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = reinterpret_cast<Bytef*>(&out[0]);
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("gzip compression failed");
  return out;
}

int Run(const monitor_common::ParsedArgs& args) {
  const std::string in = args.Get("--in"), out = args.Get("--out"), params = args.Get("--params"),
                    level = args.Get("--level", "default"), seed_text = args.Get("--seed");
  char* end = nullptr;
  const unsigned long long seed = std::strtoull(seed_text.c_str(), &end, 10);
  if (seed_text.empty() || seed_text[0] == '-' || end == seed_text.c_str() || *end != '\0') {
    throw monitor_common::UsageError("--seed must be an integer >= 0, got '" + seed_text + "'");
  }
  monitor_map::OdometryNoiseOptions options;
  try {
    options = monitor_map::OdometryNoiseOptions::Level(level);
  } catch (const std::invalid_argument& e) {
    throw monitor_common::UsageError(e.what());
  }
  if (!params.empty()) {
    options = monitor_common::OptionsFromYamlFile<monitor_map::OdometryNoiseOptions>(params);
  }
  // Pass 1: the lines and the true odometry of every laser line.
  monitor_map::CarmenLogReader reader(in);
  std::vector<std::string> lines;
  std::vector<size_t> scan_lines;
  std::vector<Eigen::Vector3d> truth;
  std::string line;
  monitor_map::CarmenScan scan;
  while (reader.NextLine(&line)) {
    if (monitor_map::ParseCarmenLine(line, in, reader.line_number(), &scan)) {
      scan_lines.push_back(lines.size());
      truth.push_back(scan.odom);
    }
    lines.push_back(line);
  }
  if (truth.empty()) throw std::runtime_error(in + ": no FLASER or ROBOTLASER1 line");
  const std::vector<Eigen::Vector3d> noisy = monitor_map::CorruptOdometry(truth, options, seed);
  double max_error = 0.0;
  for (size_t k = 0; k < scan_lines.size(); ++k) {
    std::string& l = lines[scan_lines[k]];
    l = monitor_map::ReplaceCarmenPoses(l, in, static_cast<int>(scan_lines[k] + 1), noisy[k],
                                        noisy[k]);
    max_error = std::max(max_error, (noisy[k].head<2>() - truth[k].head<2>()).norm());
  }
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  const bool gz = out.size() > 3 && out.compare(out.size() - 3, 3, ".gz") == 0;
  monitor_common::WriteFileAtomically(out, gz ? Gzip(text) : text);
  std::printf(
      "carmen_noisy_odom: %zu laser lines of %zu rewritten -> %s (level %s, seed %llu, "
      "final drift %.3f m, max drift %.3f m)\n",
      scan_lines.size(), lines.size(), out.c_str(), level.c_str(), seed,
      (noisy.back().head<2>() - truth.back().head<2>()).norm(), max_error);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  monitor_common::ToolSpec tool("carmen_noisy_odom", kUsage,
                                {"--in", "--out", "--seed", "--level", "--params"}, {},
                                {"--in", "--out", "--seed"});
  return monitor_common::RunTool(tool, argc, argv, Run);
}
