// params/sim.yaml loads, validates and lists every key of SimOptions; every shipped scenario loads.
#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>

#include "monitor_common/options.h"
#include "monitor_sim/simulator.h"

namespace monitor_sim {
namespace {

TEST(ParamsFilesTest, SimYamlListsEveryKey) {
  const std::string path = std::string(MONITOR_PARAMS_DIR) + "/sim.yaml";
  EXPECT_EQ(monitor_common::CheckParamsFile<SimOptions>(path), "");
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
