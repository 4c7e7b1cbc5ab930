#include "monitor_common/csv.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <memory>

namespace monitor_common {

std::vector<std::string> SplitCsvLine(const std::string& line, char separator) {
  std::vector<std::string> out;
  std::string field;
  auto flush = [&]() {
    size_t b = field.find_first_not_of(" \t");
    size_t e = field.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? std::string() : field.substr(b, e - b + 1));
    field.clear();
  };
  for (char c : line) {
    if (c == separator) {
      flush();
    } else {
      field.push_back(c);
    }
  }
  flush();
  return out;
}

// Line source over a plain file or a gzip stream read through `gzip -dc` (no zlib dependency in the
// core; gzip is part of every Debian system).
class CsvReader::Source {
 public:
  explicit Source(const std::string& path) {
    const bool gz = path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
    if (gz) {
      std::FILE* probe = std::fopen(path.c_str(), "rb");
      if (!probe) return;
      std::fclose(probe);
      std::string quoted = "'";
      for (char c : path) quoted += (c == '\'') ? std::string("'\\''") : std::string(1, c);
      quoted += "'";
      pipe_ = popen(("gzip -dc " + quoted + " 2>/dev/null").c_str(), "r");
    } else {
      file_ = std::fopen(path.c_str(), "rb");
    }
  }
  ~Source() {
    if (pipe_) pclose(pipe_);
    if (file_) std::fclose(file_);
  }
  bool ok() const { return pipe_ || file_; }
  bool GetLine(std::string* line) {
    std::FILE* f = pipe_ ? pipe_ : file_;
    line->clear();
    int c;
    bool any = false;
    while ((c = std::fgetc(f)) != EOF) {
      any = true;
      if (c == '\n') return true;
      line->push_back(static_cast<char>(c));
    }
    return any;
  }

 private:
  std::FILE* pipe_ = nullptr;
  std::FILE* file_ = nullptr;
};

CsvReader::CsvReader(const std::string& path, const std::vector<std::string>& required_columns)
    : source_(new Source(path)), path_(path) {
  if (!source_->ok()) throw InputError(path + ": cannot open file");
  std::string line;
  while (true) {
    if (!source_->GetLine(&line)) throw InputError(path + ": empty file (no header line)");
    ++line_number_;
    if (!line.empty() && line[0] != '#' && line.find_first_not_of(" \t\r") != std::string::npos) {
      break;
    }
  }
  header_ = SplitCsvLine(line);
  for (const auto& name : required_columns) {
    if (Column(name) < 0) {
      throw InputError(Where("header lacks column '" + name + "' (header: " + line + ")"));
    }
  }
}

CsvReader::~CsvReader() = default;

bool CsvReader::Next() {
  std::string line;
  while (source_->GetLine(&line)) {
    ++line_number_;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) {
      continue;
    }
    fields_ = SplitCsvLine(line);
    if (fields_.size() != header_.size()) {
      throw InputError(Where("expected " + std::to_string(header_.size()) + " fields, got " +
                             std::to_string(fields_.size())));
    }
    return true;
  }
  return false;
}

int CsvReader::Column(const std::string& name) const {
  for (size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

const std::string& CsvReader::Str(int column) const { return fields_.at(column); }

double CsvReader::Double(int column) const {
  const std::string& s = fields_.at(column);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) {
    throw InputError(Where("column '" + header_[column] + "': not a number: '" + s + "'"));
  }
  return v;
}

long long CsvReader::Int(int column) const {
  const std::string& s = fields_.at(column);
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE) {
    throw InputError(Where("column '" + header_[column] + "': not an integer: '" + s + "'"));
  }
  return v;
}

std::string CsvReader::Where(const std::string& message) const {
  return path_ + ":" + std::to_string(line_number_) + ": " + message;
}

}  // namespace monitor_common
