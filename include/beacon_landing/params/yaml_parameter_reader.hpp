#pragma once
/*! \file yaml_parameter_reader.hpp
 *  ParameterReader over a YAML document laid out like a rosparam file loaded into the
 *  estimator's private namespace (config/landing_estimator.yaml): "detector/k_sigma" is found
 *  as `detector: {k_sigma: ...}` or as a literal `detector/k_sigma:` key.
 */

#include <yaml-cpp/yaml.h>

#include <string>

#include "beacon_landing/params/parameter_reader.hpp"

namespace beacon_landing {

class YamlParameterReader : public ParameterReader {
 public:
  /*! Parses YAML text; false with the parser's message (line and column) on a syntax error or
   *  when the document is not a map. \p origin names the source in messages. */
  static bool fromString(const std::string& text, const std::string& origin, YamlParameterReader* reader,
                         std::string* error);
  static bool fromFile(const std::string& path, YamlParameterReader* reader, std::string* error);

  ParamStatus getDouble(const std::string& key, double* value) const override;
  ParamStatus getInt(const std::string& key, int* value) const override;
  ParamStatus getBool(const std::string& key, bool* value) const override;
  ParamStatus getString(const std::string& key, std::string* value) const override;
  ParamStatus getDoubleList(const std::string& key, std::vector<double>* value) const override;
  ParamStatus getDoublePairs(const std::string& key,
                             std::vector<std::array<double, 2>>* value) const override;
  std::string describe(const std::string& key) const override;

 private:
  /*! The node at \p key, or an undefined node. A null value counts as absent. */
  YAML::Node find(const std::string& key) const;

  YAML::Node root_;
  std::string origin_;
};

}  // namespace beacon_landing
