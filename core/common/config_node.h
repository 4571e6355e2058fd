#pragma once
// Strict, location-aware access to YAML configuration files.
//
// Every Corridor configuration (missions, campaigns, dispersions, criteria)
// is read through ConfigNode so that a bad file always gets the same kind of
// message: the file, the line, the dotted field path and what was expected,
// thrown as InputError. Unknown keys are rejected by ExpectOnly(), so a typo
// is never silently ignored.

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "core/common/error.h"

namespace corridor {

class ConfigNode {
 public:
  // Parses a YAML file. Throws InputError when the file cannot be read or is
  // not valid YAML, or when its top level is not a mapping.
  static ConfigNode LoadFile(const std::string& path);
  // Parses YAML text; `source` names it in messages (a file path or "<string>").
  static ConfigNode LoadString(const std::string& text, const std::string& source);

  ConfigNode(YAML::Node node, std::string source, std::string path);

  const std::string& source() const { return source_; }
  // Dotted path of this node from the document root ("vehicle.aero"), empty at the root.
  const std::string& path() const { return path_; }
  // 1-based line of this node in the source, 0 when unknown.
  int line() const;
  const YAML::Node& raw() const { return node_; }

  bool IsMap() const { return node_.IsMap(); }
  bool IsSequence() const { return node_.IsSequence(); }
  bool IsScalar() const { return node_.IsScalar(); }
  // True when the mapping has `key`, also with an empty or `~` value: such a
  // value is given, and the typed getters reject it, rather than silently
  // taking the default.
  bool Has(const std::string& key) const;
  std::size_t size() const { return node_.size(); }
  // Keys of a mapping, in file order.
  std::vector<std::string> Keys() const;

  // Throws unless this node is a mapping whose keys all belong to `allowed`.
  void ExpectOnly(std::initializer_list<const char*> allowed) const;
  void ExpectOnly(const std::vector<std::string>& allowed) const;
  void ExpectMap() const;

  // Child of a mapping; throws when it is missing.
  ConfigNode Child(const std::string& key) const;
  std::optional<ConfigNode> OptionalChild(const std::string& key) const;
  // Element i of a sequence.
  ConfigNode Element(std::size_t i) const;
  std::vector<ConfigNode> Elements() const;

  // Scalar conversions of this node. Numbers and booleans must be plain
  // (unquoted) scalars; numbers must be in decimal notation.
  double AsDouble() const;
  long long AsInt() const;
  bool AsBool() const;
  std::string AsString() const;
  std::vector<double> AsDoubleList() const;

  // Typed fields of a mapping. The two-argument forms return the default when
  // the key is absent; a present key of the wrong type is always an error.
  double GetDouble(const std::string& key) const;
  double GetDouble(const std::string& key, double default_value) const;
  long long GetInt(const std::string& key) const;
  long long GetInt(const std::string& key, long long default_value) const;
  bool GetBool(const std::string& key) const;
  bool GetBool(const std::string& key, bool default_value) const;
  std::string GetString(const std::string& key) const;
  std::string GetString(const std::string& key, const std::string& default_value) const;
  std::vector<double> GetDoubleList(const std::string& key) const;

  // A double that must lie in [lo, hi] (inclusive); the message states the range.
  double GetDoubleIn(const std::string& key, double lo, double hi) const;
  double GetDoubleIn(const std::string& key, double lo, double hi, double default_value) const;
  long long GetIntIn(const std::string& key, long long lo, long long hi) const;
  long long GetIntIn(const std::string& key, long long lo, long long hi,
                     long long default_value) const;
  // A string that must be one of `allowed`.
  std::string GetEnum(const std::string& key, const std::vector<std::string>& allowed) const;
  std::string GetEnum(const std::string& key, const std::vector<std::string>& allowed,
                      const std::string& default_value) const;

  // Throws InputError located at this node (or at its child `key` when that
  // exists) naming the field and what was expected.
  [[noreturn]] void Fail(const std::string& what_expected) const;
  [[noreturn]] void FailAt(const std::string& key, const std::string& what_expected) const;

 private:
  std::string ChildPath(const std::string& key) const;

  YAML::Node node_;
  std::string source_;
  std::string path_;
};

}  // namespace corridor
