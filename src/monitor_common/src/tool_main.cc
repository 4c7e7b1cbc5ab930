#include "monitor_common/tool_main.h"

namespace monitor_common {

int RunTool(const ToolSpec& tool, int argc, char** argv, const ToolBody& body, std::ostream& out,
            std::ostream& err) {
  try {
    const ParsedArgs args = ParseArgs(argc, argv, tool.value_flags, tool.switches, tool.required);
    if (args.help()) {
      out << tool.usage << "\n";
      return 0;
    }
    return body(args);
  } catch (const UsageError& e) {
    err << tool.name << ": " << e.what() << "\n" << tool.usage << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << tool.name << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace monitor_common
