#include "monitor_common/options.h"

#include <cmath>
#include <fstream>

namespace monitor_common {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : "|") + item;
  return out;
}

}  // namespace

Check& Check::Positive(const std::string& key, double value) {
  return That(std::isfinite(value) && value > 0.0, key, "must be > 0 (got " + Num(value) + ")");
}

Check& Check::NonNegative(const std::string& key, double value) {
  return That(std::isfinite(value) && value >= 0.0, key, "must be >= 0 (got " + Num(value) + ")");
}

Check& Check::InRange(const std::string& key, double value, double lo, double hi) {
  return That(std::isfinite(value) && value >= lo && value <= hi, key,
              "must be in [" + Num(lo) + ", " + Num(hi) + "] (got " + Num(value) + ")");
}

Check& Check::OneOf(const std::string& key, const std::string& value,
                    const std::vector<std::string>& allowed) {
  bool ok = false;
  for (const auto& a : allowed) ok = ok || a == value;
  return That(ok, key, "must be one of " + Join(allowed) + " (got '" + value + "')");
}

Check& Check::NotEmpty(const std::string& key, const std::string& value) {
  return That(!value.empty(), key, "must not be empty");
}

Check& Check::Size(const std::string& key, size_t size, size_t expected) {
  return That(
      size == expected, key,
      "must have " + std::to_string(expected) + " values (got " + std::to_string(size) + ")");
}

Check& Check::Nested(const std::string& key, const std::string& nested_error) {
  if (!Failed() && !nested_error.empty()) error_ = key + "." + nested_error;
  return *this;
}

Check& Check::That(bool ok, const std::string& key, const std::string& message) {
  if (!Failed() && !ok) error_ = key + ": " + message;
  return *this;
}

YamlOptionsReader::YamlOptionsReader(const YAML::Node& node, std::string source, std::string prefix)
    : node_(node), source_(std::move(source)), prefix_(std::move(prefix)) {}

bool YamlOptionsReader::Child(const std::string& key, YAML::Node* child) {
  visited_.insert(key);
  if (!node_ || !node_.IsMap()) return false;
  const YAML::Node& map = node_;  // const access: never inserts the key
  const YAML::Node found = map[key];
  if (!found.IsDefined() || found.IsNull()) return false;
  child->reset(found);
  return true;
}

void YamlOptionsReader::Fail(const std::string& key, const std::string& what) const {
  throw OptionsError(source_ + ": " + prefix_ + key + ": " + what);
}

template <class T>
T YamlOptionsReader::Scalar(const std::string& key, const YAML::Node& node,
                            const char* type_name) const {
  if (!node.IsScalar()) Fail(key, std::string("expected a ") + type_name);
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    Fail(key, std::string("expected a ") + type_name + " (got '" + node.Scalar() + "')");
  }
}

void YamlOptionsReader::operator()(const std::string& key, double& value) {
  YAML::Node child;
  if (Child(key, &child)) value = Scalar<double>(key, child, "number");
}

void YamlOptionsReader::operator()(const std::string& key, float& value) {
  YAML::Node child;
  if (Child(key, &child)) value = Scalar<float>(key, child, "number");
}

void YamlOptionsReader::operator()(const std::string& key, int& value) {
  YAML::Node child;
  if (!Child(key, &child)) return;
  const double d = Scalar<double>(key, child, "integer");
  if (d != std::floor(d) || std::fabs(d) > 2e9) Fail(key, "expected an integer");
  value = static_cast<int>(d);
}

void YamlOptionsReader::operator()(const std::string& key, bool& value) {
  YAML::Node child;
  if (Child(key, &child)) value = Scalar<bool>(key, child, "boolean (true/false)");
}

void YamlOptionsReader::operator()(const std::string& key, std::string& value) {
  YAML::Node child;
  if (Child(key, &child)) value = Scalar<std::string>(key, child, "string");
}

void YamlOptionsReader::operator()(const std::string& key, std::vector<double>& value) {
  YAML::Node child;
  if (!Child(key, &child)) return;
  if (!child.IsSequence()) Fail(key, "expected a list of numbers");
  std::vector<double> out;
  for (const auto& item : child) out.push_back(Scalar<double>(key, item, "list of numbers"));
  value = out;
}

void YamlOptionsReader::operator()(const std::string& key, std::vector<std::string>& value) {
  YAML::Node child;
  if (!Child(key, &child)) return;
  if (!child.IsSequence()) Fail(key, "expected a list of strings");
  std::vector<std::string> out;
  for (const auto& item : child) out.push_back(Scalar<std::string>(key, item, "list of strings"));
  value = out;
}

void YamlOptionsReader::Finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& item : node_) {
    const std::string key = item.first.as<std::string>();
    if (!visited_.count(key)) {
      std::string known;
      for (const auto& k : visited_) known += (known.empty() ? "" : ", ") + k;
      throw OptionsError(source_ + ": unknown key '" + prefix_ + key +
                         "' (known keys here: " + known + ")");
    }
  }
}

namespace {
void CollectYamlKeys(const YAML::Node& node, const std::string& prefix,
                     std::vector<std::string>* out) {
  for (const auto& item : node) {
    const std::string key = prefix + item.first.as<std::string>();
    if (item.second.IsMap()) {
      CollectYamlKeys(item.second, key + ".", out);
    } else {
      out->push_back(key);
    }
  }
}
}  // namespace

std::vector<std::string> ListYamlKeys(const YAML::Node& map) {
  std::vector<std::string> out;
  if (map && map.IsMap()) CollectYamlKeys(map, "", &out);
  return out;
}

YAML::Node LoadYamlFile(const std::string& path, const std::string& section) {
  std::ifstream in(path);
  if (!in) throw OptionsError(path + ": cannot open file");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::ParserException& e) {
    throw OptionsError(path + ":" + std::to_string(e.mark.line + 1) +
                       ": YAML syntax error: " + e.msg);
  }
  if (section.empty()) return root;
  YAML::Node node = root;
  std::stringstream parts(section);
  std::string part;
  while (std::getline(parts, part, '.')) {
    if (!node.IsMap() || !node[part]) {
      throw OptionsError(path + ": missing section '" + section + "'");
    }
    node = node[part];
  }
  return node;
}

}  // namespace monitor_common
