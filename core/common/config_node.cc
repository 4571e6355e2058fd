#include "core/common/config_node.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "core/common/files.h"

namespace corridor {
namespace {

std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsMap()) return "a mapping";
  if (node.IsSequence()) return "a list";
  return fmt::format("'{}'", node.Scalar());
}

// A quoted scalar ('40', "40") is a string, never a number or a boolean.
bool IsQuoted(const YAML::Node& node) { return node.Tag() == "!"; }

// Plain decimal notation: YAML's hexadecimal (0x8), octal (0o10) and special
// values (.inf, .nan) are not numbers of a Corridor file.
bool IsDecimalNumber(const std::string& text) {
  static const std::regex kNumber(R"([-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?)");
  return std::regex_match(text, kNumber);
}
bool IsDecimalInteger(const std::string& text) {
  static const std::regex kInteger(R"([-+]?[0-9]+)");
  return std::regex_match(text, kInteger);
}

// The text of a mapping key; a key that is itself a mapping or a list
// ("? {a: 1}: x") is an error located at the key.
std::string KeyText(const YAML::Node& key, const std::string& source) {
  if (!key.IsScalar()) {
    throw InputError(source, key.Mark().line >= 0 ? key.Mark().line + 1 : 0, "",
                     fmt::format("expected a plain key, found {}", Describe(key)));
  }
  return key.Scalar();
}

std::string Quoted(const YAML::Node& node) {
  return fmt::format("the quoted string '{}' (write it without quotes)", node.Scalar());
}

}  // namespace

ConfigNode ConfigNode::LoadFile(const std::string& path) {
  CheckInputFile(path, "a YAML file");
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open the file for reading");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return LoadString(buffer.str(), path);
}

ConfigNode ConfigNode::LoadString(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                     fmt::format("not valid YAML ({})", e.msg));
  }
  if (!root.IsMap()) throw InputError(source, 1, "", "expected a YAML mapping at the top level");
  return ConfigNode(root, source, "");
}

ConfigNode::ConfigNode(YAML::Node node, std::string source, std::string path)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {}

int ConfigNode::line() const {
  if (!node_.IsDefined()) return 0;
  const YAML::Mark mark = node_.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

std::string ConfigNode::ChildPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool ConfigNode::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined();
}

std::vector<std::string> ConfigNode::Keys() const {
  std::vector<std::string> keys;
  if (!node_.IsMap()) return keys;
  for (const auto& kv : node_) keys.push_back(KeyText(kv.first, source_));
  return keys;
}

void ConfigNode::ExpectMap() const {
  if (!node_.IsMap()) Fail(fmt::format("expected a mapping, found {}", Describe(node_)));
}

void ConfigNode::ExpectOnly(std::initializer_list<const char*> allowed) const {
  ExpectOnly(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void ConfigNode::ExpectOnly(const std::vector<std::string>& allowed) const {
  ExpectMap();
  std::vector<std::string> seen;
  for (const auto& kv : node_) {
    const std::string key = KeyText(kv.first, source_);
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      const int key_line = kv.first.Mark().line >= 0 ? kv.first.Mark().line + 1 : line();
      throw InputError(source_, key_line, ChildPath(key), "duplicate key (given more than once)");
    }
    seen.push_back(key);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      const int key_line = kv.first.Mark().line >= 0 ? kv.first.Mark().line + 1 : line();
      throw InputError(source_, key_line, ChildPath(key),
                       fmt::format("unknown key; expected one of: {}", fmt::join(allowed, ", ")));
    }
  }
}

ConfigNode ConfigNode::Child(const std::string& key) const {
  ExpectMap();
  if (!Has(key)) throw InputError(source_, line(), ChildPath(key), "required field is missing");
  return ConfigNode(node_[key], source_, ChildPath(key));
}

std::optional<ConfigNode> ConfigNode::OptionalChild(const std::string& key) const {
  ExpectMap();
  if (!Has(key)) return std::nullopt;
  return ConfigNode(node_[key], source_, ChildPath(key));
}

ConfigNode ConfigNode::Element(std::size_t i) const {
  if (!node_.IsSequence()) Fail(fmt::format("expected a list, found {}", Describe(node_)));
  if (i >= node_.size()) Fail(fmt::format("expected at least {} elements", i + 1));
  return ConfigNode(node_[i], source_, fmt::format("{}[{}]", path_, i));
}

std::vector<ConfigNode> ConfigNode::Elements() const {
  if (!node_.IsSequence()) Fail(fmt::format("expected a list, found {}", Describe(node_)));
  std::vector<ConfigNode> out;
  out.reserve(node_.size());
  for (std::size_t i = 0; i < node_.size(); ++i) out.push_back(Element(i));
  return out;
}

