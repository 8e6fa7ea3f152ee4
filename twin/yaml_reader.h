// Strict reading of a YAML mapping for configuration files: every key read is remembered so
// that unknown keys can be reported, and every mistake names the file, the line and the dotted
// key with what was expected (ConfigError, a std::invalid_argument: exit code 2 in the CLI).
#ifndef CONCHRC_TWIN_YAML_READER_H_
#define CONCHRC_TWIN_YAML_READER_H_

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace conchrc::twin {

class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// YAML text with every lone CR (old Mac line ends) turned into LF: yaml-cpp reads a CR-only file
// as one line and reports "illegal map value" at line 1. CRLF is left as it is (yaml-cpp reads it).
inline std::string NormalizeLineEnds(std::string text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n')) text[i] = '\n';
  }
  return text;
}

// Walks a YAML mapping, remembering which keys were read so unknown ones can be reported.
class YamlReader {
 public:
  YamlReader(const YAML::Node& node, std::string source, std::string path)
      : node_(node), source_(std::move(source)), path_(std::move(path)) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) Fail(node_, path_, "expected a mapping");
    RejectDuplicateKeys(node_, source_, path_);
  }

  // A key given twice in one mapping is an error (yaml-cpp keeps both, and a lookup silently
  // takes the first), naming the second one's line and the first one's. So is a key that is not
  // a name (`? [a, b]`, `{[1]: 2}`): reading it as a string threw yaml-cpp's "bad conversion"
  // past every caller (found by fuzz/cell_fuzz.cc); every mapping of a cell, scenario or bridge
  // file passes through here before its keys are read.
  static void RejectDuplicateKeys(const YAML::Node& map, const std::string& source,
                                  const std::string& path) {
    if (!map || !map.IsMap()) return;
    std::map<std::string, int> lines;
    for (const auto& entry : map) {
      if (!entry.first.IsScalar()) {
        std::ostringstream message;
        message << source;
        if (entry.first.Mark().line >= 0) message << ':' << entry.first.Mark().line + 1;
        message << ": " << (path.empty() ? std::string("top level") : path)
                << ": expected a name as key (got a list, a mapping or an empty key)";
        throw ConfigError(message.str());
      }
      const std::string key = entry.first.Scalar();
      const auto [first, inserted] = lines.emplace(key, entry.first.Mark().line + 1);
      if (!inserted) {
        std::ostringstream message;
        message << source << ':' << entry.first.Mark().line + 1 << ": "
                << (path.empty() ? key : path + "." + key) << ": duplicate key (first at line "
                << first->second << ")";
        throw ConfigError(message.str());
      }
    }
  }

  // A number in messages: shortest form (%g), never 300 digits.
  static std::string Number(double value) {
    std::ostringstream out;
    out << value;
    return out.str();
  }

  [[noreturn]] void Fail(const YAML::Node& at, const std::string& key,
                         const std::string& what) const {
    std::ostringstream message;
    message << source_;
    if (at && at.Mark().line >= 0) message << ':' << at.Mark().line + 1;
    message << ": " << key << ": " << what;
    throw ConfigError(message.str());
  }

  std::string Key(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  YAML::Node Get(const std::string& key) {
    seen_.insert(key);
    return node_ ? node_[key] : YAML::Node();
  }

  template <typename T>
  void Read(const std::string& key, T* value) {
    const YAML::Node child = Get(key);
    if (!child) return;
    // a list or mapping where a value is expected (yaml-cpp: "bad conversion", naming nothing)
    if (!child.IsScalar())
      Fail(child, Key(key), "expected " + TypeName(value) + ", got a list or mapping");
    // yaml-cpp reads "-1" into an unsigned integer as 2^64 - 1
    if (std::is_unsigned_v<T> && !child.Scalar().empty() && child.Scalar()[0] == '-') {
      Fail(child, Key(key), "expected " + TypeName(value));
    }
    try {
      *value = child.as<T>();
    } catch (const YAML::Exception&) {
      Fail(child, Key(key), "expected " + TypeName(value));
    }
  }

  void ReadNumber(const std::string& key, double* value, double low, double high) {
    Read(key, value);
    if (!(*value >= low && *value <= high)) {
      Fail(Get(key), Key(key), "expected a number in [" + Number(low) + ", " + Number(high) + "]");
    }
  }

  void ReadInt(const std::string& key, int* value, int low, int high) {
    Read(key, value);
    if (*value < low || *value > high) {
      Fail(Get(key), Key(key),
           "expected an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
    }
  }

  template <int N>
  void ReadVector(const std::string& key, Eigen::Matrix<double, N, 1>* value) {
    const YAML::Node child = Get(key);
    if (!child) return;
    if (!child.IsSequence() || static_cast<int>(child.size()) != N) {
      Fail(child, Key(key), "expected a list of " + std::to_string(N) + " numbers");
    }
    for (int i = 0; i < N; ++i) {
      try {
        (*value)(i) = child[static_cast<std::size_t>(i)].as<double>();
      } catch (const YAML::Exception&) {
        Fail(child, Key(key), "expected a list of " + std::to_string(N) + " numbers");
      }
      // .inf and .nan are numbers to YAML, not positions or sizes
      if (!std::isfinite((*value)(i))) {
        Fail(child, Key(key), "expected a list of " + std::to_string(N) + " finite numbers");
      }
    }
  }

  // A list of `count` non-empty names (any number >= 1 when count is 0).
  void ReadNames(const std::string& key, std::vector<std::string>* names, std::size_t count = 0) {
    const YAML::Node child = Get(key);
    if (!child) return;
    const std::string expected =
        count == 0 ? "a list of names" : "a list of " + std::to_string(count) + " names";
    if (!child.IsSequence() || child.size() == 0 || (count != 0 && child.size() != count)) {
      Fail(child, Key(key), "expected " + expected);
    }
    names->clear();
    for (const YAML::Node& entry : child) {
      if (!entry.IsScalar() || entry.Scalar().empty()) Fail(entry, Key(key), "expected " + expected);
      names->push_back(entry.Scalar());
    }
  }

  // Every key of the mapping must have been read.
  void Finish() const {
    if (!node_ || node_.IsNull()) return;
    for (const auto& entry : node_) {
      const std::string key = entry.first.Scalar();  // a name: RejectDuplicateKeys checked
      if (!seen_.count(key)) {
        std::string known;
        for (const std::string& name : seen_) known += (known.empty() ? "" : ", ") + name;
        Fail(entry.first, Key(key), "unknown key (expected one of: " + known + ")");
      }
    }
  }

  const std::string& source() const { return source_; }

 private:
  static std::string TypeName(const double*) { return "a number"; }
  static std::string TypeName(const int*) { return "an integer"; }
  static std::string TypeName(const bool*) { return "true or false"; }
  static std::string TypeName(const std::string*) { return "a string"; }
  static std::string TypeName(const std::uint64_t*) { return "a non-negative integer"; }
  template <typename T>
  static std::string TypeName(const T*) {
    return "a value of the right type";
  }

  YAML::Node node_;
  std::string source_;
  std::string path_;
  std::set<std::string> seen_;
};

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_YAML_READER_H_
