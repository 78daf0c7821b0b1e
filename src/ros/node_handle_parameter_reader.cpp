#include "beacon_landing/ros/node_handle_parameter_reader.hpp"

#include <xmlrpcpp/XmlRpcValue.h>

namespace beacon_landing {

namespace {

// The parameter server keeps "1" and "1.0" apart; a double parameter accepts both.
bool numberFrom(XmlRpc::XmlRpcValue& value, double* number) {
  if (value.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
    *number = static_cast<double>(value);
    return true;
  }
  if (value.getType() == XmlRpc::XmlRpcValue::TypeInt) {
    *number = static_cast<int>(value);
    return true;
  }
  return false;
}

bool numberListFrom(XmlRpc::XmlRpcValue& value, std::vector<double>* list) {
  if (value.getType() != XmlRpc::XmlRpcValue::TypeArray) return false;
  list->resize(value.size());
  for (int i = 0; i < value.size(); ++i) {
    if (!numberFrom(value[i], &(*list)[i])) return false;
  }
  return true;
}

}  // namespace

ParamStatus NodeHandleParameterReader::fetch(const std::string& key, XmlRpc::XmlRpcValue* value) const {
  return nh_.getParam(key, *value) ? ParamStatus::kOk : ParamStatus::kAbsent;
}

ParamStatus NodeHandleParameterReader::getDouble(const std::string& key, double* value) const {
  XmlRpc::XmlRpcValue raw;
  if (fetch(key, &raw) == ParamStatus::kAbsent) return ParamStatus::kAbsent;
  return numberFrom(raw, value) ? ParamStatus::kOk : ParamStatus::kWrongType;
}

ParamStatus NodeHandleParameterReader::getInt(const std::string& key, int* value) const {
  XmlRpc::XmlRpcValue raw;
  if (fetch(key, &raw) == ParamStatus::kAbsent) return ParamStatus::kAbsent;
  if (raw.getType() != XmlRpc::XmlRpcValue::TypeInt) return ParamStatus::kWrongType;
  *value = static_cast<int>(raw);
  return ParamStatus::kOk;
}

ParamStatus NodeHandleParameterReader::getBool(const std::string& key, bool* value) const {
  XmlRpc::XmlRpcValue raw;
  if (fetch(key, &raw) == ParamStatus::kAbsent) return ParamStatus::kAbsent;
  if (raw.getType() != XmlRpc::XmlRpcValue::TypeBoolean) return ParamStatus::kWrongType;
  *value = static_cast<bool>(raw);
  return ParamStatus::kOk;
}

ParamStatus NodeHandleParameterReader::getString(const std::string& key, std::string* value) const {
  XmlRpc::XmlRpcValue raw;
  if (fetch(key, &raw) == ParamStatus::kAbsent) return ParamStatus::kAbsent;
  if (raw.getType() != XmlRpc::XmlRpcValue::TypeString) return ParamStatus::kWrongType;
  *value = static_cast<std::string>(raw);
  return ParamStatus::kOk;
}

ParamStatus NodeHandleParameterReader::getDoubleList(const std::string& key,
                                                     std::vector<double>* value) const {
  XmlRpc::XmlRpcValue raw;
  if (fetch(key, &raw) == ParamStatus::kAbsent) return ParamStatus::kAbsent;
  std::vector<double> list;
  if (!numberListFrom(raw, &list)) return ParamStatus::kWrongType;
  *value = std::move(list);
  return ParamStatus::kOk;
}

ParamStatus NodeHandleParameterReader::getDoublePairs(const std::string& key,
                                                      std::vector<std::array<double, 2>>* value) const {
  XmlRpc::XmlRpcValue raw;
  if (fetch(key, &raw) == ParamStatus::kAbsent) return ParamStatus::kAbsent;
  if (raw.getType() != XmlRpc::XmlRpcValue::TypeArray) return ParamStatus::kWrongType;
  std::vector<std::array<double, 2>> pairs(raw.size());
  for (int i = 0; i < raw.size(); ++i) {
    std::vector<double> pair;
    if (!numberListFrom(raw[i], &pair) || pair.size() != 2) return ParamStatus::kWrongType;
    pairs[i] = {pair[0], pair[1]};
  }
  *value = std::move(pairs);
  return ParamStatus::kOk;
}

std::string NodeHandleParameterReader::describe(const std::string& key) const {
  return "'" + key + "' (" + nh_.resolveName(key) + ")";
}

}  // namespace beacon_landing
