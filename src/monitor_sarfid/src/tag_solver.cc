#include "monitor_sarfid/tag_solver.h"

namespace monitor_sarfid {

TagSolver::TagSolver(const SarfidOptions& options, Callback callback, std::optional<Volume> volume)
    : options_(options), callback_(std::move(callback)), volume_(volume) {
  worker_ = std::thread([this] { Worker(); });
}

TagSolver::~TagSolver() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  work_cv_.notify_all();
  done_cv_.notify_all();
  worker_.join();
}

void TagSolver::AddRead(const std::string& epc, const TagRead& read) {
  std::lock_guard<std::mutex> lock(mutex_);
  Tag& tag = tags_[epc];
  tag.reads.push_back(read);
  if (static_cast<int>(tag.reads.size()) > options_.incremental.max_reads_per_tag) {
    tag.reads.erase(tag.reads.begin());
    ++stats_.reads_discarded;
  }
  tag.last_read_s = std::max(tag.last_read_s, read.t_s);
  tag.lo = tag.lo.cwiseMin(read.p_world_antenna);
  tag.hi = tag.hi.cwiseMax(read.p_world_antenna);
  tag.dirty = true;
  ++stats_.reads;
}

bool TagSolver::TryEnqueue(const std::string& epc, Tag* tag, bool wait) {
  if (static_cast<int>(queue_.size()) >= options_.incremental.max_queue) {
    if (!wait) {
      ++stats_.jobs_dropped;
      return false;
    }
    done_cv_.wait(*lock_, [&] {
      return stop_ || static_cast<int>(queue_.size()) < options_.incremental.max_queue;
    });
    if (stop_) return false;
  }
  queue_.push_back(Job{epc, tag->reads});
  tag->dirty = false;
  tag->solved_aperture = (tag->hi - tag->lo).maxCoeff();
  work_cv_.notify_one();
  return true;
}

void TagSolver::Tick(double now_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [epc, tag] : tags_) {
    if (!tag.dirty || now_s - tag.last_read_s < options_.incremental.burst_gap_s) continue;
    const double aperture = (tag.hi - tag.lo).maxCoeff();
    // A later pass that does not extend the aperture does not change the answer enough.
    if (tag.solved_aperture >= 0.0 &&
        aperture < tag.solved_aperture + options_.incremental.resolve_aperture_gain_m)
      continue;
    TryEnqueue(epc, &tag, false);
  }
}

void TagSolver::Finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  lock_ = &lock;
  for (auto& [epc, tag] : tags_)
    if (tag.dirty) TryEnqueue(epc, &tag, true);
  done_cv_.wait(lock, [&] { return stop_ || (queue_.empty() && !busy_); });
  lock_ = nullptr;
}

TagSolver::Stats TagSolver::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Stats s = stats_;
  s.queue_size = static_cast<int>(queue_.size());
  s.tags = static_cast<int>(tags_.size());
  return s;
}

std::map<std::string, TagEstimate> TagSolver::Results() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return results_;
}

void TagSolver::Worker() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    work_cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (stop_) return;
    Job job = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    done_cv_.notify_all();  // room in the queue
    lock.unlock();
    TagEstimate estimate = SolveTag(job.reads, options_.solver, volume_);
    estimate.epc = job.epc;
    if (callback_) callback_(estimate);
    lock.lock();
    results_[job.epc] = estimate;
    ++stats_.solves;
    busy_ = false;
    done_cv_.notify_all();
  }
}

}  // namespace monitor_sarfid
