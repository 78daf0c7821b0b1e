// loadEstimatorConfig / loadPipelineOptions / loadOutputOptions / loadExposureConfig from YAML:
// defaults, types, names in the messages, cross-checks; the shipped config/landing_estimator.yaml
// carries the code's defaults for every key and the loaders read every key the code has.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/params/config_loader.hpp"
#include "beacon_landing/params/yaml_parameter_reader.hpp"

namespace beacon_landing {
namespace {

YamlParameterReader readerFor(const std::string& yaml) {
  YamlParameterReader reader;
  std::string error;
  EXPECT_TRUE(YamlParameterReader::fromString(yaml, "test.yaml", &reader, &error)) << error;
  return reader;
}

const char* kBeacons = "runway: {beacons: [[0, 15], [0, -15], [300, 15], [300, -15]]}\n";

TEST(ConfigLoader, AbsentKeysKeepTheDefaults) {
  EstimatorConfig config;
  std::string error;
  ASSERT_TRUE(loadEstimatorConfig(readerFor(kBeacons), &config, &error)) << error;
  const EstimatorConfig defaults;
  EXPECT_EQ(config.filter.particle_count, defaults.filter.particle_count);
  EXPECT_DOUBLE_EQ(config.detector.k_sigma, defaults.detector.k_sigma);
  EXPECT_DOUBLE_EQ(config.prior.sigma_yaw_rad, defaults.prior.sigma_yaw_rad);
  EXPECT_EQ(config.random_seed, defaults.random_seed);
  ASSERT_EQ(config.runway.beacons.size(), 4u);
  EXPECT_EQ(config.runway.beacons[2], Eigen::Vector2d(300, 15));
}

TEST(ConfigLoader, ReadsNestedAndSlashKeysAndConvertsDegrees) {
  const std::string yaml = std::string(kBeacons) +
                           "runway/azimuth_deg: 90\n"
                           "detector: {k_sigma: 3, window_px: 32}\n"
                           "filter/particle_count: 500\n"
                           "initial_pose: {x: -800.5, yaw_deg: 2}\n"
                           "magnetic_declination_deg: -4.5\n"
                           "random_seed: 7\n";
  EstimatorConfig config;
  std::string error;
  ASSERT_TRUE(loadEstimatorConfig(readerFor(yaml), &config, &error)) << error;
  EXPECT_DOUBLE_EQ(config.runway.azimuth_rad, kPi / 2);
  EXPECT_DOUBLE_EQ(config.detector.k_sigma, 3.0);  // an integer is a fine double
  EXPECT_EQ(config.detector.window_px, 32);
  EXPECT_EQ(config.filter.particle_count, 500);
  EXPECT_DOUBLE_EQ(config.prior.x, -800.5);
  EXPECT_NEAR(config.prior.yaw_rad, degToRad(2.0), 1e-12);
  EXPECT_NEAR(config.magnetic_declination_rad, degToRad(-4.5), 1e-12);
  EXPECT_EQ(config.random_seed, 7u);
}

/*! Loading must fail with a message naming \p key. */
void expectRejectedNaming(const std::string& yaml, const std::string& key) {
  EstimatorConfig config;
  std::string error;
  EXPECT_FALSE(loadEstimatorConfig(readerFor(yaml), &config, &error)) << yaml;
  EXPECT_NE(error.find(key), std::string::npos) << "error '" << error << "' does not name " << key;
}

TEST(ConfigLoader, WrongTypesAreNamed) {
  expectRejectedNaming(std::string(kBeacons) + "detector: {window_px: 2.5}", "detector/window_px");
  expectRejectedNaming(std::string(kBeacons) + "filter: {robust_q: fast}", "filter/robust_q");
  expectRejectedNaming(std::string(kBeacons) + "filter: {robust_q: '1.0'}", "filter/robust_q");
  expectRejectedNaming("runway: {beacons: [[0, 1, 2]]}", "runway/beacons");
  expectRejectedNaming("runway: {beacons: 5}", "runway/beacons");
}

TEST(ConfigLoader, NonFiniteAndNegativeValuesAreNamed) {
  expectRejectedNaming(std::string(kBeacons) + "detector: {k_sigma: .nan}", "detector/k_sigma");
  expectRejectedNaming(std::string(kBeacons) + "initial_pose: {z: .inf}", "initial_pose/z");
  expectRejectedNaming(std::string(kBeacons) + "random_seed: -1", "random_seed");
}

// These are checked by EstimatorConfig::validate() in the core, which names the parameter.
TEST(ConfigLoader, OutOfRangeValuesAreNamedByValidate) {
  expectRejectedNaming(std::string(kBeacons) + "filter: {particle_count: -5}", "filter/particle_count");
  expectRejectedNaming("runway: {beacons: []}", "runway/beacons");
}

TEST(ConfigLoader, SyntaxErrorsGiveTheOrigin) {
  YamlParameterReader reader;
  std::string error;
  EXPECT_FALSE(YamlParameterReader::fromString("detector: [1, 2", "broken.yaml", &reader, &error));
  EXPECT_NE(error.find("broken.yaml"), std::string::npos) << error;
  EXPECT_FALSE(YamlParameterReader::fromString("- 1\n- 2\n", "list.yaml", &reader, &error));
  EXPECT_FALSE(YamlParameterReader::fromFile("/nonexistent/params.yaml", &reader, &error));
}

TEST(PipelineOptionsLoader, DefaultsAndFallbackExtrinsics) {
  PipelineOptions options;
  std::string error;
  ASSERT_TRUE(loadPipelineOptions(readerFor(""), &options, &error)) << error;
  EXPECT_EQ(options.runway_frame, "runway");
  EXPECT_EQ(options.base_frame, "base_link");
  EXPECT_FALSE(options.has_camera_fallback);

  const std::string yaml =
      "base_frame: uav/base_link\n"
      "camera_fallback: {xyz: [1.5, 0, -0.2], rpy_deg: [-90, 0, -90]}\n"
      "time_jump_s: 2\n";
  ASSERT_TRUE(loadPipelineOptions(readerFor(yaml), &options, &error)) << error;
  EXPECT_EQ(options.base_frame, "uav/base_link");
  EXPECT_DOUBLE_EQ(options.time_jump_s, 2.0);
  ASSERT_TRUE(options.has_camera_fallback);
  // The usual forward-looking optical frame: its z (optical axis) is the body's x.
  const Eigen::Vector3d optical_axis_in_base = options.camera_fallback.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(optical_axis_in_base.isApprox(Eigen::Vector3d::UnitX(), 1e-12)) << optical_axis_in_base;
  const Eigen::Vector3d image_down_in_base = options.camera_fallback.linear() * Eigen::Vector3d::UnitY();
  EXPECT_TRUE(image_down_in_base.isApprox(-Eigen::Vector3d::UnitZ(), 1e-12)) << image_down_in_base;
  EXPECT_TRUE(options.camera_fallback.translation().isApprox(Eigen::Vector3d(1.5, 0, -0.2)));
}

TEST(PipelineOptionsLoader, RejectsEqualFramesAndHalfAFallback) {
  PipelineOptions options;
  std::string error;
  EXPECT_FALSE(loadPipelineOptions(readerFor("base_frame: runway"), &options, &error));
  EXPECT_NE(error.find("base_frame"), std::string::npos) << error;
  EXPECT_FALSE(loadPipelineOptions(readerFor("camera_fallback: {xyz: [0, 0, 0]}"), &options, &error));
  EXPECT_NE(error.find("camera_fallback/rpy_deg"), std::string::npos) << error;
  EXPECT_FALSE(loadPipelineOptions(readerFor("runway_frame: 5"), &options, &error));
  EXPECT_NE(error.find("runway_frame"), std::string::npos) << error;
  EXPECT_FALSE(loadPipelineOptions(readerFor("max_future_s: 0"), &options, &error));
  EXPECT_NE(error.find("max_future_s"), std::string::npos) << error;
}

TEST(OutputOptionsLoader, OdomFrameMustDifferAndTypesAreChecked) {
  const PipelineOptions pipeline;
  OutputOptions options;
  std::string error;
  ASSERT_TRUE(loadOutputOptions(readerFor("odom_frame: odom\npublish_tf: false"), pipeline, &options, &error))
      << error;
  EXPECT_EQ(options.odom_frame, "odom");
  EXPECT_FALSE(options.publish_tf);
  EXPECT_FALSE(loadOutputOptions(readerFor("odom_frame: base_link"), pipeline, &options, &error));
  EXPECT_NE(error.find("odom_frame"), std::string::npos) << error;
  EXPECT_FALSE(loadOutputOptions(readerFor("publish_tf: 3"), pipeline, &options, &error));
  EXPECT_NE(error.find("publish_tf"), std::string::npos) << error;
}

// The shipped parameter file must load as it is: every key in it has the right type.
TEST(ConfigLoader, ShippedParameterFileLoads) {
  YamlParameterReader reader;
  std::string error;
  ASSERT_TRUE(YamlParameterReader::fromFile(BEACON_LANDING_CONFIG_FILE, &reader, &error)) << error;
  EstimatorConfig config;
  PipelineOptions pipeline;
  OutputOptions output;
  EXPECT_TRUE(loadEstimatorConfig(reader, &config, &error)) << error;
  EXPECT_TRUE(loadPipelineOptions(reader, &pipeline, &error)) << error;
  EXPECT_TRUE(loadOutputOptions(reader, pipeline, &output, &error)) << error;
}

/*! Records which keys a loader asks for, and the scalars whose value in the file differs from
 *  the value the loader held before asking (it pre-fills the struct's default). */
class RecordingReader : public ParameterReader {
 public:
  explicit RecordingReader(const ParameterReader& inner) : inner_(inner) {}
  ParamStatus getDouble(const std::string& key, double* value) const override {
    return recordScalar(key, value, [&] { return inner_.getDouble(key, value); });
  }
  ParamStatus getInt(const std::string& key, int* value) const override {
    return recordScalar(key, value, [&] { return inner_.getInt(key, value); });
  }
  ParamStatus getBool(const std::string& key, bool* value) const override {
    return recordScalar(key, value, [&] { return inner_.getBool(key, value); });
  }
  ParamStatus getString(const std::string& key, std::string* value) const override {
    return recordScalar(key, value, [&] { return inner_.getString(key, value); });
  }
  ParamStatus getDoubleList(const std::string& key, std::vector<double>* value) const override {
    requested.insert(key);
    return inner_.getDoubleList(key, value);
  }
  ParamStatus getDoublePairs(const std::string& key, std::vector<std::array<double, 2>>* value) const override {
    requested.insert(key);
    return inner_.getDoublePairs(key, value);
  }
  std::string describe(const std::string& key) const override { return inner_.describe(key); }

