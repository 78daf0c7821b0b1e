#pragma once
/*! \file apriltag_peer.hpp
 *  The peer: AprilTag 3 (Debian's libapriltag), tag36h11, default detector settings, one thread.
 */

#include <opencv2/core.hpp>

struct apriltag_detector;
struct apriltag_family;

namespace beacon_landing {
namespace bench {

class AprilTagPeer {
 public:
  AprilTagPeer();
  ~AprilTagPeer();
  AprilTagPeer(const AprilTagPeer&) = delete;
  AprilTagPeer& operator=(const AprilTagPeer&) = delete;

  /*! Pastes tag36h11 id \p id (its white border included), \p size_px wide, into \p frame
   *  (mono8) with its top-left corner at (x, y). */
  void renderTag(int id, int size_px, int x, int y, cv::Mat* frame) const;
  /*! Detects tags in a mono8 frame; returns how many were found (and the id of the first). */
  int detect(const cv::Mat& frame, int* first_id = nullptr);

 private:
  apriltag_family* family_;
  apriltag_detector* detector_;
};

}  // namespace bench
}  // namespace beacon_landing
