// params/sim.yaml loads, validates and lists every key of SimOptions; every shipped scenario loads.
#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>

#include "monitor_common/options.h"
#include "monitor_sim/simulator.h"

namespace monitor_sim {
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

TEST(ParamsFilesTest, SimYamlListsEveryKey) {
  const std::string path = std::string(MONITOR_PARAMS_DIR) + "/sim.yaml";
  EXPECT_NO_THROW(monitor_common::OptionsFromYamlFile<SimOptions>(path));
  std::vector<std::string> in_file;
  CollectKeys(monitor_common::LoadYamlFile(path), "", &in_file);
  std::vector<std::string> expected = monitor_common::ListKeys<SimOptions>();
  std::sort(in_file.begin(), in_file.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(in_file, expected) << path << " must list every key of SimOptions";
  // And with the defaults: the file documents them.
  const SimOptions loaded = monitor_common::OptionsFromYamlFile<SimOptions>(path);
  EXPECT_EQ(monitor_common::OptionsToYaml(loaded), monitor_common::OptionsToYaml(SimOptions()));
}

TEST(ParamsFilesTest, ShippedScenariosLoad) {
  int n = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(MONITOR_PARAMS_DIR) + "/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(LoadScenario(entry.path().string())) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 4);
}

}  // namespace
}  // namespace monitor_sim
