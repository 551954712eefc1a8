#pragma once
// Draws the image a camera sees of a Kalibr AprilGrid (aprilgrid_pattern.hpp): for each pixel on
// an edge, S × S supersamples spread evenly over the pixel's square, each unprojected through the
// camera model to a ray, intersected with the board's plane z = 0 and shaded by the pattern; the
// pixel is their mean, rounded. A pixel whose four corners see the same shade is drawn in that
// shade without supersampling (it loses only features thinner than a pixel). Samples whose ray
// misses the board's front side (the back of the paper, a ray parallel to the plane or pointing
// away) or that the model cannot unproject see `background`.
//
// The exact projections of the corners (CameraIntrinsics::project of T_c_t·p) are what a perfect
// detector finds in such an image, up to the supersampling's quantisation: this is the reference
// the detector's accuracy is measured against.
//
// Options: the supersampling, the grey levels, hidden tags, vignetting and Gaussian pixel noise.
//
// A moving camera (the overload with a PoseAtTime and an AprilGridExposure): the image's
// timestamp t is the middle of row 0's exposure, the convention of EuRoC's and Kalibr's
// mid-exposure stamps and of the calibration's corner residual (row r is seen at t + r·δ). Row r
// is exposed over [t + r·δ − e/2, t + r·δ + e/2] (e the exposure time, δ the line delay of a
// rolling shutter, row 0 first); the box filter over that interval is approximated by N
// sub-exposures at its stratified midpoints
//   τ_{r,k} = r·δ + e·((k + ½)/N − ½),   k = 0 … N − 1   (seconds after t),
// each drawn as a sharp image at T_c_t(τ_{r,k}) (row r alone when δ > 0), the pixel the mean of
// its N·S² samples, rounded once. So a row's image is the sharp image at its own pose: a
// rolling-shutter row r with e = 0 is exactly row r of the single-pose image at T_c_t(r·δ), and a
// constant pose blurs to exactly the sharp image. Each sub-exposure keeps the fast paths (the
// box around the board, the uniform pixels by their corners) with its own pose; the cost is N
// sharp images, and with δ > 0 1.5–2 times that (each row casts its top and bottom corners and
// projects the board's outline at its pose; measured in docs/detection.md).
//
// Vignetting (strength V): every rendered level, already rounded, is multiplied by f = 1 − V·ρ²
// before the noise and rounded again with it; ρ is the distance of the pixel's centre from the
// image's centre ((W − 1)/2, (H − 1)/2) over the distance of the image's corner pixels from it, so
// the centre keeps its level and the corners get (1 − V) of theirs (a quadratic approximation of
// the cos⁴ falloff; the image's centre rather than the principal point keeps it independent of
// the model).
//
// Noise: Gaussian, σ in grey levels, from a seeded generator (the same seed gives the same image),
// added after the vignetting, then rounded and clipped to [0, 255].

#include <cstdint>
#include <functional>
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
  /// V in [0, 1]: the image's corners get (1 − V) of their level, f = 1 − V·ρ² (0: none).
  double vignetting = 0.0;
  /// Gaussian noise added to every pixel [grey levels], >= 0 (0: none); then rounded and clipped
  /// to [0, 255].
  double noise_sigma = 0.0;
  std::uint64_t noise_seed = 1;
};

/// How an image is exposed while the camera moves (see the file comment for the times).
struct AprilGridExposure {
  double exposure_time_s = 0.0;  ///< e [s], >= 0 and finite (0: sharp)
  int sub_exposures = 8;         ///< N in [1, 256], the samples of the exposure (used when e > 0)
  double line_delay_s = 0.0;     ///< δ [s/row], >= 0 and finite (0: global shutter)
};

/// The target's pose in the camera T_c_t at τ seconds after the image's timestamp.
using PoseAtTime = std::function<SE3d(double tau_s)>;

/// The camera's image (camera.width × camera.height) of the target at T_c_t (p_c = T_c_t·p_t).
/// InvalidArgument for a checkerboard target, an invalid camera (CameraIntrinsics::check), a
/// non-finite pose or options outside their ranges.
GrayImage render_aprilgrid(const CameraIntrinsics& camera, const calibration::CalibrationTarget& target,
                           const SE3d& T_c_t, const AprilGridRenderOptions& options = {});

/// The image of the target seen from a moving camera, T_c_t_at(τ) at the times τ of `exposure`
/// (motion blur, rolling shutter). With e = 0 and δ = 0 it is the single-pose image at
/// T_c_t_at(0). InvalidArgument as the single-pose overload (a non-finite pose at any of the
/// times), and for exposure values outside their ranges.
GrayImage render_aprilgrid(const CameraIntrinsics& camera, const calibration::CalibrationTarget& target,
                           const PoseAtTime& T_c_t_at, const AprilGridExposure& exposure,
                           const AprilGridRenderOptions& options = {});

}  // namespace liespline::vision
