#include "monitor_common/tool_main.h"

#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

namespace monitor_common {
namespace {

struct Outcome {
  int code = -1;
  std::string out, err;
  bool body_ran = false;
};

// Runs `tool` on "tool <args...>" with a body that reads --in and throws what --fail names.
Outcome RunFake(const ToolSpec& tool, std::vector<const char*> args) {
  args.insert(args.begin(), "tool");
  Outcome o;
  std::ostringstream out, err;
  o.code = RunTool(
      tool, static_cast<int>(args.size()), const_cast<char**>(args.data()),
      [&](const ParsedArgs& a) {
        o.body_ran = true;
        const std::string fail = a.Get("--fail");
        if (fail == "usage") throw UsageError("--in: not a file name");
        if (fail == "input") throw std::runtime_error("in.csv:3: bad value");
        out << "tool: read " << a.Get("--in") << "\n";
        return fail == "check" ? 1 : 0;
      },
      out, err);
  o.out = out.str();
  o.err = err.str();
  return o;
}

ToolSpec Tool() {
  return {"tool",
          "usage: tool --in F [--fail usage|input|check] [--verbose]",
          {"--in", "--fail"},
          {"--verbose"},
          {"--in"}};
}

TEST(ToolMainTest, Success) {
  const Outcome o = RunFake(Tool(), {"--in", "a.csv", "--verbose"});
  EXPECT_TRUE(o.body_ran);
  EXPECT_EQ(o.code, 0);
  EXPECT_EQ(o.out, "tool: read a.csv\n");
  EXPECT_EQ(o.err, "");
  EXPECT_EQ(RunFake(Tool(), {"--in", "a.csv", "--fail", "check"}).code, 1);  // the body's own code
}

TEST(ToolMainTest, UsageErrorsExit2WithTheUsage) {
  const std::string usage = Tool().usage;
  Outcome o = RunFake(Tool(), {"--in", "a.csv", "--bogus"});
  EXPECT_FALSE(o.body_ran);
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.out, "");
  EXPECT_EQ(o.err, "tool: unknown argument '--bogus'\n" + usage + "\n");
  EXPECT_EQ(RunFake(Tool(), {}).err, "tool: --in is required\n" + usage + "\n");
  EXPECT_EQ(RunFake(Tool(), {"--in"}).code, 2);
  // A UsageError from the body (a value ParseArgs cannot check) is the same kind of error.
  o = RunFake(Tool(), {"--in", "a.csv", "--fail", "usage"});
  EXPECT_TRUE(o.body_ran);
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.err, "tool: --in: not a file name\n" + usage + "\n");
  EXPECT_EQ(o.out, "");
}

TEST(ToolMainTest, AMultiLineUsageIsPrintedWhole) {
  ToolSpec tool = Tool();
  tool.usage = "usage: tool --in F\n  --in F  the input";
  Outcome o = RunFake(tool, {"--bogus"});
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.out, "");
  EXPECT_EQ(o.err, "tool: unknown argument '--bogus'\nusage: tool --in F\n  --in F  the input\n");
  o = RunFake(tool, {"-h"});
  EXPECT_EQ(o.code, 0);
  EXPECT_EQ(o.out, "usage: tool --in F\n  --in F  the input\n");
  EXPECT_EQ(o.err, "");
}

TEST(ToolMainTest, OtherErrorsExit1OnOneLine) {
  const Outcome o = RunFake(Tool(), {"--in", "a.csv", "--fail", "input"});
  EXPECT_EQ(o.code, 1);
  EXPECT_EQ(o.out, "");
  EXPECT_EQ(o.err, "tool: in.csv:3: bad value\n");
}

// --help / -h: the usage on stdout and exit 0, whatever else is on the command line (the required
// --in is not checked, the body does not run), for every tool alike.
TEST(ToolMainTest, HelpPrintsTheUsageOnStdoutAndExits0) {
  const std::string usage = Tool().usage;
  for (const std::vector<const char*>& args :
       std::vector<std::vector<const char*>>{{"--help"}, {"-h"}, {"--in", "a.csv", "--help"}}) {
    const Outcome o = RunFake(Tool(), args);
    EXPECT_FALSE(o.body_ran) << args.back();
    EXPECT_EQ(o.code, 0) << args.back();
    EXPECT_EQ(o.out, usage + "\n") << args.back();
    EXPECT_EQ(o.err, "") << args.back();
  }
}

TEST(ToolMainTest, DefaultStreamsAreStdoutAndStderr) {
  std::vector<const char*> args = {"tool", "--help"};
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const int code =
      RunTool(Tool(), 2, const_cast<char**>(args.data()), [](const ParsedArgs&) { return 5; });
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 0);
  EXPECT_EQ(out, Tool().usage + "\n");
  EXPECT_EQ(err, "");
  args = {"tool", "--in", "x", "--nope"};
  testing::internal::CaptureStderr();
  EXPECT_EQ(
      RunTool(Tool(), 4, const_cast<char**>(args.data()), [](const ParsedArgs&) { return 5; }), 2);
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "tool: unknown argument '--nope'\n" + Tool().usage + "\n");
}

}  // namespace
}  // namespace monitor_common