  mutable std::set<std::string> requested;
  mutable std::vector<std::string> differing_from_default;

 private:
  template <typename T, typename Get>
  ParamStatus recordScalar(const std::string& key, T* value, Get get) const {
    requested.insert(key);
    const T default_value = *value;
    const ParamStatus status = get();
    if (status == ParamStatus::kOk && !same(*value, default_value)) {
      std::ostringstream text;
      text << key << ": " << *value << " in the file, " << default_value << " in the code";
      differing_from_default.push_back(text.str());
    }
    return status;
  }
  // The file writes numbers with up to 7 significant digits (degrees converted from radians).
  static bool same(double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(b)); }
  template <typename T>
  static bool same(const T& a, const T& b) {
    return a == b;
  }

  const ParameterReader& inner_;
};

/*! The keys under \p sections ("detector|filter") named in a header's comments
 *  ("// detector/k_sigma: ..."). */
std::set<std::string> keysNamedInComments(const char* header_path, const std::string& sections) {
  std::ifstream header(header_path);
  std::stringstream text;
  text << header.rdbuf();
  const std::string source = text.str();
  std::set<std::string> keys;
  const std::regex key_in_comment("//\\s*((" + sections + ")/\\w+)");
  for (auto it = std::sregex_iterator(source.begin(), source.end(), key_in_comment); it != std::sregex_iterator();
       ++it) {
    keys.insert((*it)[1]);
  }
  return keys;
}

/*! Every detector/, filter/ and integrity/ key named in estimator_config.hpp's comments, plus the others. */
std::set<std::string> keysOfTheCore() {
  std::set<std::string> keys = keysNamedInComments(BEACON_LANDING_CONFIG_HEADER, "detector|filter|integrity");
  keys.insert({"runway/azimuth_deg", "runway/beacons", "magnetic_declination_deg", "initial_pose/x", "initial_pose/y",
               "initial_pose/z", "initial_pose/yaw_deg", "initial_sigma/xy", "initial_sigma/z",
               "initial_sigma/yaw_deg", "random_seed"});
  return keys;
}

// The core gains tunables over time: each must be read by the loader and documented in the
// shipped parameter file, with the code's default (so the file never silently overrides it).
TEST(ConfigLoader, ReadsAndDocumentsEveryKeyOfTheCoreWithItsDefault) {
  YamlParameterReader shipped;
  std::string error;
  ASSERT_TRUE(YamlParameterReader::fromFile(BEACON_LANDING_CONFIG_FILE, &shipped, &error)) << error;
  const RecordingReader recorder(shipped);
  EstimatorConfig config;
  PipelineOptions pipeline;
  OutputOptions output;
  ASSERT_TRUE(loadEstimatorConfig(recorder, &config, &error)) << error;
  ASSERT_TRUE(loadPipelineOptions(recorder, &pipeline, &error)) << error;
  ASSERT_TRUE(loadOutputOptions(recorder, pipeline, &output, &error)) << error;
  for (const std::string& difference : recorder.differing_from_default) ADD_FAILURE() << difference;

  const std::set<std::string> keys = keysOfTheCore();
  ASSERT_GT(keys.size(), 30u) << "the header's comments could not be parsed";
  for (const std::string& key : keys) {
    EXPECT_TRUE(recorder.requested.count(key)) << key << " is not read by loadEstimatorConfig";
    double number;
    EXPECT_NE(shipped.getDouble(key, &number), ParamStatus::kAbsent)
        << key << " is missing from config/landing_estimator.yaml";
  }
}

// The exposure/ keys (exposure_controller.hpp's ExposureConfig).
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

  const std::set<std::string> keys = keysNamedInComments(BEACON_LANDING_EXPOSURE_HEADER, "exposure");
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
