# What a landing controller consumes, from the estimate of the same frame (stamp = image stamp,
# frame_id = the runway frame). Runway frame: origin at the landing point on the centreline,
# x along the landing direction, y left, z up. Each sigma is 1-sigma, propagated to first order
# from the pose covariance. Parameters guidance/* (config/landing_estimator.yaml).
std_msgs/Header header

uint8 state                        # EstimatorStatus.state of the frame (use only when TRACKING)
bool integrity_ok                  # EstimatorStatus.integrity_ok of the frame

float64 along_track_distance_m     # to the landing point, positive before it
float64 along_track_sigma_m
float64 lateral_deviation_m        # from the centreline, positive when left of it
float64 lateral_sigma_m
float64 glide_path_height_m        # height of the glide path above the runway at this x
float64 height_above_glide_path_m  # positive above the glide path
float64 height_above_glide_path_sigma_m

# ILS-like angular deviations; meaningless near the aim point (angular_valid false there).
bool angular_valid
float64 glide_slope_deviation_deg  # elevation seen from the aim point minus glide_slope_deg, + above
float64 glide_slope_deviation_sigma_deg
float64 localizer_deviation_deg    # azimuth seen from the localizer (guidance/localizer_x_m), + left
float64 localizer_deviation_sigma_deg
float64 glide_slope_deg            # the configured slope, for the consumer's reference
