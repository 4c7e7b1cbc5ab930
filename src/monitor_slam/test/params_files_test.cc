// The shipped params files of this package load, validate and list every key.
#include <algorithm>

#include <gtest/gtest.h>

#include "monitor_common/options.h"
#include "monitor_slam/loop_closure.h"
#include "monitor_slam/pose_graph_optimizer.h"

namespace monitor_slam {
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

TEST(ParamsFilesTest, PoseGraphYaml) {
  ExpectFileListsEveryKey<PoseGraphOptions>("pose_graph.yaml");
}

TEST(ParamsFilesTest, LoopClosureYaml) {
  ExpectFileListsEveryKey<LoopClosureOptions>("loop_closure.yaml");
  const auto loaded = monitor_common::OptionsFromYamlFile<LoopClosureOptions>(
      std::string(MONITOR_PARAMS_DIR) + "/loop_closure.yaml");
  EXPECT_EQ(monitor_common::OptionsToYaml(loaded),
            monitor_common::OptionsToYaml(LoopClosureOptions()));
}

TEST(ParamsFilesTest, PoseGraphDefaultsMatchStruct) {
  const auto loaded = monitor_common::OptionsFromYamlFile<PoseGraphOptions>(
      std::string(MONITOR_PARAMS_DIR) + "/pose_graph.yaml");
  EXPECT_EQ(monitor_common::OptionsToYaml(loaded),
            monitor_common::OptionsToYaml(PoseGraphOptions()));
}

}  // namespace
}  // namespace monitor_slam
