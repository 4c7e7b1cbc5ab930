// Incremental tag solver for live use: reads stream in, a tag is solved when its burst of reads
// ends (no read for burst_gap_s), solved again when later passes extend its aperture by
// resolve_aperture_gain_m, and solved a last time by Finish(). Solves run on one worker thread
// owned by this object, fed by a bounded queue: a burst that finds the queue full is counted as
// dropped and retried at the next Tick (its reads are kept).
//
// Thread safety: AddRead, Tick, Finish, stats and Results may be called from any thread. The
// callback runs on the worker thread.
#ifndef MONITOR_SARFID_TAG_SOLVER_H_
#define MONITOR_SARFID_TAG_SOLVER_H_

#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "monitor_sarfid/offline.h"
#include "monitor_sarfid/sarfid.h"

namespace monitor_sarfid {

class TagSolver {
 public:
  using Callback = std::function<void(const TagEstimate&)>;
  struct Stats {
    long long reads = 0;            // reads accepted
    long long reads_discarded = 0;  // oldest reads dropped by max_reads_per_tag
    long long solves = 0;           // solves completed
    long long jobs_dropped = 0;     // bursts that found the queue full (retried later)
    int queue_size = 0;
    int tags = 0;
  };

  // volume: optional fixed search box for every tag (nullopt: automatic per tag).
  TagSolver(const SarfidOptions& options, Callback callback,
            std::optional<Volume> volume = std::nullopt);
  ~TagSolver();  // stops the worker (pending jobs are abandoned) and joins it
  TagSolver(const TagSolver&) = delete;
  TagSolver& operator=(const TagSolver&) = delete;

  // Reads must be valid (finite, phase in [0, 2 pi), pose resolved).
  void AddRead(const std::string& epc, const TagRead& read);
  // Enqueues the tags whose burst ended before now_s (the reads' clock).
  void Tick(double now_s);
  // Final pass: enqueues every tag with reads not yet solved (waiting for queue room) and blocks
  // until the queue is empty and the worker idle.
  void Finish();

  Stats stats() const;
  std::map<std::string, TagEstimate> Results() const;

 private:
  struct Tag {
    std::vector<TagRead> reads;
    double last_read_s = 0.0;
    bool dirty = false;             // reads since the last solve was enqueued
    double solved_aperture = -1.0;  // aperture at the last enqueued solve (-1: never)
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  };
  struct Job {
    std::string epc;
    std::vector<TagRead> reads;
  };
  bool TryEnqueue(const std::string& epc, Tag* tag, bool wait);  // mutex_ held (via lock)
  void Worker();

  const SarfidOptions options_;
  const Callback callback_;
  const std::optional<Volume> volume_;
  mutable std::mutex mutex_;
  std::condition_variable work_cv_, done_cv_;
  std::map<std::string, Tag> tags_;
  std::deque<Job> queue_;
  std::map<std::string, TagEstimate> results_;
  Stats stats_;
  bool busy_ = false;
  bool stop_ = false;
  std::thread worker_;
  std::unique_lock<std::mutex>* lock_ = nullptr;  // the lock held by Finish while it waits
};

}  // namespace monitor_sarfid

#endif  // MONITOR_SARFID_TAG_SOLVER_H_
