#pragma once
// tag36h11 as OpenCV's aruco module holds it (DICT_APRILTAG_36h11, 587 codes): the one source of
// the codes, for the renderer's pattern and the detector alike. Internal to src/vision.

#include <opencv2/aruco.hpp>

namespace liespline::vision::detail {

inline const cv::Ptr<cv::aruco::Dictionary>& tag36h11_dictionary() {
  static const cv::Ptr<cv::aruco::Dictionary> dictionary =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_APRILTAG_36h11);
  return dictionary;
}

}  // namespace liespline::vision::detail
