// Helpers of the monitor_map tests: a fresh temporary folder per test and small file writers.
#ifndef MONITOR_MAP_TEST_TEST_UTIL_H_
#define MONITOR_MAP_TEST_TEST_UTIL_H_

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace monitor_map {

inline std::string MakeTempDir() {
  char tmpl[] = "/tmp/monitor_map_test_XXXXXX";
  const char* dir = mkdtemp(tmpl);
  return dir ? dir : "/tmp";
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

inline std::string DataDir() {
  const char* env = std::getenv("MONITOR_DATA");
  return env ? env : std::string(MONITOR_REPO_DIR) + "/../shared/data";
}

inline bool FileExists(const std::string& path) { return std::ifstream(path).good(); }

}  // namespace monitor_map

#endif  // MONITOR_MAP_TEST_TEST_UTIL_H_
