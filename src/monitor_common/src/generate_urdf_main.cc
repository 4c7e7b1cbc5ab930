// generate_urdf [--params robot.yaml] [--out robot.urdf]: prints the MONITOR robot's URDF.
#include <iostream>

#include "monitor_common/atomic_file.h"
#include "monitor_common/options.h"
#include "monitor_common/tool_main.h"
#include "monitor_common/urdf_writer.h"

namespace {
const char* kUsage = "usage: generate_urdf [--params robot.yaml] [--out robot.urdf]";
}  // namespace

int main(int argc, char** argv) {
  monitor_common::ToolSpec tool{"generate_urdf", kUsage, {"--params", "--out"}};
  return monitor_common::RunTool(tool, argc, argv, [](const monitor_common::ParsedArgs& args) {
    monitor_common::RobotGeometryOptions geometry;
    if (args.Has("--params")) {
      geometry = monitor_common::OptionsFromYamlFile<monitor_common::RobotGeometryOptions>(
          args.Get("--params"));
    }
    const std::string urdf = monitor_common::GenerateUrdf(geometry);
    if (!args.Has("--out")) {
      std::cout << urdf;
    } else {
      monitor_common::WriteFileAtomically(args.Get("--out"), urdf);
    }
    return 0;
  });
}
