// Options structs and their loaders.
//
// Every component of the stack has one options struct with its defaults in-class. A struct lists
// its keys once, in a Visit() member, and explains what is wrong with its values in Validate():
//
//   struct ArmOptions {
//     double radius_m = 0.25;  // arm radius [m], > 0
//     template <class V> void Visit(V& v) { v("radius_m", radius_m); }
//     std::string Validate() const {  // "" when valid
//       return Check().Positive("radius_m", radius_m).error();
//     }
//   };
//
// The same Visit() drives the YAML loader of the offline tools, the rosparam loader of the nodelets
// (monitor_ros_common converts the private namespace to YAML and calls the same loader) and the key
// listing used by the tests that check each params/*.yaml lists every key. Loading fails with one
// line naming the source, the full key path and what is wrong: an unknown key (a typo), a value of
// the wrong type, or a value Validate() rejects. There is no silent fallback to a default.
//
// Nested structs (any type with a Validate() member) are visited as YAML maps.
#ifndef MONITOR_COMMON_OPTIONS_H_
#define MONITOR_COMMON_OPTIONS_H_

#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace monitor_common {

// Thrown by the loaders; what() is the one-line message for the user.
class OptionsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

template <class T, class = void>
struct IsOptionsStruct : std::false_type {};
template <class T>
struct IsOptionsStruct<T, std::void_t<decltype(std::declval<const T&>().Validate())>>
    : std::true_type {};

// Collects the first problem found; keys are the struct's own (the loader prefixes the path).
class Check {
 public:
  Check& Positive(const std::string& key, double value);
  Check& NonNegative(const std::string& key, double value);
  Check& InRange(const std::string& key, double value, double lo, double hi);
  Check& OneOf(const std::string& key, const std::string& value,
               const std::vector<std::string>& allowed);
  Check& NotEmpty(const std::string& key, const std::string& value);
  Check& Size(const std::string& key, size_t size, size_t expected);
  // Adds the nested struct's error, prefixed with "key.".
  Check& Nested(const std::string& key, const std::string& nested_error);
  // A free-form condition: when !ok, records "key: message".
  Check& That(bool ok, const std::string& key, const std::string& message);
  const std::string& error() const { return error_; }

 private:
  bool Failed() const { return !error_.empty(); }
  std::string error_;
};

// Lists the full key paths of an options struct ("a.b.c").
class KeyLister {
 public:
  template <class T>
  void operator()(const std::string& key, T& value) {
    if constexpr (IsOptionsStruct<T>::value) {
      const std::string saved = prefix_;
      prefix_ = prefix_ + key + ".";
      value.Visit(*this);
      prefix_ = saved;
    } else {
      keys_.push_back(prefix_ + key);
    }
  }
  const std::vector<std::string>& keys() const { return keys_; }

 private:
  std::string prefix_;
  std::vector<std::string> keys_;
};

template <class Options>
std::vector<std::string> ListKeys() {
  Options options;
  KeyLister lister;
  options.Visit(lister);
  return lister.keys();
}

// Reads an options struct from a YAML map. Keys absent from the map keep their defaults; keys in
// the map that the struct does not have are errors (Finish()).
class YamlOptionsReader {
 public:
  // source: how the user knows this map (a file name, "rosparam /node"), used in messages.
  YamlOptionsReader(const YAML::Node& node, std::string source, std::string prefix = "");

  void operator()(const std::string& key, double& value);
  void operator()(const std::string& key, float& value);
  void operator()(const std::string& key, int& value);
  void operator()(const std::string& key, bool& value);
  void operator()(const std::string& key, std::string& value);
  void operator()(const std::string& key, std::vector<double>& value);
  void operator()(const std::string& key, std::vector<std::string>& value);

  template <class T>
  std::enable_if_t<IsOptionsStruct<T>::value> operator()(const std::string& key, T& value) {
    YAML::Node child;
    if (!Child(key, &child)) return;
    if (!child.IsMap()) Fail(key, "expected a map");
    YamlOptionsReader sub(child, source_, prefix_ + key + ".");
    value.Visit(sub);
    sub.Finish();
  }

  // Throws OptionsError naming the first key of the map that no Visit() call asked for.
  void Finish() const;

