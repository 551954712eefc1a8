#pragma once
// The standard deviation of an image's pixel noise, estimated from the image alone (no flat
// reference frame): J. Immerkær, "Fast noise variance estimation", CVIU 64(2), 1996. Its 3 × 3
// mask
//
//      1 -2  1
//     -2  4 -2      (the difference of two Laplacians: 0 on every plane, i.e. on flat
//      1 -2  1       regions and linear shading such as vignetting)
//
// answers white noise of σ with a response r of standard deviation 6σ. Immerkær averages |r| over
// the image, which the edges of an AprilGrid (a large share of the pixels of a close board) pull
// up. We take the median of |r| instead (|r| is half-normal, median 0.6745 · 6σ), twice: the
// second time only over windows whose 9 pixels span at most 6σ̂ of the first (+1 for rounding),
// which pure noise exceeds in 0.07 % of windows and an edge's window always does (one pass read
// 14-25 % high on a close board, two read within 1.5 %, test_vision_image_noise). Windows touching
// a saturated pixel (0 or 255) are skipped: clipped noise would pull the estimate down.
//
// Used by the AprilGrid detector to set libapriltag's threshold contrast above what noise alone
// reaches (aprilgrid_detector.hpp); reported with every detection as a check on the images.

#include "liespline/vision/gray_image.hpp"

namespace liespline::vision {

/// σ of the pixel noise [grey levels], from the 3 × 3 windows centred on the interior pixels
/// (OpenCV's separable filter, erosion and dilation; |r| is counted up to 255, so σ up to 63).
/// Its resolution is 0.062 (a noiseless flat image gives that: integer grey levels); 0 when no
/// window without a saturated pixel exists (an empty, tiny or binary image). InvalidArgument for
/// an image whose pixels do not match its size.
double estimate_noise_sigma(const GrayImage& image);

}  // namespace liespline::vision
