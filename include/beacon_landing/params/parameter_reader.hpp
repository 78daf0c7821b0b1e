#pragma once
/*! \file parameter_reader.hpp
 *  A source of named parameters, so that one loader validates the same keys whether they come
 *  from the ROS parameter server (the nodelet) or from a YAML file (offline tools, tests).
 *  Keys are slash-separated and relative to the estimator's private namespace,
 *  e.g. "detector/k_sigma".
 */

#include <array>
#include <string>
#include <vector>

namespace beacon_landing {

/*! Outcome of one lookup: the loader keeps the default when a key is absent and refuses to start
 *  when it is present with the wrong type. */
enum class ParamStatus { kOk, kAbsent, kWrongType };

class ParameterReader {
 public:
  virtual ~ParameterReader() = default;

  /*! A number; integers are accepted as doubles. */
  virtual ParamStatus getDouble(const std::string& key, double* value) const = 0;
  virtual ParamStatus getInt(const std::string& key, int* value) const = 0;
  virtual ParamStatus getBool(const std::string& key, bool* value) const = 0;
  virtual ParamStatus getString(const std::string& key, std::string* value) const = 0;
  /*! A flat list of numbers, e.g. [0.1, 0.0, -0.2]. */
  virtual ParamStatus getDoubleList(const std::string& key, std::vector<double>* value) const = 0;
  /*! A list of two-element lists, e.g. [[0, 15], [0, -15]]. */
  virtual ParamStatus getDoublePairs(const std::string& key,
                                     std::vector<std::array<double, 2>>* value) const = 0;
  /*! Where a key lives, for error messages, e.g. "/uav/landing_estimator/detector/k_sigma". */
  virtual std::string describe(const std::string& key) const = 0;
};

}  // namespace beacon_landing