 private:
  // Marks `key` as known; true (and *child set) when the map has a non-null value for it.
  bool Child(const std::string& key, YAML::Node* child);
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;
  template <class T>
  T Scalar(const std::string& key, const YAML::Node& node, const char* type_name) const;

  YAML::Node node_;
  std::string source_;
  std::string prefix_;
  std::set<std::string> visited_;
};

// Loads, checks for unknown keys and validates. Throws OptionsError with a one-line message.
template <class Options>
Options OptionsFromYaml(const YAML::Node& node, const std::string& source) {
  Options options;
  if (node && !node.IsNull()) {
    if (!node.IsMap()) throw OptionsError(source + ": expected a map of parameters");
    YamlOptionsReader reader(node, source);
    options.Visit(reader);
    reader.Finish();
  }
  const std::string error = options.Validate();
  if (!error.empty()) throw OptionsError(source + ": " + error);
  return options;
}

// Reads a YAML file (optionally the sub-map at `section`, "" for the whole file).
YAML::Node LoadYamlFile(const std::string& path, const std::string& section = "");

template <class Options>
Options OptionsFromYamlFile(const std::string& path, const std::string& section = "") {
  const YAML::Node node = LoadYamlFile(path, section);
  return OptionsFromYaml<Options>(node, section.empty() ? path : path + " [" + section + "]");
}

// Full key paths of the scalar and list entries of a YAML map ("a.b.c"), in file order.
std::vector<std::string> ListYamlKeys(const YAML::Node& map);

// "" when the scalar/list keys of `map` are exactly the keys of Options, else what differs
// ("<source>: missing keys: ...; extra keys: ..."). Does not validate values.
template <class Options>
std::string KeysMismatch(const YAML::Node& map, const std::string& source) {
  const std::vector<std::string> in_file = ListYamlKeys(map);
  const std::set<std::string> have(in_file.begin(), in_file.end());
  const std::vector<std::string> expected_list = ListKeys<Options>();
  const std::set<std::string> expected(expected_list.begin(), expected_list.end());
  std::string missing, extra;
  for (const auto& key : expected) {
    if (!have.count(key)) missing += (missing.empty() ? "" : ", ") + key;
  }
  for (const auto& key : have) {
    if (!expected.count(key)) extra += (extra.empty() ? "" : ", ") + key;
  }
  if (missing.empty() && extra.empty()) return "";
  std::string out = source + ": does not list exactly the keys of its options struct;";
  if (!missing.empty()) out += " missing: " + missing + ";";
  if (!extra.empty()) out += " extra: " + extra + ";";
  return out;
}

// For the tests of shipped params files: "" when `path` (at `section`) loads, validates and lists
// exactly the keys of Options; otherwise what is wrong (load error, missing keys, extra keys).
template <class Options>
std::string CheckParamsFile(const std::string& path, const std::string& section = "") {
  try {
    OptionsFromYamlFile<Options>(path, section);
  } catch (const OptionsError& e) {
    return e.what();
  }
  return KeysMismatch<Options>(LoadYamlFile(path, section), path);
}

// Writes the options as YAML (every key, current values): used to document defaults.
class YamlOptionsWriter {
 public:
  explicit YamlOptionsWriter(YAML::Emitter* out) : out_(out) {}
  template <class T>
  void operator()(const std::string& key, T& value) {
    *out_ << YAML::Key << key << YAML::Value;
    if constexpr (IsOptionsStruct<T>::value) {
      *out_ << YAML::BeginMap;
      value.Visit(*this);
      *out_ << YAML::EndMap;
    } else if constexpr (std::is_same_v<T, std::vector<double>> ||
                         std::is_same_v<T, std::vector<std::string>>) {
      *out_ << YAML::Flow << value;
    } else {
      *out_ << value;
    }
  }

 private:
  YAML::Emitter* out_;
};

template <class Options>
std::string OptionsToYaml(Options options) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  YamlOptionsWriter writer(&out);
  options.Visit(writer);
  out << YAML::EndMap;
  return out.c_str();
}

}  // namespace monitor_common

#endif  // MONITOR_COMMON_OPTIONS_H_
