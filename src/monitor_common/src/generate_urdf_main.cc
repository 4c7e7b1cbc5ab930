// generate_urdf [--params robot.yaml] [--out robot.urdf]: prints the MONITOR robot's URDF.
#include <cstring>
#include <iostream>

#include "monitor_common/atomic_file.h"
#include "monitor_common/options.h"
#include "monitor_common/urdf_writer.h"

int main(int argc, char** argv) {
  std::string params, out;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--params") && i + 1 < argc) {
      params = argv[++i];
    } else if (!std::strcmp(argv[i], "--out") && i + 1 < argc) {
      out = argv[++i];
    } else if (argv[i][0] != '_' && std::strncmp(argv[i], "__", 2) != 0) {
      std::cerr << "generate_urdf: unknown argument '" << argv[i]
                << "' (usage: generate_urdf [--params robot.yaml] [--out robot.urdf])\n";
      return 2;
    }
  }
  try {
    monitor_common::RobotGeometryOptions geometry;
    if (!params.empty()) {
      geometry = monitor_common::OptionsFromYamlFile<monitor_common::RobotGeometryOptions>(params);
    }
    const std::string urdf = monitor_common::GenerateUrdf(geometry);
    if (out.empty()) {
      std::cout << urdf;
    } else {
      monitor_common::WriteFileAtomically(out, urdf);
    }
  } catch (const std::exception& e) {
    std::cerr << "generate_urdf: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
