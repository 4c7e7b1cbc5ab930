#include "monitor_common/command_line.h"

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

namespace monitor_common {
namespace {

std::string ErrorOf(std::vector<const char*> argv) {
  argv.insert(argv.begin(), "tool");
  try {
    ParseArgs(static_cast<int>(argv.size()), const_cast<char**>(argv.data()), {"--in", "--out"},
              {"--global"}, {"--in"});
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(CommandLineTest, ValuesAndSwitches) {
  std::vector<const char*> argv = {"tool", "--in", "a.g2o", "--global"};
  const ParsedArgs a =
      ParseArgs(4, const_cast<char**>(argv.data()), {"--in", "--out"}, {"--global"}, {"--in"});
  EXPECT_EQ(a.Get("--in"), "a.g2o");
  EXPECT_EQ(a.Get("--out", "default"), "default");
  EXPECT_TRUE(a.Has("--global"));
  EXPECT_FALSE(a.Has("--out"));
  EXPECT_FALSE(a.help());
}

TEST(CommandLineTest, Errors) {
  EXPECT_EQ(ErrorOf({"--in", "a", "--bogus"}), "unknown argument '--bogus'");
  EXPECT_EQ(ErrorOf({"--in"}), "--in needs a value");
  EXPECT_EQ(ErrorOf({"--out", "x"}), "--in is required");
  EXPECT_EQ(ErrorOf({"--in", "a", "--in", "b"}), "--in is given twice");
  EXPECT_EQ(ErrorOf({"--help"}), "");  // help skips the required check
}

TEST(CommandLineTest, NumbersAreCheckedWithTheFlagInTheMessage) {
  std::vector<const char*> argv = {"tool",  "--rate", "2000.5", "--tags", "200",
                                   "--bad", "12x",    "--nan",  "nan"};
  const ParsedArgs a = ParseArgs(static_cast<int>(argv.size()), const_cast<char**>(argv.data()),
                                 {"--rate", "--tags", "--bad", "--nan", "--unused"});
  EXPECT_EQ(a.Number("--rate", 1.0, 0.0, 1e6), 2000.5);
  EXPECT_EQ(a.Number("--unused", 7.5), 7.5);
  EXPECT_EQ(a.Integer("--tags", 1, 1, 1000), 200);
  EXPECT_EQ(a.Integer("--unused", 3), 3);
  auto error = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error([&] { a.Number("--bad", 0.0, 0.0, 100.0); }),
            "--bad: expected a number in [0, 100] (got '12x')");
  EXPECT_EQ(error([&] { a.Number("--nan", 0.0); }), "--nan: expected a number (got 'nan')");
  EXPECT_EQ(error([&] { a.Number("--rate", 0.0, 0.0, 1000.0); }),
            "--rate: expected a number in [0, 1000] (got '2000.5')");
  EXPECT_EQ(error([&] { a.Integer("--rate", 0); }).rfind("--rate: expected a whole number", 0), 0u);
  EXPECT_EQ(error([&] { a.Integer("--tags", 0, 1, 100); }),
            "--tags: expected a whole number in [1, 100] (got '200')");
}

TEST(CommandLineTest, RosArgumentsAreSkipped) {
  std::vector<const char*> argv = {"tool", "--in", "a", "__name:=urdf", "_rate:=5", "__log:=/x"};
  const ParsedArgs a = ParseArgs(6, const_cast<char**>(argv.data()), {"--in"});
  EXPECT_EQ(a.Get("--in"), "a");
  EXPECT_EQ(ErrorOf({"--in", "a", "_rate"}), "unknown argument '_rate'");
}

}  // namespace
}  // namespace monitor_common
