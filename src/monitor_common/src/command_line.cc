#include "monitor_common/command_line.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace monitor_common {
namespace {

bool Contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

// "<flag>: expected <what> in [lo, hi] (got '<value>')"; no range when it is unbounded.
UsageError BadNumber(const std::string& flag, const char* what, double lo, double hi, bool bounded,
                     const std::string& value) {
  char range[96] = "";
  if (bounded) std::snprintf(range, sizeof(range), " in [%g, %g]", lo, hi);
  return UsageError(flag + ": expected " + what + range + " (got '" + value + "')");
}

}  // namespace

double ParsedArgs::Number(const std::string& flag, double fallback, double lo, double hi) const {
  const auto it = values_.find(flag);
  if (it == values_.end()) return fallback;
  const std::string& s = it->second;
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size() && std::isfinite(v) && v >= lo && v <= hi) return v;
  } catch (const std::exception&) {
  }
  throw BadNumber(
      flag, "a number", lo, hi,
      lo > -std::numeric_limits<double>::max() || hi < std::numeric_limits<double>::max(), s);
}

int ParsedArgs::Integer(const std::string& flag, int fallback, int lo, int hi) const {
  const auto it = values_.find(flag);
  if (it == values_.end()) return fallback;
  const std::string& s = it->second;
  try {
    size_t used = 0;
    const long v = std::stol(s, &used);
    if (used == s.size() && v >= lo && v <= hi) return static_cast<int>(v);
  } catch (const std::exception&) {
  }
  throw BadNumber(flag, "a whole number", lo, hi,
                  lo > std::numeric_limits<int>::min() || hi < std::numeric_limits<int>::max(), s);
}

ParsedArgs ParseArgs(int argc, char** argv, const std::vector<std::string>& value_flags,
                     const std::vector<std::string>& switches,
                     const std::vector<std::string>& required) {
  ParsedArgs args;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      args.help_ = true;
      continue;
    }
    // ROS remappings and private parameters (__name:=x, _rate:=5, topic:=other), which roslaunch
    // appends to a <node>'s command line: not the tool's to parse (ros::removeROSArgs does the
    // same).
    if (arg.find(":=") != std::string::npos) continue;
    if (args.Has(arg)) throw UsageError(arg + " is given twice");
    if (Contains(switches, arg)) {
      args.switches_.insert(arg);
    } else if (Contains(value_flags, arg)) {
      if (i + 1 >= argc) throw UsageError(arg + " needs a value");
      args.values_[arg] = argv[++i];
    } else {
      throw UsageError("unknown argument '" + arg + "'");
    }
  }
  if (args.help_) return args;
  for (const auto& flag : required) {
    if (!args.Has(flag)) throw UsageError(flag + " is required");
  }
  return args;
}

}  // namespace monitor_common
