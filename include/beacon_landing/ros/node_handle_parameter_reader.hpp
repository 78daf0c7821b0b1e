#pragma once
/*! \file node_handle_parameter_reader.hpp
 *  ParameterReader over the ROS parameter server, relative to a (private) node handle.
 */

#include <ros/node_handle.h>

#include "beacon_landing/params/parameter_reader.hpp"

namespace XmlRpc {
class XmlRpcValue;
}

namespace beacon_landing {

class NodeHandleParameterReader : public ParameterReader {
 public:
  explicit NodeHandleParameterReader(const ros::NodeHandle& private_nh) : nh_(private_nh) {}

  ParamStatus getDouble(const std::string& key, double* value) const override;
  ParamStatus getInt(const std::string& key, int* value) const override;
  ParamStatus getBool(const std::string& key, bool* value) const override;
  ParamStatus getString(const std::string& key, std::string* value) const override;
  ParamStatus getDoubleList(const std::string& key, std::vector<double>* value) const override;
  ParamStatus getDoublePairs(const std::string& key,
                             std::vector<std::array<double, 2>>* value) const override;
  std::string describe(const std::string& key) const override;

 private:
  /*! kAbsent or kOk with the raw value. */
  ParamStatus fetch(const std::string& key, XmlRpc::XmlRpcValue* value) const;

  ros::NodeHandle nh_;
};

}  // namespace beacon_landing
