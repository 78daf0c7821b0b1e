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
float32 processing_time_ms        # time spent in the estimator core for this frame
float32 latency_ms                # image callback entry to pose publication, measured in the node
float32 distance_to_landing_point_m   # horizontal distance of the base frame to the runway origin
float32 position_sigma_m          # sqrt of the trace of the position covariance
float32 yaw_sigma_deg
