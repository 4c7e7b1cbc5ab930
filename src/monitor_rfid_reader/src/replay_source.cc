#include "monitor_rfid_reader/replay_source.h"

#include <algorithm>
#include <cmath>

namespace monitor_rfid_reader {

ReplaySource::ReplaySource(std::vector<TagRead> reads, const ReplayOptions& options)
    : reads_(std::move(reads)), options_(options) {}

void ReplaySource::Begin(double start_s) {
  start_s_ = start_s;
  next_ = 0;
  pass_ = 0;
}

double ReplaySource::DueTime(size_t i) const {
  const double t0 = reads_.front().stamp_s;
  const double length = reads_.back().stamp_s - t0 + options_.batch_period_s;
  return start_s_ + (reads_[i].stamp_s - t0 + pass_ * length) / options_.rate;
}

bool ReplaySource::NextBatch(std::vector<TagRead>* batch, double* due_s) {
  batch->clear();
  if (reads_.empty()) return false;
  if (next_ >= reads_.size()) {
    if (!options_.loop) return false;
    next_ = 0;
    ++pass_;
  }
  const double first_due = DueTime(next_);
  const double t0 = reads_.front().stamp_s;
  const double length = reads_.back().stamp_s - t0 + options_.batch_period_s;
  // Reads within one batch period (in recording time) of the first one go together.
  const double limit = reads_[next_].stamp_s + options_.batch_period_s;
  while (next_ < reads_.size() && (batch->empty() || reads_[next_].stamp_s < limit)) {
    TagRead r = reads_[next_];
    if (options_.use_csv_time) {
      r.stamp_s += pass_ * length;
    } else {
      r.stamp_s = DueTime(next_);
    }
    batch->push_back(std::move(r));
    ++next_;
  }
  // A batch is due when its last read is.
  *due_s = std::max(first_due, DueTime(next_ - 1));
  published_ += batch->size();
  return true;
}

}  // namespace monitor_rfid_reader
