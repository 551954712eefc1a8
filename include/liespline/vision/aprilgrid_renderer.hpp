#pragma once
// Draws the image a camera sees of a Kalibr AprilGrid (aprilgrid_pattern.hpp): for each pixel on
// an edge, S × S supersamples spread evenly over the pixel's square, each unprojected through the
// camera model to a ray, intersected with the board's plane z = 0 and shaded by the pattern; the
// pixel is their mean, rounded. A pixel whose four corners see the same shade is drawn in that
// shade without supersampling (it loses only features thinner than a pixel). Samples whose ray misses the board's front side (the back of the paper, a
// ray parallel to the plane or pointing away) or that the model cannot unproject see `background`.
//
// The exact projections of the corners (CameraIntrinsics::project of T_c_t·p) are what a perfect
// detector finds in such an image, up to the supersampling's quantisation: this is the reference
// the detector's accuracy is measured against.
//
// Options: the supersampling, the grey levels, hidden tags, and Gaussian pixel noise (σ in grey
// levels, from a seeded generator: the same seed gives the same image). Later (not yet here):
// vignetting, and motion blur / rolling shutter,
// which need a pose per sample (render_aprilgrid would then take a pose function of the row and
// the sub-frame time instead of one T_c_t).

#include <cstdint>
#include <vector>

#include "liespline/calibration/calibration_target.hpp"
#include "liespline/camera/camera_models.hpp"
#include "liespline/groups/se3.hpp"
#include "liespline/vision/gray_image.hpp"

namespace liespline::vision {

struct AprilGridRenderOptions {
  int supersampling = 4;            ///< S: S × S samples per pixel, in [1, 16]
  double white_margin_tags = 0.5;   ///< the white margin around the board, in tag sizes, >= 0
  std::uint8_t black = 0;
  std::uint8_t white = 255;
  std::uint8_t background = 128;    ///< what lies beyond the board
  std::vector<int> hidden_tags;     ///< tags left blank (white), as Kalibr's --skip-ids
  /// Gaussian noise added to every pixel [grey levels], >= 0 (0: none); then rounded and clipped
  /// to [0, 255].
  double noise_sigma = 0.0;
  std::uint64_t noise_seed = 1;
};

/// The camera's image (camera.width × camera.height) of the target at T_c_t (p_c = T_c_t·p_t).
/// InvalidArgument for a checkerboard target, an invalid camera (CameraIntrinsics::check), a
/// non-finite pose or options outside their ranges.
GrayImage render_aprilgrid(const CameraIntrinsics& camera, const calibration::CalibrationTarget& target,
                           const SE3d& T_c_t, const AprilGridRenderOptions& options = {});

}  // namespace liespline::vision
