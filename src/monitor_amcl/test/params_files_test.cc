// The shipped params files of the AMCL core load, validate and list every key.
#include <gtest/gtest.h>

#include <algorithm>

#include "monitor_amcl/amcl_options.h"
#include "monitor_common/options.h"

namespace monitor_amcl {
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

TEST(ParamsFilesTest, AmclOfflineYamlListsEveryKey) {
  const std::string path = std::string(MONITOR_PARAMS_DIR) + "/amcl_offline.yaml";
  EXPECT_NO_THROW(monitor_common::OptionsFromYamlFile<AmclOptions>(path));
  std::vector<std::string> in_file;
  CollectKeys(monitor_common::LoadYamlFile(path), "", &in_file);
  std::vector<std::string> expected = monitor_common::ListKeys<AmclOptions>();
  std::sort(in_file.begin(), in_file.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(in_file, expected);
}

}  // namespace
}  // namespace monitor_amcl
