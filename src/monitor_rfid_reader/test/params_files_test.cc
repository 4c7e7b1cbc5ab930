// The shipped params files of the driver and of the replay source load, validate and list every
// key of their options structs.
#include <algorithm>

#include <gtest/gtest.h>

#include "monitor_common/options.h"
#include "monitor_rfid_reader/options.h"

namespace monitor_rfid_reader {
namespace {

void CollectKeys(const YAML::Node& node, const std::string& prefix, std::vector<std::string>* out) {
  for (const auto& item : node) {
    const std::string key = prefix + item.first.as<std::string>();
    if (item.second.IsMap()) {
      CollectKeys(item.second, key + ".", out);
    } else {
      out->push_back(key);
    }
  }
}

template <class Options>
void ExpectFileListsEveryKey(const std::string& file) {
  const std::string path = std::string(MONITOR_PARAMS_DIR) + "/" + file;
  EXPECT_NO_THROW(monitor_common::OptionsFromYamlFile<Options>(path)) << path;
  std::vector<std::string> in_file;
  CollectKeys(monitor_common::LoadYamlFile(path), "", &in_file);
  std::vector<std::string> expected = monitor_common::ListKeys<Options>();
  std::sort(in_file.begin(), in_file.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(in_file, expected) << path << " must list every key of its options struct";
}

TEST(ParamsFilesTest, RfidReaderYaml) {
  ExpectFileListsEveryKey<ReaderOptions>("rfid_reader.yaml");
}

TEST(ParamsFilesTest, RfidReplayYamlListsEveryKey) {
  // reads_csv is empty in the shipped file (set per run), so only the key list is checked, then a
  // copy with a path must validate.
  const std::string path = std::string(MONITOR_PARAMS_DIR) + "/rfid_replay.yaml";
  std::vector<std::string> in_file;
  YAML::Node node = monitor_common::LoadYamlFile(path);
  CollectKeys(node, "", &in_file);
  std::vector<std::string> expected = monitor_common::ListKeys<ReplayOptions>();
  std::sort(in_file.begin(), in_file.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(in_file, expected);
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
