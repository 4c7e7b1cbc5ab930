#include "monitor_rfid_reader/event_processor.h"

#include <cmath>

namespace monitor_rfid_reader {
namespace {

std::map<int, std::string> PortFrames(const std::vector<double>& ports,
                                      const std::vector<std::string>& frames) {
  std::map<int, std::string> out;
  for (size_t i = 0; i < ports.size() && i < frames.size(); ++i) {
    out[static_cast<int>(ports[i])] = frames[i];
  }
  return out;
}

}  // namespace

EventProcessor::EventProcessor(std::map<int, std::string> port_frames,
                               const ProcessorOptions& processing, const TimeSyncOptions& time_sync)
    : processing_(processing),
      parser_(std::move(port_frames), processing.min_frequency_hz, processing.max_frequency_hz),
      clock_(time_sync) {}

EventProcessor::EventProcessor(const AntennaOptions& antennas, const ProcessorOptions& processing,
                               const TimeSyncOptions& time_sync)
    : EventProcessor(PortFrames(antennas.ports, antennas.frames), processing, time_sync) {}

EventProcessor::EventProcessor(const PortFrameOptions& antennas, const ProcessorOptions& processing,
                               const TimeSyncOptions& time_sync)
    : EventProcessor(PortFrames(antennas.ports, antennas.frames), processing, time_sync) {}

void EventProcessor::Feed(std::string_view bytes, double host_s, std::vector<TagRead>* out) {
  while (!bytes.empty()) {
    const size_t nl = bytes.find('\n');
    const std::string_view piece = bytes.substr(0, nl);
    if (discarding_overlong_) {
      if (nl == std::string_view::npos) return;
      discarding_overlong_ = false;
    } else if (partial_.size() + piece.size() > kMaxLineBytes) {
      ++counters_.overlong;
      ++counters_.malformed;
      last_error_ = "line longer than " + std::to_string(kMaxLineBytes) + " bytes";
      partial_.clear();
      discarding_overlong_ = nl == std::string_view::npos;
    } else if (nl == std::string_view::npos) {
      partial_.append(piece);
      return;
    } else if (partial_.empty()) {
      FeedLine(piece, host_s, out);
    } else {
      partial_.append(piece);
      FeedLine(partial_, host_s, out);
      partial_.clear();
    }
    if (nl == std::string_view::npos) return;
    bytes.remove_prefix(nl + 1);
  }
}

void EventProcessor::EndOfStream() {
  if (!partial_.empty() || discarding_overlong_) ++counters_.truncated;
  partial_.clear();
  discarding_overlong_ = false;
}

bool EventProcessor::IsDuplicate(const TagRead& read) {
  if (processing_.duplicate_window <= 0) return false;
  std::string key = read.epc;
  key += '/';
  key += std::to_string(read.antenna_port);
  key += '/';
  key += std::to_string(read.reader_time_us);
  if (!recent_.insert(key).second) return true;
  recent_order_.push_back(std::move(key));
  if (recent_order_.size() > static_cast<size_t>(processing_.duplicate_window)) {
    recent_.erase(recent_order_.front());
    recent_order_.pop_front();
  }
  return false;
}

void EventProcessor::FeedLine(std::string_view line, double host_s, std::vector<TagRead>* out) {
  ++counters_.lines;
  ParsedEvent ev = parser_.Parse(line);
  switch (ev.kind) {
    case EventKind::kKeepAlive:
      ++counters_.keep_alives;
      return;
    case EventKind::kOtherEvent:
      ++counters_.other_events;
      if (ev.sent_time_us >= 0) clock_.AddSample(ev.sent_time_us, host_s);
      return;
    case EventKind::kMalformed:
      ++counters_.malformed;
      last_error_ = ev.error;
      return;
    case EventKind::kUnknownPort:
      ++counters_.unknown_port;
      last_error_ = ev.error;
      return;
    case EventKind::kRead:
      break;
  }
  TagRead& r = ev.read;
  const auto reader_us = static_cast<std::int64_t>(r.reader_time_us);
  // The send time is closer to the receive time than the read time (no reporting delay), so it
  // gives the tighter lower envelope; both are on the reader clock.
  clock_.AddSample(ev.sent_time_us >= 0 ? ev.sent_time_us : reader_us, host_s);
  if (IsDuplicate(r)) {
    ++counters_.duplicates;
    return;
  }
  if (have_last_read_) {
    const double dt = static_cast<double>(reader_us - last_read_us_) * 1e-6;
    if (dt > processing_.gap_threshold_s) {
      ++counters_.gaps;
      counters_.gap_time_s += dt;
    }
  }
  if (!have_last_read_ || reader_us > last_read_us_) last_read_us_ = reader_us;
  have_last_read_ = true;
  r.stamp_s = clock_.ToHost(reader_us);
  ++counters_.reads;
  out->push_back(std::move(r));
}

}  // namespace monitor_rfid_reader
