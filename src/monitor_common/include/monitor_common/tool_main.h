// The main() of an offline tool: parse the command line (ParseArgs), answer --help, run the tool,
// and turn its failures into the project's messages and exit codes, the same for every tool:
//   usage error (ParseArgs, or a UsageError thrown by the body)  -> "<name>: <what>\n<usage>\n"
//                                                                   on stderr, exit 2
//   any other std::exception thrown by the body                  -> "<name>: <what>\n" on stderr,
//                                                                   exit 1
//   --help / -h                                                  -> "<usage>\n" on stdout, exit 0
//   otherwise                                                    -> the body's return value (the
//                                                                   body prints its summary)
//
//   int main(int argc, char** argv) {
//     return monitor_common::RunTool({"pose_graph_optimize", kUsage, {"--in", "--out"}, {},
//                                     {"--in", "--out"}},
//                                    argc, argv, [](const monitor_common::ParsedArgs& args) {
//                                      ...;  // throws on bad input
//                                      std::printf("pose_graph_optimize: ... -> %s\n", ...);
//                                      return 0;
//                                    });
//   }
#ifndef MONITOR_COMMON_TOOL_MAIN_H_
#define MONITOR_COMMON_TOOL_MAIN_H_

#include <functional>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "monitor_common/command_line.h"

namespace monitor_common {

struct ToolSpec {
  // value_flags, switches, required: as ParseArgs'.
  ToolSpec(std::string name, std::string usage, std::vector<std::string> value_flags,
           std::vector<std::string> switches = {}, std::vector<std::string> required = {})
      : name(std::move(name)),
        usage(std::move(usage)),
        value_flags(std::move(value_flags)),
        switches(std::move(switches)),
        required(std::move(required)) {}

  std::string name;   // the tool's name, which starts every error line
  std::string usage;  // "usage: <name> ..." (may span lines; no final newline)
  std::vector<std::string> value_flags;
  std::vector<std::string> switches;
  std::vector<std::string> required;
};

// The body gets the parsed command line and returns the exit code (0 on success; a tool may
// return another code for a run that completed but failed its check, e.g. nav_sim_round).
using ToolBody = std::function<int(const ParsedArgs&)>;

// Runs `body` as described above; `out` / `err` stand for stdout / stderr (tests pass string
// streams). The body's own output goes wherever the body writes it.
int RunTool(const ToolSpec& tool, int argc, char** argv, const ToolBody& body,
            std::ostream& out = std::cout, std::ostream& err = std::cerr);

}  // namespace monitor_common

#endif  // MONITOR_COMMON_TOOL_MAIN_H_
