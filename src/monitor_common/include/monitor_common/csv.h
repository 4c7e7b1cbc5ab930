// CSV input of the offline tools: a header line, then comma-separated records. Every error names
// the file and the 1-based line number. Blank lines and lines starting with '#' are skipped.
#ifndef MONITOR_COMMON_CSV_H_
#define MONITOR_COMMON_CSV_H_

#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace monitor_common {

// Thrown on malformed input; what() is "file:line: what is wrong".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Splits one line on commas (no quoting: the stack's formats never need it); trims spaces and a
// trailing '\r'.
std::vector<std::string> SplitCsvLine(const std::string& line, char separator = ',');

class CsvReader {
 public:
  // Opens `path` and reads its header. Throws InputError when the file cannot be opened, is empty,
  // or lacks one of `required_columns`. Reads gzip-compressed files when the name ends in ".gz".
  CsvReader(const std::string& path, const std::vector<std::string>& required_columns);
  ~CsvReader();

  // Reads the next record; false at the end of the file. Throws InputError when the record has a
  // different number of fields than the header.
  bool Next();

  // Column index of a header name, -1 when absent.
  int Column(const std::string& name) const;
  // Field access by column index; throw InputError naming file, line and column on bad values.
  const std::string& Str(int column) const;
  double Double(int column) const;  // finite or not: callers decide (NaN is a value to count)
  long long Int(int column) const;

  const std::string& path() const { return path_; }
  int line_number() const { return line_number_; }
  const std::vector<std::string>& header() const { return header_; }
  // "file:line: message", for callers that reject a record for their own reasons.
  std::string Where(const std::string& message) const;

 private:
  class Source;
  std::unique_ptr<Source> source_;
  std::string path_;
  int line_number_ = 0;
  std::vector<std::string> header_;
  std::vector<std::string> fields_;
};

}  // namespace monitor_common

#endif  // MONITOR_COMMON_CSV_H_
