// The shipped params files of the driver and of the replay source load, validate and list every
// key of their options structs.
#include <algorithm>

#include <gtest/gtest.h>

#include "monitor_common/options.h"
#include "monitor_rfid_reader/options.h"

namespace monitor_rfid_reader {
namespace {

template <class Options>
void ExpectFileListsEveryKey(const std::string& file) {
  const std::string path = std::string(MONITOR_PARAMS_DIR) + "/" + file;
  EXPECT_EQ(monitor_common::CheckParamsFile<Options>(path), "");
}

TEST(ParamsFilesTest, RfidReaderYaml) {
  ExpectFileListsEveryKey<ReaderOptions>("rfid_reader.yaml");
}

TEST(ParamsFilesTest, RfidReplayYamlListsEveryKey) {
  // reads_csv is empty in the shipped file (set per run), so only the key list is checked, then a
  // copy with a path must validate.
  const std::string path = std::string(MONITOR_PARAMS_DIR) + "/rfid_replay.yaml";
  YAML::Node node = monitor_common::LoadYamlFile(path);
  EXPECT_EQ(monitor_common::KeysMismatch<ReplayOptions>(node, path), "");
  node["reads_csv"] = "/tmp/reads.csv";
  EXPECT_NO_THROW(monitor_common::OptionsFromYaml<ReplayOptions>(node, path));
}

TEST(OptionsTest, RejectsBadAntennaMaps) {
  ReaderOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.antennas.ports = {1, 2, 2, 4};
  EXPECT_NE(o.Validate().find("antennas.ports"), std::string::npos) << o.Validate();
  o.antennas.ports = {1, 2, 3, 4.5};
  EXPECT_NE(o.Validate().find("antennas.ports"), std::string::npos);
  o.antennas.ports = {1, 2, 3};
  EXPECT_NE(o.Validate().find("antennas.frames"), std::string::npos);
  o = ReaderOptions();
  o.antennas.transmit_power_dbm[0] = 40;
  EXPECT_NE(o.Validate().find("antennas.transmit_power_dbm"), std::string::npos);
  o = ReaderOptions();
  o.base_url = "192.168.1.100";
  EXPECT_NE(o.Validate().find("base_url"), std::string::npos);
  o = ReaderOptions();
  o.extra_report_fields = {"phaseAngle2"};
  EXPECT_NE(o.Validate().find("extra_report_fields"), std::string::npos);
}

}  // namespace
}  // namespace monitor_rfid_reader
