#include "monitor_rfid_reader/event_parser.h"

#include <cmath>

#include <gtest/gtest.h>

#include "monitor_rfid_reader/reader_emulator.h"

namespace monitor_rfid_reader {
namespace {

constexpr double kPi = 3.14159265358979323846;

EventParser MakeParser() {
  return EventParser({{1, "antenna_1"}, {2, "antenna_2"}, {3, "antenna_3"}, {4, "antenna_4"}},
                     840e6, 960e6);
}

TEST(Iso8601Test, ParsesUtcAndOffsetsAndFractions) {
  std::int64_t us = 0;
  ASSERT_TRUE(ParseIso8601Us("1970-01-01T00:00:00Z", &us));
  EXPECT_EQ(us, 0);
  ASSERT_TRUE(ParseIso8601Us("2023-06-28T07:24:00.225324Z", &us));
  EXPECT_EQ(us, 1687937040225324LL);
  ASSERT_TRUE(ParseIso8601Us("2023-06-28T07:24:00.277766184Z", &us));  // ns truncated
  EXPECT_EQ(us, 1687937040277766LL);
  ASSERT_TRUE(ParseIso8601Us("2023-06-28T09:24:00.5+02:00", &us));
  EXPECT_EQ(us, 1687937040500000LL);
  ASSERT_TRUE(ParseIso8601Us("2024-02-29T23:59:59.999999-0100", &us));
  EXPECT_EQ(us, 1709254799999999LL);
  for (const char* bad : {"", "2023-06-28", "2023-06-28T07:24:00", "2023-13-01T00:00:00Z",
                          "2023-06-28T07:24:00.Z", "2023-06-28T07:24:00Zjunk", "yesterday"}) {
    EXPECT_FALSE(ParseIso8601Us(bad, &us)) << bad;
  }
}

TEST(Iso8601Test, FormatRoundTrips) {
  for (std::int64_t us : {0LL, 1687937040225324LL, 1709254799999999LL, 4102444800000001LL}) {
    std::int64_t back = -1;
    ASSERT_TRUE(ParseIso8601Us(FormatIso8601Us(us), &back)) << FormatIso8601Us(us);
    EXPECT_EQ(back, us);
  }
  EXPECT_EQ(FormatIso8601Us(1687937040225324LL), "2023-06-28T07:24:00.225324Z");
}

TEST(EventParserTest, ConvertsUnits) {
  const EventParser parser = MakeParser();
  const std::string line =
      R"({"timestamp":"2023-06-28T07:24:00.277766184Z","hostname":"r700","eventType":"tagInventory",)"
      R"("tagInventoryEvent":{"epcHex":"e2c451a3a5011fa00f354693","antennaPort":2,)"
      R"("peakRssiCdbm":-5750,"frequency":866900,"transmitPowerCdbm":3000,"phaseAngle":208.82,)"
      R"("lastSeenTime":"2023-06-28T07:24:00.225324Z"}})";
  const ParsedEvent ev = parser.Parse(line);
  ASSERT_EQ(ev.kind, EventKind::kRead) << ev.error;
  EXPECT_EQ(ev.read.epc, "E2C451A3A5011FA00F354693");
  EXPECT_EQ(ev.read.antenna_port, 2);
  EXPECT_EQ(ev.read.frame_id, "antenna_2");
  EXPECT_DOUBLE_EQ(ev.read.rssi_dbm, -57.5);
  EXPECT_DOUBLE_EQ(ev.read.frequency_hz, 866.9e6);
  EXPECT_NEAR(ev.read.phase_rad, 208.82 * kPi / 180.0, 1e-12);
  EXPECT_EQ(ev.read.reader_time_us, 1687937040225324ULL);
  EXPECT_EQ(ev.sent_time_us, 1687937040277766LL);
}

TEST(EventParserTest, PhaseOf360DegreesWrapsToZero) {
  const ParsedEvent ev =
      MakeParser().Parse(MakeTagEventLine("AB", 1, -6000, 865700, 360.0, 1000000, 1000000));
  ASSERT_EQ(ev.kind, EventKind::kRead) << ev.error;
  EXPECT_EQ(ev.read.phase_rad, 0.0);
}

TEST(EventParserTest, KeepAliveAndOtherEvents) {
  const EventParser parser = MakeParser();
  EXPECT_EQ(parser.Parse("").kind, EventKind::kKeepAlive);
  EXPECT_EQ(parser.Parse("\r").kind, EventKind::kKeepAlive);
  const ParsedEvent other = parser.Parse(
      R"({"timestamp":"2023-06-28T07:24:00Z","eventType":"inventoryStatus","inventoryStatusEvent":{}})");
  EXPECT_EQ(other.kind, EventKind::kOtherEvent);
  EXPECT_EQ(other.sent_time_us, 1687937040000000LL);
}

TEST(EventParserTest, RejectsBadInputWithAReason) {
  const EventParser parser = MakeParser();
  const std::string ok_prefix =
      R"({"eventType":"tagInventory","tagInventoryEvent":{"antennaPort":1,"peakRssiCdbm":-6000,)"
      R"("frequency":865700,"lastSeenTime":"2023-06-28T07:24:00Z",)";
  struct Case {
    std::string line;
    std::string reason;
  };
  const std::vector<Case> cases = {
      {"{not json", "not valid JSON"},
      {"[1,2]", "not a JSON object"},
      {R"({"eventType":"tagInventory"})", "tagInventoryEvent: missing"},
      {ok_prefix + R"("phaseAngle":10}})", "epcHex: missing"},
      {ok_prefix + R"("epcHex":"30XY","phaseAngle":10}})", "epcHex: not hex"},
      {ok_prefix + R"("epcHex":"301","phaseAngle":10}})", "epcHex: not hex"},
      {ok_prefix + R"("epcHex":3012,"phaseAngle":10}})", "epcHex: not a string"},
      {ok_prefix + R"("epcHex":"3012"}})", "phaseAngle: missing"},
      {ok_prefix + R"("epcHex":"3012","phaseAngle":-1}})", "phaseAngle"},
      {ok_prefix + R"("epcHex":"3012","phaseAngle":400}})", "phaseAngle"},
      {ok_prefix + R"("epcHex":"3012","phaseAngle":"10"}})", "phaseAngle: not a number"},
      {R"({"tagInventoryEvent":{"epcHex":"3012","antennaPort":1,"peakRssiCdbm":-6000,)"
       R"("frequency":865700000,"phaseAngle":10,"lastSeenTime":"2023-06-28T07:24:00Z"}})",
       "frequency"},
      {R"({"tagInventoryEvent":{"epcHex":"3012","antennaPort":1.5,"peakRssiCdbm":-6000,)"
       R"("frequency":865700,"phaseAngle":10,"lastSeenTime":"2023-06-28T07:24:00Z"}})",
       "antennaPort: not an integer"},
      {R"({"tagInventoryEvent":{"epcHex":"3012","antennaPort":1,"peakRssiCdbm":-6000,)"
       R"("frequency":865700,"phaseAngle":10,"lastSeenTime":"soon"}})",
       "lastSeenTime"},
      {R"({"timestamp":5,"tagInventoryEvent":{}})", "timestamp"},
  };
  for (const auto& c : cases) {
    const ParsedEvent ev = parser.Parse(c.line);
    EXPECT_EQ(ev.kind, EventKind::kMalformed) << c.line;
    EXPECT_NE(ev.error.find(c.reason), std::string::npos) << c.line << " -> " << ev.error;
  }
}

TEST(EventParserTest, UnknownPortIsNeverGivenAFrame) {
  const ParsedEvent ev =
      MakeParser().Parse(MakeTagEventLine("3012", 7, -6000, 865700, 10.0, 1000000, 1000000));
  EXPECT_EQ(ev.kind, EventKind::kUnknownPort);
  EXPECT_TRUE(ev.read.frame_id.empty());
  EXPECT_NE(ev.error.find("7"), std::string::npos);
}

}  // namespace
}  // namespace monitor_rfid_reader