double ConfigNode::AsDouble() const {
  if (!node_.IsScalar()) Fail(fmt::format("expected a number, found {}", Describe(node_)));
  if (IsQuoted(node_)) Fail("expected a number, found " + Quoted(node_));
  if (!IsDecimalNumber(node_.Scalar())) {
    Fail(fmt::format("expected a number (in decimal notation), found {}", Describe(node_)));
  }
  double value = 0.0;
  try {
    value = node_.as<double>();
  } catch (const YAML::Exception&) {
    Fail(fmt::format("expected a number, found {}", Describe(node_)));
  }
  if (!std::isfinite(value))
    Fail(fmt::format("expected a finite number, found {}", Describe(node_)));
  return value;
}

long long ConfigNode::AsInt() const {
  if (!node_.IsScalar()) Fail(fmt::format("expected an integer, found {}", Describe(node_)));
  if (IsQuoted(node_)) Fail("expected an integer, found " + Quoted(node_));
  if (!IsDecimalInteger(node_.Scalar())) {
    Fail(fmt::format("expected an integer (in decimal notation), found {}", Describe(node_)));
  }
  try {
    return node_.as<long long>();
  } catch (const YAML::Exception&) {
    Fail(fmt::format("expected an integer, found {}", Describe(node_)));
  }
}

bool ConfigNode::AsBool() const {
  if (!node_.IsScalar()) Fail(fmt::format("expected true or false, found {}", Describe(node_)));
  if (IsQuoted(node_)) Fail("expected true or false, found " + Quoted(node_));
  try {
    return node_.as<bool>();
  } catch (const YAML::Exception&) {
    Fail(fmt::format("expected true or false, found {}", Describe(node_)));
  }
}

std::string ConfigNode::AsString() const {
  if (!node_.IsScalar()) Fail(fmt::format("expected a string, found {}", Describe(node_)));
  return node_.Scalar();
}

std::vector<double> ConfigNode::AsDoubleList() const {
  std::vector<double> out;
  for (const auto& e : Elements()) out.push_back(e.AsDouble());
  return out;
}

double ConfigNode::GetDouble(const std::string& key) const { return Child(key).AsDouble(); }
double ConfigNode::GetDouble(const std::string& key, double default_value) const {
  return Has(key) ? Child(key).AsDouble() : default_value;
}
long long ConfigNode::GetInt(const std::string& key) const { return Child(key).AsInt(); }
long long ConfigNode::GetInt(const std::string& key, long long default_value) const {
  return Has(key) ? Child(key).AsInt() : default_value;
}
bool ConfigNode::GetBool(const std::string& key) const { return Child(key).AsBool(); }
bool ConfigNode::GetBool(const std::string& key, bool default_value) const {
  return Has(key) ? Child(key).AsBool() : default_value;
}
std::string ConfigNode::GetString(const std::string& key) const { return Child(key).AsString(); }
std::string ConfigNode::GetString(const std::string& key, const std::string& default_value) const {
  return Has(key) ? Child(key).AsString() : default_value;
}
std::vector<double> ConfigNode::GetDoubleList(const std::string& key) const {
  return Child(key).AsDoubleList();
}

double ConfigNode::GetDoubleIn(const std::string& key, double lo, double hi) const {
  const ConfigNode child = Child(key);
  const double value = child.AsDouble();
  if (value < lo || value > hi) {
    child.Fail(fmt::format("expected a number in [{:g}, {:g}], found {:g}", lo, hi, value));
  }
  return value;
}
double ConfigNode::GetDoubleIn(const std::string& key, double lo, double hi,
                               double default_value) const {
  return Has(key) ? GetDoubleIn(key, lo, hi) : default_value;
}
long long ConfigNode::GetIntIn(const std::string& key, long long lo, long long hi) const {
  const ConfigNode child = Child(key);
  const long long value = child.AsInt();
  if (value < lo || value > hi) {
    child.Fail(fmt::format("expected an integer in [{}, {}], found {}", lo, hi, value));
  }
  return value;
}
long long ConfigNode::GetIntIn(const std::string& key, long long lo, long long hi,
                               long long default_value) const {
  return Has(key) ? GetIntIn(key, lo, hi) : default_value;
}

std::string ConfigNode::GetEnum(const std::string& key,
                                const std::vector<std::string>& allowed) const {
  const ConfigNode child = Child(key);
  const std::string value = child.AsString();
  if (std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
    child.Fail(fmt::format("expected one of {}, found '{}'", fmt::join(allowed, ", "), value));
  }
  return value;
}
std::string ConfigNode::GetEnum(const std::string& key, const std::vector<std::string>& allowed,
                                const std::string& default_value) const {
  return Has(key) ? GetEnum(key, allowed) : default_value;
}

void ConfigNode::Fail(const std::string& what_expected) const {
  throw InputError(source_, line(), path_, what_expected);
}

void ConfigNode::FailAt(const std::string& key, const std::string& what_expected) const {
  if (Has(key)) Child(key).Fail(what_expected);
  throw InputError(source_, line(), ChildPath(key), what_expected);
}

}  // namespace corridor
