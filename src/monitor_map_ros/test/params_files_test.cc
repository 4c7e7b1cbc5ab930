// params/map_server.yaml lists every key of both nodelets' options (and the saver's loads).
#include <gtest/gtest.h>

#include <algorithm>

#include "monitor_common/options.h"
#include "monitor_map_ros/map_conversions.h"

namespace monitor_map_ros {
namespace {

std::vector<std::string> Keys(const YAML::Node& node) {
  std::vector<std::string> out;
  for (const auto& item : node) out.push_back(item.first.as<std::string>());
  std::sort(out.begin(), out.end());
  return out;
}

template <class Options>
std::vector<std::string> Expected() {
  std::vector<std::string> k = monitor_common::ListKeys<Options>();
  std::sort(k.begin(), k.end());
  return k;
}

TEST(ParamsFilesTest, MapServerYamlListsEveryKey) {
  const std::string path = std::string(MONITOR_PARAMS_DIR) + "/map_server.yaml";
  EXPECT_EQ(Keys(monitor_common::LoadYamlFile(path, "map_server")), Expected<MapServerOptions>());
  EXPECT_EQ(Keys(monitor_common::LoadYamlFile(path, "map_saver")), Expected<MapSaverOptions>());
  EXPECT_NO_THROW(monitor_common::OptionsFromYamlFile<MapSaverOptions>(path, "map_saver"));
  // map_file has no useful default: the shipped file leaves it empty, which must not validate.
  EXPECT_THROW(monitor_common::OptionsFromYamlFile<MapServerOptions>(path, "map_server"),
               monitor_common::OptionsError);
}

}  // namespace
}  // namespace monitor_map_ros
