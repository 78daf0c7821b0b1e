#include "beacon_landing/params/yaml_parameter_reader.hpp"

#include <fstream>
#include <sstream>

namespace beacon_landing {

namespace {

std::vector<std::string> splitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream stream(key);
  std::string part;
  while (std::getline(stream, part, '/')) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

std::string joinParts(const std::vector<std::string>& parts, size_t begin, size_t end) {
  std::string joined;
  for (size_t i = begin; i < end; ++i) joined += (i > begin ? "/" : "") + parts[i];
  return joined;
}

// rosparam accepts both nesting and literal "a/b" keys, so both are tried, longest key first.
YAML::Node findIn(const YAML::Node& node, const std::vector<std::string>& parts, size_t begin) {
  if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  for (size_t end = parts.size(); end > begin; --end) {
    const YAML::Node child = node[joinParts(parts, begin, end)];
    if (!child.IsDefined()) continue;
    if (end == parts.size()) return child;
    const YAML::Node found = findIn(child, parts, end);
    if (found.IsDefined()) return found;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

// Quoted scalars are strings, as the parameter server would store them.
bool isPlainScalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() != "!"; }

template <typename T>
bool convertPlain(const YAML::Node& node, T* value) {
  return isPlainScalar(node) && YAML::convert<T>::decode(node, *value);
}

bool numberFrom(const YAML::Node& node, double* value) { return convertPlain(node, value); }

}  // namespace

bool YamlParameterReader::fromString(const std::string& text, const std::string& origin,
                                     YamlParameterReader* reader, std::string* error) {
  try {
    YAML::Node root = YAML::Load(text);
    if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);  // an empty file: all defaults
    if (!root.IsMap()) {
      *error = origin + ": the top level must be a map of parameter names";
      return false;
    }
    reader->root_ = root;
    reader->origin_ = origin;
    return true;
  } catch (const YAML::Exception& e) {
    *error = origin + ": " + e.what();
    return false;
  }
}

bool YamlParameterReader::fromFile(const std::string& path, YamlParameterReader* reader, std::string* error) {
  std::ifstream file(path);
  if (!file) {
    *error = path + ": cannot be opened";
    return false;
  }
  std::stringstream text;
  text << file.rdbuf();
  return fromString(text.str(), path, reader, error);
}

YAML::Node YamlParameterReader::find(const std::string& key) const {
  const YAML::Node node = findIn(root_, splitKey(key), 0);
  return node.IsDefined() && !node.IsNull() ? node : YAML::Node(YAML::NodeType::Undefined);
}

ParamStatus YamlParameterReader::getDouble(const std::string& key, double* value) const {
  const YAML::Node node = find(key);
  if (!node.IsDefined()) return ParamStatus::kAbsent;
  return numberFrom(node, value) ? ParamStatus::kOk : ParamStatus::kWrongType;
}

ParamStatus YamlParameterReader::getInt(const std::string& key, int* value) const {
  const YAML::Node node = find(key);
  if (!node.IsDefined()) return ParamStatus::kAbsent;
  return convertPlain(node, value) ? ParamStatus::kOk : ParamStatus::kWrongType;
}

ParamStatus YamlParameterReader::getBool(const std::string& key, bool* value) const {
  const YAML::Node node = find(key);
  if (!node.IsDefined()) return ParamStatus::kAbsent;
  return convertPlain(node, value) ? ParamStatus::kOk : ParamStatus::kWrongType;
}

ParamStatus YamlParameterReader::getString(const std::string& key, std::string* value) const {
  const YAML::Node node = find(key);
  if (!node.IsDefined()) return ParamStatus::kAbsent;
  if (!node.IsScalar()) return ParamStatus::kWrongType;
  double number;
  bool flag;
  if (isPlainScalar(node) && (numberFrom(node, &number) || convertPlain(node, &flag))) {
    return ParamStatus::kWrongType;  // the parameter server would hold a number or a bool here
  }
  *value = node.Scalar();
  return ParamStatus::kOk;
}

ParamStatus YamlParameterReader::getDoubleList(const std::string& key, std::vector<double>* value) const {
  const YAML::Node node = find(key);
  if (!node.IsDefined()) return ParamStatus::kAbsent;
  if (!node.IsSequence()) return ParamStatus::kWrongType;
  std::vector<double> list(node.size());
  for (size_t i = 0; i < node.size(); ++i) {
    if (!numberFrom(node[i], &list[i])) return ParamStatus::kWrongType;
  }
  *value = std::move(list);
  return ParamStatus::kOk;
}

ParamStatus YamlParameterReader::getDoublePairs(const std::string& key,
                                                std::vector<std::array<double, 2>>* value) const {
  const YAML::Node node = find(key);
  if (!node.IsDefined()) return ParamStatus::kAbsent;
  if (!node.IsSequence()) return ParamStatus::kWrongType;
  std::vector<std::array<double, 2>> pairs(node.size());
  for (size_t i = 0; i < node.size(); ++i) {
    const YAML::Node pair = node[i];
    if (!pair.IsSequence() || pair.size() != 2 || !numberFrom(pair[0], &pairs[i][0]) ||
        !numberFrom(pair[1], &pairs[i][1])) {
      return ParamStatus::kWrongType;
    }
  }
  *value = std::move(pairs);
  return ParamStatus::kOk;
}

std::string YamlParameterReader::describe(const std::string& key) const {
  return "'" + key + "' (in " + origin_ + ")";
}

}  // namespace beacon_landing
