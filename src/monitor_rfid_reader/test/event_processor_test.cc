#include "monitor_rfid_reader/event_processor.h"

#include <gtest/gtest.h>

#include "monitor_rfid_reader/reader_emulator.h"

namespace monitor_rfid_reader {
namespace {

EventProcessor MakeProcessor() {
  return EventProcessor(AntennaOptions(), ProcessorOptions(), TimeSyncOptions());
}

TEST(EventProcessorTest, OnlyCompleteLinesAreParsed) {
  EventProcessor p = MakeProcessor();
  const std::string a = MakeTagEventLine("AA01", 1, -5000, 865700, 90.0, 10000000, 10001000);
  const std::string b = MakeTagEventLine("BB02", 3, -5100, 866300, 180.0, 10002000, 10003000);
  std::vector<TagRead> out;
  const std::string all = a + b;
  // Byte by byte: a read appears exactly when its '\n' arrives.
  for (size_t i = 0; i < all.size(); ++i) {
    p.Feed(std::string_view(all).substr(i, 1), 20.0, &out);
    const size_t expected = i + 1 >= all.size() ? 2 : (i + 1 >= a.size() ? 1 : 0);
    ASSERT_EQ(out.size(), expected) << "after byte " << i;
  }
  EXPECT_EQ(out[0].epc, "AA01");
  EXPECT_EQ(out[1].frame_id, "antenna_3");
  // A connection lost mid-line: the fragment is discarded, never parsed.
  p.Feed(std::string_view(a).substr(0, a.size() / 2), 20.0, &out);
  p.EndOfStream();
  p.Feed(b.substr(b.size() / 2), 20.0, &out);  // the rest of some other line: malformed
  EXPECT_EQ(out.size(), 2u);
  EXPECT_EQ(p.counters().truncated, 1u);
  EXPECT_EQ(p.counters().malformed, 1u);
}

TEST(EventProcessorTest, CountsDuplicatesGapsMalformedAndUnknownPorts) {
  EventProcessor p = MakeProcessor();
  std::vector<TagRead> out;
  std::string s;
  s += MakeTagEventLine("AA01", 1, -5000, 865700, 90.0, 10000000, 10000000);
  s += MakeTagEventLine("AA01", 1, -5000, 865700, 90.0, 10000000, 10000000);  // duplicate
  s += MakeTagEventLine("AA01", 2, -5000, 865700, 90.0, 10000000, 10000000);  // other port: new
  s += "{\"eventType\":\"tagInventory\",\"tagInventoryEvent\":{\"epcHex\":\"ZZ\"}}\n";
  s += "garbage\n\r\n";
  s += MakeTagEventLine("AA01", 9, -5000, 865700, 90.0, 10100000, 10100000);  // unknown port
  s += MakeTagEventLine("AA01", 1, -5000, 865700, 90.0, 13000000, 13000000);  // 3 s later: gap
  p.Feed(s, 100.0, &out);
  EXPECT_EQ(out.size(), 3u);
  const StreamCounters& c = p.counters();
  EXPECT_EQ(c.reads, 3u);
  EXPECT_EQ(c.duplicates, 1u);
  EXPECT_EQ(c.malformed, 2u);
  EXPECT_EQ(c.unknown_port, 1u);
  EXPECT_EQ(c.keep_alives, 1u);
  EXPECT_EQ(c.gaps, 1u);
  EXPECT_NEAR(c.gap_time_s, 3.0, 1e-9);
  for (const auto& r : out) EXPECT_NE(r.antenna_port, 9);
}

TEST(EventProcessorTest, OverlongLinesAreDiscarded) {
  EventProcessor p = MakeProcessor();
  std::vector<TagRead> out;
  p.Feed(std::string(EventProcessor::kMaxLineBytes + 10, 'x'), 1.0, &out);
  p.Feed("yyy\n", 1.0, &out);
  p.Feed(MakeTagEventLine("AA01", 1, -5000, 865700, 90.0, 10000000, 10000000), 1.0, &out);
  EXPECT_EQ(out.size(), 1u);
  EXPECT_EQ(p.counters().overlong, 1u);
}

TEST(EventProcessorTest, StampsOnTheHostClock) {
  EventProcessor p = MakeProcessor();
  std::vector<TagRead> out;
  // Reader clock 100 s behind the host; sent 2 ms after the read, received 1 ms after sending.
  for (int i = 0; i < 10; ++i) {
    const std::int64_t read_us = 1000000000LL + i * 10000;
    p.Feed(MakeTagEventLine("AA01", 1, -5000, 865700, 90.0, read_us, read_us + 2000),
           1100.0 + i * 0.01 + 0.003, &out);
  }
  ASSERT_EQ(out.size(), 10u);
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(out[i].stamp_s, 1100.0 + i * 0.01 + 0.001, 1e-6);
  EXPECT_NEAR(p.clock().offset_s, 100.001, 1e-6);
}

}  // namespace
}  // namespace monitor_rfid_reader
