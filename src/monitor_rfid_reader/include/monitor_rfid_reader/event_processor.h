// From stream bytes to stamped reads: splits the NDJSON stream into complete lines (a line is only
// parsed once its '\n' arrived, so a connection dropped mid-line never yields a half-parsed
// event), parses each line, drops duplicates, counts gaps, updates the clock mapping and stamps
// the reads on the host clock. Not thread-safe: one owner (the driver's stream thread).
#ifndef MONITOR_RFID_READER_EVENT_PROCESSOR_H_
#define MONITOR_RFID_READER_EVENT_PROCESSOR_H_

#include <cstdint>
#include <deque>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "monitor_rfid_reader/event_parser.h"
#include "monitor_rfid_reader/options.h"
#include "monitor_rfid_reader/tag_read.h"
#include "monitor_rfid_reader/time_sync.h"

namespace monitor_rfid_reader {

struct StreamCounters {
  std::uint64_t lines = 0;  // complete lines seen (keep-alives included)
  std::uint64_t reads = 0;  // reads output
  std::uint64_t keep_alives = 0;
  std::uint64_t other_events = 0;
  std::uint64_t malformed = 0;     // malformed lines (not JSON, missing/bad field)
  std::uint64_t unknown_port = 0;  // reads from a port not configured (dropped)
  std::uint64_t duplicates = 0;    // same (epc, port, reader time) seen again (dropped)
  std::uint64_t gaps = 0;          // reader-time gaps > gap_threshold_s between reads
  double gap_time_s = 0.0;         // their total length [s]
  std::uint64_t truncated = 0;     // partial lines discarded at a disconnection
  std::uint64_t overlong = 0;      // lines longer than kMaxLineBytes (discarded, malformed)
};

class EventProcessor {
 public:
  static constexpr size_t kMaxLineBytes = 64 * 1024;

  EventProcessor(const AntennaOptions& antennas, const ProcessorOptions& processing,
                 const TimeSyncOptions& time_sync);
  EventProcessor(const PortFrameOptions& antennas, const ProcessorOptions& processing,
                 const TimeSyncOptions& time_sync);

  // Feeds stream bytes received at host time host_s; appends the reads of the completed lines to
  // *out. The last malformed line's message is kept in last_error().
  void Feed(std::string_view bytes, double host_s, std::vector<TagRead>* out);
  // One complete line (without its '\n').
  void FeedLine(std::string_view line, double host_s, std::vector<TagRead>* out);
  // The connection ended: a pending partial line is discarded (counted as truncated).
  void EndOfStream();

  const StreamCounters& counters() const { return counters_; }
  const ClockEstimate& clock() const { return clock_.estimate(); }
  const std::string& last_error() const { return last_error_; }

 private:
  EventProcessor(std::map<int, std::string> port_frames, const ProcessorOptions& processing,
                 const TimeSyncOptions& time_sync);
  bool IsDuplicate(const TagRead& read);

  ProcessorOptions processing_;
  EventParser parser_;
  ClockMapper clock_;
  std::string partial_;
  bool discarding_overlong_ = false;
  std::deque<std::string> recent_order_;
  std::unordered_set<std::string> recent_;
  bool have_last_read_ = false;
  std::int64_t last_read_us_ = 0;
  StreamCounters counters_;
  std::string last_error_;
};

}  // namespace monitor_rfid_reader

#endif  // MONITOR_RFID_READER_EVENT_PROCESSOR_H_
