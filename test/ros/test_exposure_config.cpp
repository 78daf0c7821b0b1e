// loadExposureConfig: the exposure/ keys of config/landing_estimator.yaml carry the code's
// defaults, every key the controller has is read and documented, bad values are named.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "beacon_landing/params/config_loader.hpp"
#include "beacon_landing/params/yaml_parameter_reader.hpp"

namespace beacon_landing {
namespace {

/*! The exposure/ keys named in the comments of exposure_controller.hpp's ExposureConfig. */
std::set<std::string> keysOfTheController() {
  std::ifstream header(BEACON_LANDING_EXPOSURE_HEADER);
  std::stringstream text;
  text << header.rdbuf();
  const std::string source = text.str();
  std::set<std::string> keys;
  const std::regex key_in_comment(R"(//\s*(exposure/\w+))");
  for (auto it = std::sregex_iterator(source.begin(), source.end(), key_in_comment); it != std::sregex_iterator(); ++it) {
    keys.insert((*it)[1]);
  }
  return keys;
}

YamlParameterReader shippedFile() {
  YamlParameterReader reader;
  std::string error;
  EXPECT_TRUE(YamlParameterReader::fromFile(BEACON_LANDING_CONFIG_FILE, &reader, &error)) << error;
  return reader;
}

std::string asText(const ExposureConfig& c) {
  std::ostringstream text;
  text << c.enabled << ' ' << c.initial << ' ' << c.min << ' ' << c.max << ' ' << c.reference_distance_m << ' '
       << c.band_min_at_reference << ' ' << c.band_max_at_reference << ' ' << c.min_distance_m << ' '
       << c.far_max_blob_area_px << ' ' << c.near_max_blob_area_px << ' ' << c.far_distance_m << ' '
       << c.near_distance_m << ' ' << c.target_blob_fraction << ' ' << c.blob_area_per_log_exposure_px << ' ' << c.blob_deadband_px << ' '
       << c.unsaturated_target_peak << ' ' << c.gain << ' ' << c.max_step_up << ' ' << c.max_step_down << ' '
       << c.search_after_frames << ' ' << c.search_step;
  return text.str();
}

TEST(ExposureConfigLoader, ShippedFileHoldsTheCodeDefaultsForEveryKey) {
  const YamlParameterReader shipped = shippedFile();
  ExposureConfig loaded;
  std::string error;
  ASSERT_TRUE(loadExposureConfig(shipped, &loaded, &error)) << error;
  EXPECT_EQ(asText(loaded), asText(ExposureConfig()));

  const std::set<std::string> keys = keysOfTheController();
  ASSERT_EQ(keys.size(), 21u) << "the header's comments could not be parsed, or a key is new";
  for (const std::string& key : keys) {
    double number = 0.0;
    bool flag = false;
    EXPECT_TRUE(shipped.getDouble(key, &number) == ParamStatus::kOk || shipped.getBool(key, &flag) == ParamStatus::kOk)
        << key << " is missing from config/landing_estimator.yaml";
    // Read by the loader: a wrong type under this key must be rejected by name.
    YamlParameterReader wrong;
    const std::string slash = key.substr(key.find('/') + 1);
    ASSERT_TRUE(YamlParameterReader::fromString("exposure: {" + slash + ": [1, 2]}", "test.yaml", &wrong, &error));
    ExposureConfig config;
    EXPECT_FALSE(loadExposureConfig(wrong, &config, &error)) << key << " is not read by loadExposureConfig";
    EXPECT_NE(error.find(key), std::string::npos) << error;
  }
}

TEST(ExposureConfigLoader, OutOfRangeValuesAreNamed) {
  auto rejected = [](const std::string& yaml, const std::string& key) {
    YamlParameterReader reader;
    std::string error;
    ASSERT_TRUE(YamlParameterReader::fromString(yaml, "test.yaml", &reader, &error)) << error;
    ExposureConfig config;
    EXPECT_FALSE(loadExposureConfig(reader, &config, &error)) << yaml;
    EXPECT_NE(error.find(key), std::string::npos) << "'" << error << "' does not name " << key;
  };
  rejected("exposure: {min: 2, max: 1}", "exposure/max");
  rejected("exposure: {initial: 10}", "exposure/initial");
  rejected("exposure: {gain: -0.5}", "exposure/gain");
  rejected("exposure: {search_after_frames: 0}", "exposure/search_after_frames");
  rejected("exposure: {band_min_at_reference: 30}", "exposure/band_max_at_reference");
  rejected("exposure: {max_step_down: .inf}", "exposure/max_step_down");
}

}  // namespace
}  // namespace beacon_landing
