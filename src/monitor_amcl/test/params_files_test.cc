// The shipped params files of the AMCL core load, validate and list every key.
#include <gtest/gtest.h>

#include <algorithm>

#include "monitor_amcl/amcl_options.h"
#include "monitor_common/options.h"

namespace monitor_amcl {
namespace {

TEST(ParamsFilesTest, AmclOfflineYamlListsEveryKey) {
  const std::string path = std::string(MONITOR_PARAMS_DIR) + "/amcl_offline.yaml";
  EXPECT_EQ(monitor_common::CheckParamsFile<AmclOptions>(path), "");
}

}  // namespace
}  // namespace monitor_amcl
