# State and health of the landing estimator, one message per processed camera frame.
std_msgs/Header header

uint8 INITIALIZING=0   # particles spread over the INS prior, no lock on the beacons yet
uint8 TRACKING=1       # the particle cloud is locked on the beacons
uint8 LOST=2           # no usable beacons or the likelihood collapsed: coasting on IMU + motion model
uint8 state
string state_name

float32 effective_sample_size     # Kish's ESS of the weights before resampling
uint32 particle_count
uint32 detections                 # bright spots found in the frame
uint32 visible_beacons            # beacons the estimate projects inside the image
uint32 matched_beacons            # of those, with a detection within the match radius
float32 mean_match_distance_px    # mean distance of matched beacons to their nearest detection
uint32 refinement_outliers        # lights the refinement left out far out as not their beacon's
                                  # (a hot spot in the blob; filter/refine_outlier_probability)
float32 processing_time_ms        # time spent in the estimator core for this frame
float32 latency_ms                # image callback entry to ~pose publication (the node's own share)
float32 stamp_latency_ms          # image header.stamp to ~pose publication (now - stamp): includes
                                  # exposure-to-driver, transport and queueing; what an autopilot sees
float32 distance_to_landing_point_m   # horizontal distance of the base frame to the runway origin
float32 position_sigma_m          # sqrt of the trace of the position covariance
float32 yaw_sigma_deg

# Integrity (README "Integrity"): consistency of this frame's lights with the estimate.
bool integrity_ok
uint8 INTEGRITY_OK=0
uint8 INTEGRITY_NOT_TRACKING=1
uint8 INTEGRITY_TOO_FEW_MATCHED=2
uint8 INTEGRITY_LOW_MATCHED_FRACTION=3
uint8 INTEGRITY_RESIDUALS_TOO_LARGE=4
uint8 INTEGRITY_SETTLING=5           # tracking for less than integrity/min_tracking_s
uint8 INTEGRITY_ALIAS_NOT_RULED_OUT=6 # the rows shifted by a spacing fit the lights as well
uint8 integrity_verdict
string integrity_verdict_name
float32 matched_fraction              # matched / visible beacons under the estimate
float32 residual_chi_square           # sum of squared residuals / integrity/residual_sigma_px^2
uint32 residual_degrees_of_freedom    # 2 per matched light minus 6 (beacons merged into one light: one)
float32 residual_chi_square_threshold # at integrity/false_alarm_probability
float32 rms_residual_px
float32 horizontal_protection_level_m # at integrity/confidence
float32 vertical_protection_level_m
float32 alias_probability             # posterior mass of the layout's aliases (README "Layout
                                      # aliases"); their spread is in the pose covariance
