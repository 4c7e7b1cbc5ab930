// sarfid_ros_bench: load benchmark of the SARFID nodelet (docs/sarfid_ros.md, "Load benchmark";
// run by scripts/bench_sarfid_ros.sh). On wall time it publishes static map -> odom, odom ->
// base_link moving along a straight aisle at the paper's 0.10 m/s, base_link -> antenna_1..4
// moving with the rotating arms (monitor_sarfid::SyntheticAntennaPose), and, in batches every
// --batch-period s, monitor_msgs/RfidReadArray on rfid/reads: the synthetic phase-model reads
// (monitor_sarfid::SimulateTagReads) of --tags tags on the shelves on both sides of the aisle,
// thinned at random to --rate reads/s in total over --duration s, each batch holding the reads
// stamped up to --latency s before now (a reader driver's delay; tf is then ahead of them). It
// listens to /diagnostics and sarfid/tags, and prints every --report-period s and at the end the
// reads published, received and used by the nodelet, the reads waiting for tf and the solve queue
// (max and last of the diagnostics samples), the drops by reason, the tags published, and the
// nodelet's CPU use (from /proc/<--nodelet-pid>/stat). After the last read it waits until the
// solve queue is empty and every tag has been solved (at most --settle-timeout s).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <monitor_msgs/RfidReadArray.h>
#include <monitor_msgs/TagEstimateArray.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <unistd.h>

#include <dirent.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "monitor_common/command_line.h"
#include "monitor_common/robot_geometry.h"
#include "monitor_common/tool_main.h"
#include "monitor_sarfid/synthetic.h"
#include "monitor_sarfid_ros/transform_msg.h"

