#include "apriltag_peer.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/common/zarray.h>
#include <apriltag/tag36h11.h>

#include <opencv2/imgproc.hpp>

namespace beacon_landing {
namespace bench {

AprilTagPeer::AprilTagPeer() : family_(tag36h11_create()), detector_(apriltag_detector_create()) {
  // Default settings (quad_decimate 2, quad_sigma 0, refine_edges 1, decode_sharpening 0.25);
  // nthreads is 1 by default and stays so: the one-thread numbers are the ones that count.
  apriltag_detector_add_family(detector_, family_);
}

AprilTagPeer::~AprilTagPeer() {
  apriltag_detector_destroy(detector_);
  tag36h11_destroy(family_);
}

void AprilTagPeer::renderTag(int id, int size_px, int x, int y, cv::Mat* frame) const {
  image_u8_t* tag = apriltag_to_image(family_, id);  // one pixel per bit, white border included
  const cv::Mat small(static_cast<int>(tag->height), static_cast<int>(tag->width), CV_8UC1, tag->buf,
                      static_cast<size_t>(tag->stride));
  cv::Mat big;
  cv::resize(small, big, cv::Size(size_px, size_px), 0, 0, cv::INTER_NEAREST);
  // A printed tag seen by a camera: slightly blurred, not full black and white.
  big.convertTo(big, CV_8UC1, 200.0 / 255.0, 30.0);
  cv::GaussianBlur(big, big, cv::Size(3, 3), 0.8);
  big.copyTo((*frame)(cv::Rect(x, y, size_px, size_px)));
  image_u8_destroy(tag);
}

int AprilTagPeer::detect(const cv::Mat& frame, int* first_id) {
  image_u8_t im{frame.cols, frame.rows, static_cast<int32_t>(frame.step[0]), frame.data};
  zarray_t* detections = apriltag_detector_detect(detector_, &im);
  const int n = zarray_size(detections);
  if (n > 0 && first_id) {
    apriltag_detection_t* d;
    zarray_get(detections, 0, &d);
    *first_id = d->id;
  }
  apriltag_detections_destroy(detections);
  return n;
}

}  // namespace bench
}  // namespace beacon_landing
