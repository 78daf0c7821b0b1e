# The bright spots of one camera frame; header copied from the image.
std_msgs/Header header
BeaconDetection[] detections
