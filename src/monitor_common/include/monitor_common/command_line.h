// Command lines of the offline tools: "--flag value" options and "--switch" options. One parser, so
// every tool rejects the same mistakes with the same one-line messages.
#ifndef MONITOR_COMMON_COMMAND_LINE_H_
#define MONITOR_COMMON_COMMAND_LINE_H_

#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace monitor_common {

// Thrown for a bad command line; what() is one line ("unknown argument '--x'"). Tools print it with
// their usage and exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ParsedArgs {
 public:
  bool Has(const std::string& option) const {
    return values_.count(option) > 0 || switches_.count(option) > 0;
  }
  // The flag's value, or `fallback` when it was not given.
  std::string Get(const std::string& flag, const std::string& fallback = "") const {
    auto it = values_.find(flag);
    return it == values_.end() ? fallback : it->second;
  }
  bool help() const { return help_; }

  // The flag's value as a number in [lo, hi], or `fallback` when it was not given. Throws
  // UsageError "<flag>: expected a number in [lo, hi] (got '<value>')" for anything else (a
  // trailing character, nan, out of range). Integer() also wants a whole number.
  double Number(const std::string& flag, double fallback,
                double lo = -std::numeric_limits<double>::max(),
                double hi = std::numeric_limits<double>::max()) const;
  int Integer(const std::string& flag, int fallback, int lo = std::numeric_limits<int>::min(),
              int hi = std::numeric_limits<int>::max()) const;

 private:
  friend ParsedArgs ParseArgs(int, char**, const std::vector<std::string>&,
                              const std::vector<std::string>&, const std::vector<std::string>&);
  std::map<std::string, std::string> values_;
  std::set<std::string> switches_;
  bool help_ = false;
};

// value_flags take a value, switches do not; -h / --help sets help() (and skips the required
// check); arguments with ":=" (ROS remappings) are skipped. Throws UsageError for an unknown
// option, a flag without a value, an option given twice, or a missing required flag.
ParsedArgs ParseArgs(int argc, char** argv, const std::vector<std::string>& value_flags,
                     const std::vector<std::string>& switches = {},
                     const std::vector<std::string>& required = {});

}  // namespace monitor_common

#endif  // MONITOR_COMMON_COMMAND_LINE_H_
