// Replay of recorded reads (LoadReadsCsv) as the driver would deliver them: batches of the reads
// due within batch_period_s, in time order, each read stamped either with its CSV time
// (use_csv_time) or shifted so that the first read is at the replay start, time-scaled by 1/rate
// (so stamps match publication times). With loop, the sequence repeats, later passes shifted by
// the recording's length plus one batch period. Not thread-safe: one owner.
#ifndef MONITOR_RFID_READER_REPLAY_SOURCE_H_
#define MONITOR_RFID_READER_REPLAY_SOURCE_H_

#include <cstdint>
#include <vector>

#include "monitor_rfid_reader/options.h"
#include "monitor_rfid_reader/tag_read.h"

namespace monitor_rfid_reader {

class ReplaySource {
 public:
  ReplaySource(std::vector<TagRead> reads, const ReplayOptions& options);

  // Starts (or restarts) the replay at host time start_s (the first read is due then).
  void Begin(double start_s);
  // The next batch and the host time it is due at; false when the replay is over.
  bool NextBatch(std::vector<TagRead>* batch, double* due_s);

  size_t size() const { return reads_.size(); }
  std::uint64_t published() const { return published_; }
  int passes() const { return pass_; }

 private:
  double DueTime(size_t i) const;

  std::vector<TagRead> reads_;
  ReplayOptions options_;
  double start_s_ = 0.0;
  size_t next_ = 0;
  int pass_ = 0;
  std::uint64_t published_ = 0;
};

}  // namespace monitor_rfid_reader

#endif  // MONITOR_RFID_READER_REPLAY_SOURCE_H_
