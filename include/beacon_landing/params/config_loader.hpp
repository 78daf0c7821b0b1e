#pragma once
/*! \file config_loader.hpp
 *  Reads and validates every estimator parameter from a ParameterReader. Absent keys keep the
 *  defaults of the structs; a key of the wrong type, a non-finite or out-of-range value fails
 *  with a message that names the parameter, so the nodelet can refuse to start.
 */

#include <string>

#include "beacon_landing/core/estimator_config.hpp"
#include "beacon_landing/core/exposure_controller.hpp"
#include "beacon_landing/params/parameter_reader.hpp"
#include "beacon_landing/params/pipeline_options.hpp"

namespace beacon_landing {

/*! The core's tunables (keys as in estimator_config.hpp), then EstimatorConfig::validate(). */
bool loadEstimatorConfig(const ParameterReader& reader, EstimatorConfig* config, std::string* error);

/*! runway_frame, base_frame, camera_fallback/{xyz,rpy_deg}, camera_tf_wait_s, max_future_s,
 *  time_jump_s. The two frames must differ. */
bool loadPipelineOptions(const ParameterReader& reader, PipelineOptions* options, std::string* error);

/*! odom_frame, publish_tf, transform_tolerance_s, particles_rate_hz, camera_info_warn_s, guidance/..., diagnostics/...;
 *  odom_frame must differ from the pipeline's frames. */
bool loadOutputOptions(const ParameterReader& reader, const PipelineOptions& pipeline, OutputOptions* options,
                       std::string* error);

/*! The exposure/ keys (as in exposure_controller.hpp), then ExposureConfig::validate(). */
bool loadExposureConfig(const ParameterReader& reader, ExposureConfig* config, std::string* error);

}  // namespace beacon_landing