namespace {

constexpr char kUsage[] =
    "usage: sarfid_ros_bench [--rate 2000] [--duration 60] [--tags 200] [--speed 0.10]\n"
    "                        [--batch-period 0.01] [--latency 0.05] [--seed 1]\n"
    "                        [--report-period 5] [--settle-timeout 60] [--nodelet-pid PID]\n"
    "  --rate            total reads per second published on rfid/reads\n"
    "  --duration        seconds of reads (the robot drives speed * duration metres)\n"
    "  --tags            tags on the shelves beside the path (both sides)\n"
    "  --speed           robot speed [m/s] (the paper's 0.10)\n"
    "  --batch-period    one RfidReadArray every this long [s]\n"
    "  --latency         a batch holds the reads stamped up to this long before now [s]\n"
    "  --seed            RNG seed of the tags and reads\n"
    "  --report-period   a progress line every this long [s]\n"
    "  --settle-timeout  after the last read, wait at most this long for every tag [s]\n"
    "  --nodelet-pid     pid of the nodelet process, for its CPU use (0: not measured)";

struct BenchOptions {
  double rate = 2000.0;      // total reads per second [1/s]
  double duration_s = 60.0;  // length of the read stream [s]
  int tags = 200;            // tags beside the path
  double speed_m_s = 0.10;   // robot speed (paper: 0.10 m/s) [m/s]
  double batch_period_s = 0.01;
  double latency_s = 0.05;  // reads published this long after their stamp [s]
  int seed = 1;
  double report_period_s = 5.0;
  double settle_timeout_s = 60.0;
  int nodelet_pid = 0;
};

BenchOptions ParseOptions(const monitor_common::ParsedArgs& a) {
  BenchOptions o;
  o.rate = a.Number("--rate", o.rate);
  o.duration_s = a.Number("--duration", o.duration_s);
  o.tags = a.Integer("--tags", o.tags);
  o.speed_m_s = a.Number("--speed", o.speed_m_s);
  o.batch_period_s = a.Number("--batch-period", o.batch_period_s);
  o.latency_s = a.Number("--latency", o.latency_s);
  o.seed = a.Integer("--seed", o.seed);
  o.report_period_s = a.Number("--report-period", o.report_period_s);
  o.settle_timeout_s = a.Number("--settle-timeout", o.settle_timeout_s);
  o.nodelet_pid = a.Integer("--nodelet-pid", o.nodelet_pid);
  if (o.rate <= 0.0) throw monitor_common::UsageError("--rate must be > 0");
  if (o.duration_s <= 0.0) throw monitor_common::UsageError("--duration must be > 0");
  if (o.tags <= 0) throw monitor_common::UsageError("--tags must be > 0");
  if (o.speed_m_s <= 0.0) throw monitor_common::UsageError("--speed must be > 0");
  if (o.batch_period_s <= 0.0) throw monitor_common::UsageError("--batch-period must be > 0");
  if (o.latency_s < 0.0) throw monitor_common::UsageError("--latency must be >= 0");
  if (o.report_period_s <= 0.0) throw monitor_common::UsageError("--report-period must be > 0");
  if (o.settle_timeout_s < 0.0) throw monitor_common::UsageError("--settle-timeout must be >= 0");
  if (o.nodelet_pid < 0) throw monitor_common::UsageError("--nodelet-pid must be >= 0");
  return o;
}

using monitor_sarfid_ros::ToTransformMsg;

struct Read {
  int tag;
  monitor_sarfid::Observation obs;
};

// CPU time [s] of a process (or a thread: /proc/<pid>/task/<tid>/stat), utime + stime; -1 when
// the file cannot be read.
double CpuSeconds(const std::string& stat_path) {
  std::ifstream in(stat_path);
  std::string text;
  if (!std::getline(in, text)) return -1.0;
  const size_t close = text.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return -1.0;
  std::istringstream fields(text.substr(close + 2));
  std::string f;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> f; ++i) {  // field 3 is the state
    if (i == 14) utime = std::stoull(f);
    if (i == 15) stime = std::stoull(f);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// CPU seconds per thread of a process (tid -> seconds).
std::map<int, double> ThreadCpu(int pid) {
  std::map<int, double> out;
  const std::string dir = "/proc/" + std::to_string(pid) + "/task";
  DIR* d = opendir(dir.c_str());
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    if (e->d_name[0] == '.') continue;
    const double s = CpuSeconds(dir + "/" + e->d_name + "/stat");
    if (s >= 0.0) out[std::atoi(e->d_name)] = s;
  }
  closedir(d);
  return out;
}

struct Diag {
  bool seen = false;
  std::map<std::string, long long> v;  // the SARFID task's values
  long long Get(const std::string& k) const {
    auto it = v.find(k);
    return it == v.end() ? -1 : it->second;
  }
};

struct TagSeen {
  bool localized = false;  // status ok or ambiguous at least once
  int status = -1;
  double x = 0, y = 0, z = 0;
  ros::WallTime last_change;  // the last time its published estimate changed
};

int Run(const monitor_common::ParsedArgs& args) {
  const BenchOptions opt = ParseOptions(args);

  // The pass and the tags: shelves on both sides of the aisle, along the whole path and max_range_m
  // beyond both ends, so that tags are in view all the time (a steady load). The tags of the
  // section [x_start + max_range_m, x_end - max_range_m] are passed whole during the stream: those
  // must all be localized; the others are only partly passed.
  monitor_sarfid::SyntheticPass pass;
  pass.speed_m_s = opt.speed_m_s;
  pass.x_start_m = 0.0;
  pass.duration_s = opt.duration_s;
  pass.read_period_s = 0.001;  // dense slots: the reads are thinned to --rate below
  const double path_m = opt.speed_m_s * opt.duration_s;
  const double range_m = pass.max_range_m;
  const double shelf_m = path_m + 2.0 * range_m;
  const auto whole = [&](const Eigen::Vector3d& p) {
    return p.x() >= range_m && p.x() <= path_m - range_m;
  };
  if (path_m < 2.0 * range_m + 0.5)
    throw monitor_common::UsageError(
        "--speed * --duration must be at least " + std::to_string(0.5 + 2.0 * range_m) +
        " m (a section passed whole plus the read range at both ends)");
  if (!ros::master::check()) throw std::runtime_error("no ROS master at " + ros::master::getURI());
  ros::NodeHandle nh;
  std::mt19937 rng(opt.seed);
  std::uniform_real_distribution<double> ux(-range_m, path_m + range_m), uz(0.6, 1.8),
      uy(0.45, 0.7);
  std::vector<Eigen::Vector3d> truth;
  std::vector<std::string> epcs;
  for (int i = 0; i < opt.tags; ++i) {
    const double side = i % 2 == 0 ? 1.0 : -1.0;
    truth.emplace_back(ux(rng), side * uy(rng), uz(rng));
    char epc[32];
    std::snprintf(epc, sizeof(epc), "E2B0%08X", i);
    epcs.push_back(epc);
  }
  // Reads drawn at 3x the rate, then thinned at random per second of the stream to --rate (a
  // steady load, as a reader that always has tags in view; the first and last second may have
  // fewer).
  const long long per_window = std::llround(opt.rate);
  pass.reads_per_tag =
      static_cast<int>(std::max<double>(1.0, 3.0 * opt.rate * opt.duration_s / opt.tags));
  std::vector<std::vector<Read>> windows(static_cast<size_t>(std::ceil(opt.duration_s)) + 1);
  size_t generated = 0;
  for (int i = 0; i < opt.tags; ++i)
    for (const auto& o : monitor_sarfid::SimulateTagReads(truth[i], pass, &rng)) {
      windows[std::min(windows.size() - 1, static_cast<size_t>(o.t_s))].push_back({i, o});
      ++generated;
    }
  std::vector<Read> reads;
  for (auto& w : windows) {
    if (static_cast<long long>(w.size()) > per_window) {
      std::shuffle(w.begin(), w.end(), rng);
      w.resize(per_window);
    }
    reads.insert(reads.end(), w.begin(), w.end());
  }
  std::stable_sort(reads.begin(), reads.end(),
                   [](const Read& a, const Read& b) { return a.obs.t_s < b.obs.t_s; });
  std::vector<int> reads_of_tag(opt.tags, 0);
  std::vector<double> last_read_of_tag(opt.tags, -1.0);
  for (const Read& r : reads) {
    ++reads_of_tag[r.tag];
    last_read_of_tag[r.tag] = r.obs.t_s;
  }
  int tags_read = 0, tags_whole = 0;
  for (int i = 0; i < opt.tags; ++i) {
    tags_read += reads_of_tag[i] > 0;
    tags_whole += reads_of_tag[i] > 0 && whole(truth[i]);
  }
  std::printf(
      "sarfid_ros_bench: %zu reads of %d tags (%d read, %d passed whole) over %.1f s (%.0f "
      "reads/s; %zu generated before thinning), shelf %.2f m, path %.2f m at %.2f m/s, batches "
      "every %.3f s, latency %.3f s\n",
      reads.size(), opt.tags, tags_read, tags_whole, opt.duration_s, reads.size() / opt.duration_s,
      generated, shelf_m, path_m, opt.speed_m_s, opt.batch_period_s, opt.latency_s);
  std::fflush(stdout);

  Diag diag;
  std::vector<TagSeen> seen(opt.tags);
  // Tags passed whole and localized, and tags read that appeared on sarfid/tags (any status).
  const auto count = [&](int* whole_localized, int* published_tags) {
    *whole_localized = *published_tags = 0;
    for (int i = 0; i < opt.tags; ++i) {
      if (reads_of_tag[i] == 0) continue;
      *whole_localized += seen[i].localized && whole(truth[i]);
      *published_tags += seen[i].status >= 0;
    }
  };
  long long max_pending = 0, max_queue = 0, win_pending = 0, win_queue = 0;
  auto diag_sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 50, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
        for (const auto& s : msg->status) {
          bool ours = false;
          for (const auto& kv : s.values) ours |= kv.key == "reads received";
          if (!ours) continue;
          diag.seen = true;
          for (const auto& kv : s.values) {
            try {
              diag.v[kv.key] = std::stoll(kv.value);
            } catch (const std::exception&) {
            }
          }
          max_pending = std::max(max_pending, diag.Get("reads waiting for tf"));
          max_queue = std::max(max_queue, diag.Get("solve queue"));
          win_pending = std::max(win_pending, diag.Get("reads waiting for tf"));
          win_queue = std::max(win_queue, diag.Get("solve queue"));
        }
      });
  std::map<std::string, int> tag_index;
  for (int i = 0; i < opt.tags; ++i) tag_index[epcs[i]] = i;
  long long tag_msgs = 0;
  auto tags_sub = nh.subscribe<monitor_msgs::TagEstimateArray>(
      "sarfid/tags", 10, [&](const monitor_msgs::TagEstimateArray::ConstPtr& msg) {
        ++tag_msgs;
        const ros::WallTime now = ros::WallTime::now();
        for (const auto& t : msg->tags) {
          auto it = tag_index.find(t.epc);
          if (it == tag_index.end()) continue;
          TagSeen& s = seen[it->second];
          const bool loc = t.status != monitor_msgs::TagEstimate::STATUS_INSUFFICIENT;
          if (t.status != s.status || t.position.x != s.x || t.position.y != s.y ||
              t.position.z != s.z) {
            s.last_change = now;
          }
          s.status = t.status;
          s.x = t.position.x;
          s.y = t.position.y;
          s.z = t.position.z;
          s.localized |= loc;
        }
      });
  auto reads_pub = nh.advertise<monitor_msgs::RfidReadArray>("rfid/reads", 1000);
  tf2_ros::StaticTransformBroadcaster static_tf;
  tf2_ros::TransformBroadcaster tf;
  static_tf.sendTransform(
      ToTransformMsg(Eigen::Isometry3d::Identity(), "map", "odom", ros::Time::now()));
  for (int i = 0; i < 1200 && reads_pub.getNumSubscribers() == 0; ++i) {
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
  }
  if (reads_pub.getNumSubscribers() == 0)
    throw std::runtime_error("the nodelet never subscribed to rfid/reads (60 s)");
  ros::WallDuration(1.0).sleep();

  // Report state.
  const ros::WallTime w0 = ros::WallTime::now();
  const ros::Time t0 = ros::Time::now();
  const double cpu0 =
      opt.nodelet_pid > 0 ? CpuSeconds("/proc/" + std::to_string(opt.nodelet_pid) + "/stat") : -1.0;
  const std::map<int, double> threads0 =
      opt.nodelet_pid > 0 ? ThreadCpu(opt.nodelet_pid) : std::map<int, double>();
  const double self0 = CpuSeconds("/proc/self/stat");
  double cpu_last = cpu0, wall_last = 0.0;
  long long published = 0, published_last = 0, batches = 0, max_batch = 0;
  std::vector<ros::WallTime> last_publish_of_tag(opt.tags);
  std::vector<std::pair<long long, long long>> window_max;  // per report period: pending, queue
  auto report = [&](const char* what, double wall_s) {
    const double cpu = opt.nodelet_pid > 0
                           ? CpuSeconds("/proc/" + std::to_string(opt.nodelet_pid) + "/stat")
                           : -1.0;
    const double dt = wall_s - wall_last;
    char cpu_text[64] = "n/a";
    if (cpu >= 0.0 && cpu_last >= 0.0 && dt > 0.0)
      std::snprintf(cpu_text, sizeof(cpu_text), "%.0f %%", 100.0 * (cpu - cpu_last) / dt);
    int localized = 0, listed = 0;
    count(&localized, &listed);
    std::printf(
        "%s t=%.1f s: published %lld (%.0f/s), received %lld, used %lld, waiting for tf %lld "
        "(max %lld in this period), solve queue %lld (max %lld), solves %lld, tags passed whole "
        "localized %d/%d, tags published %d/%d, dropped no-tf %lld buffer-full %lld, solve jobs "
        "dropped %lld, nodelet CPU "
        "%s\n",
        what, wall_s, published, dt > 0 ? (published - published_last) / dt : 0.0,
        diag.Get("reads received"), diag.Get("reads used"), diag.Get("reads waiting for tf"),
        win_pending, diag.Get("solve queue"), win_queue, diag.Get("solves"), localized, tags_whole,
        listed, tags_read, diag.Get("reads dropped (no tf)"),
        diag.Get("reads dropped (buffer full)"), diag.Get("solve jobs dropped (retried)"),
        cpu_text);
    std::fflush(stdout);
    window_max.push_back({win_pending, win_queue});
    win_pending = win_queue = 0;
    cpu_last = cpu;
    wall_last = wall_s;
    published_last = published;
  };

  // Real-time stream: every batch period, tf up to now, then the reads stamped up to now - latency.
  size_t next = 0;
  double tf_t = 0.0, next_report = opt.report_period_s;
  const double tf_step = 0.01;
  ros::WallRate rate(1.0 / opt.batch_period_s);
  while (ros::ok() && next < reads.size()) {
    const double now_t = (ros::WallTime::now() - w0).toSec();
    std::vector<geometry_msgs::TransformStamped> batch;
    for (; tf_t <= std::min(now_t, opt.duration_s + 1.0); tf_t += tf_step) {
      const ros::Time stamp = t0 + ros::Duration(tf_t);
      const Eigen::Isometry3d T_world_base =
          monitor_common::PlanarPose(pass.x_start_m + pass.speed_m_s * tf_t, pass.path_y_m, 0.0);
      batch.push_back(ToTransformMsg(T_world_base, "odom", "base_link", stamp));
      for (int port : pass.ports)
        batch.push_back(ToTransformMsg(
            T_world_base.inverse() * monitor_sarfid::SyntheticAntennaPose(pass, port, tf_t),
            "base_link", "antenna_" + std::to_string(port), stamp));
    }
    if (!batch.empty()) tf.sendTransform(batch);
    monitor_msgs::RfidReadArray msg;
    msg.header.stamp = ros::Time::now();
    const ros::WallTime wnow = ros::WallTime::now();
    for (; next < reads.size() && reads[next].obs.t_s <= now_t - opt.latency_s; ++next) {
      const auto& o = reads[next].obs;
      monitor_msgs::RfidRead r;
      r.header.stamp = t0 + ros::Duration(o.t_s);
      r.header.frame_id = "antenna_" + std::to_string(o.antenna);
      r.epc = epcs[reads[next].tag];
      r.antenna_port = static_cast<uint8_t>(o.antenna);
      r.frequency_hz = o.frequency_hz;
      r.phase_rad = o.phase_rad;
      r.rssi_dbm = static_cast<float>(o.rssi_dbm);
      msg.reads.push_back(r);
      last_publish_of_tag[reads[next].tag] = wnow;
    }
    if (!msg.reads.empty()) {
      published += static_cast<long long>(msg.reads.size());
      max_batch = std::max<long long>(max_batch, msg.reads.size());
      ++batches;
      reads_pub.publish(msg);
    }
    ros::spinOnce();
    if (now_t >= next_report) {
      report("run", now_t);
      next_report += opt.report_period_s;
    }
    rate.sleep();
  }
  const double stream_wall = (ros::WallTime::now() - w0).toSec();
  const double stream_cpu =
      cpu0 >= 0.0 ? CpuSeconds("/proc/" + std::to_string(opt.nodelet_pid) + "/stat") - cpu0 : -1.0;
  const long long max_pending_stream = max_pending, max_queue_stream = max_queue;
  // Diagnostics lag up to one second; the bursts of the tags still in view end burst_gap_s (2 s)
  // after the last read, all at once, so this separates the steady state from that end.
  const long long jobs_dropped_stream = std::max(0LL, diag.Get("solve jobs dropped (retried)"));
  std::string series;
  for (const auto& [p, q] : window_max)
    series += (series.empty() ? "" : " ") + std::to_string(p) + "/" + std::to_string(q);

  // Settle: every tag passed whole localized, every tag read published, the solve queue empty, and
  // the solves stable for 3 s.
  const ros::WallTime settle_start = ros::WallTime::now();
  long long solves_seen = -1;
  ros::WallTime solves_stable_since = settle_start;
  while (ros::ok() && (ros::WallTime::now() - settle_start).toSec() < opt.settle_timeout_s) {
    ros::spinOnce();
    int localized = 0, listed = 0;
    count(&localized, &listed);
    if (diag.Get("solves") != solves_seen) {
      solves_seen = diag.Get("solves");
      solves_stable_since = ros::WallTime::now();
    }
    if (localized >= tags_whole && listed >= tags_read && diag.Get("solve queue") == 0 &&
        diag.Get("reads received") >= published &&
        (ros::WallTime::now() - solves_stable_since).toSec() >= 3.0)
      break;
    const double w = (ros::WallTime::now() - w0).toSec();
    if (w >= next_report) {
      report("settle", w);
      next_report += opt.report_period_s;
    }
    ros::WallDuration(0.05).sleep();
  }
  const double settle_s = (ros::WallTime::now() - settle_start).toSec();
  report("end", (ros::WallTime::now() - w0).toSec());

  // Summary.
  int localized = 0, listed = 0, ok = 0, partial_localized = 0;
  count(&localized, &listed);
  std::vector<double> latency, err;
  for (int i = 0; i < opt.tags; ++i) {
    const TagSeen& s = seen[i];
    if (reads_of_tag[i] == 0) continue;
    if (!whole(truth[i])) {
      partial_localized += s.localized;
      continue;
    }
    if (!s.localized) continue;
    ok += s.status == monitor_msgs::TagEstimate::STATUS_OK;
    latency.push_back((s.last_change - last_publish_of_tag[i]).toSec());
    err.push_back((Eigen::Vector3d(s.x, s.y, s.z) - truth[i]).norm());
  }
  auto pct = [](std::vector<double> v, double q) {
    if (v.empty()) return std::nan("");
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
  };
  const double self_cpu = CpuSeconds("/proc/self/stat") - self0;
  std::printf(
      "reads: published %lld in %lld batches (max %lld per batch) over %.1f s wall (%.0f/s); "
      "received by the nodelet %lld (lost before it %lld), used %lld, rejected %lld, dropped "
      "no-tf %lld, dropped buffer-full %lld, discarded max_reads_per_tag %lld\n",
      published, batches, max_batch, stream_wall, published / stream_wall,
      diag.Get("reads received"), published - diag.Get("reads received"), diag.Get("reads used"),
      diag.Get("reads rejected (bad values)"), diag.Get("reads dropped (no tf)"),
      diag.Get("reads dropped (buffer full)"), diag.Get("reads discarded (max_reads_per_tag)"));
  std::printf(
      "queues (diagnostics samples during the stream): reads waiting for tf max %lld, solve queue "
      "max %lld; at the end: waiting %lld, queue %lld; solve jobs dropped (queue full, retried) "
      "%lld (%lld by the end of the stream, %lld after it, when the bursts of the tags still in "
      "view all end); solves %lld; per report period (waiting/queue max): %s\n",
      max_pending_stream, max_queue_stream, diag.Get("reads waiting for tf"),
      diag.Get("solve queue"), diag.Get("solve jobs dropped (retried)"), jobs_dropped_stream,
      diag.Get("solve jobs dropped (retried)") - jobs_dropped_stream, diag.Get("solves"),
      series.c_str());
  std::printf(
      "tags: %d read, %d published on sarfid/tags (%lld messages); passed whole: %d, localized "
      "%d (%d ok), last estimate change after the tag's last read median %.2f s, max %.2f s "
      "(includes burst_gap_s), 3D error median %.3f m, p90 %.3f m, max %.3f m; partly passed: "
      "%d, localized %d; settle %.1f s after the last read\n",
      tags_read, listed, tag_msgs, tags_whole, localized, ok, pct(latency, 0.5), pct(latency, 1.0),
      pct(err, 0.5), pct(err, 0.9), pct(err, 1.0), tags_read - tags_whole, partial_localized,
      settle_s);
  if (opt.nodelet_pid > 0) {
    const std::map<int, double> threads1 = ThreadCpu(opt.nodelet_pid);
    std::vector<std::pair<double, int>> busy;
    for (const auto& [tid, s] : threads1) {
      auto it = threads0.find(tid);
      busy.push_back({s - (it == threads0.end() ? 0.0 : it->second), tid});
    }
    std::sort(busy.rbegin(), busy.rend());
    std::string top;
    for (size_t i = 0; i < busy.size() && i < 4; ++i) {
      char b[64];
      std::snprintf(b, sizeof(b), "%s%d: %.1f s", i ? ", " : "", busy[i].second, busy[i].first);
      top += b;
    }
    std::printf(
        "nodelet CPU: %.1f s over the %.1f s stream (%.0f %% of one core); busiest threads over "
        "the whole run (tid: CPU s): %s; bench node CPU %.1f s\n",
        stream_cpu, stream_wall, 100.0 * stream_cpu / stream_wall, top.c_str(), self_cpu);
  }
  std::string failed;
  const auto fail = [&](bool bad, const std::string& why) {
    if (bad) failed += (failed.empty() ? "" : "; ") + why;
  };
  fail(published != diag.Get("reads received"), "reads lost before the nodelet");
  fail(diag.Get("reads dropped (buffer full)") != 0, "reads dropped (buffer full)");
  fail(diag.Get("reads dropped (no tf)") != 0, "reads dropped (no tf)");
  fail(jobs_dropped_stream != 0, "solve jobs dropped during the stream");
  fail(diag.Get("solve jobs dropped (retried)") != jobs_dropped_stream,
       "solve jobs dropped after the stream (retried)");
  fail(localized != tags_whole, "tags passed whole not localized");
  fail(listed != tags_read, "tags read not published");
  std::printf("sarfid_ros_bench: %.0f reads/s for %.0f s: %s\n", published / stream_wall,
              opt.duration_s,
              failed.empty() ? "kept up (nothing lost or dropped, every tag passed whole "
                               "localized, every tag read published)"
                             : ("did NOT keep up: " + failed).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "sarfid_ros_bench");
  return monitor_common::RunTool(
      {"sarfid_ros_bench",
       kUsage,
       {"--rate", "--duration", "--tags", "--speed", "--batch-period", "--latency", "--seed",
        "--report-period", "--settle-timeout", "--nodelet-pid"}},
      argc, argv, [](const monitor_common::ParsedArgs& args) { return Run(args); });
}
