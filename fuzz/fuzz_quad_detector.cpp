// libFuzzer target: the quad detector and the feature extractor (features/quad_detector.h,
// features/feature_extractor.h) on images of arbitrary size, type, row padding and pixels.
//
// Input layout (fuzz_image.h, shared with the seed generator):
//   byte 0     flags: bits 0-2 pixel type (kPixelTypes), bit 3 padded rows (an ROI of a wider
//              matrix, so step > width * pixel size), bit 4 drawn pixels instead of raw bytes,
//              bit 5 fixed threshold instead of Otsu, bit 6 intrinsics from the input, bit 7
//              draw the debug overlay (features/feature_overlay.h) as the nodelet does
//   bytes 1-3  width, bytes 4-6 height (little endian; inputs of more than kMaxPixels pixels
//              are skipped)
//   byte 7     fixed threshold; byte 8 decimation 1..8; byte 9 subpixel window 1..8;
//   byte 10    edge window 0..7; byte 11 min_area 0..255 * 4 px^2
//   [bit 6]    fx, fy, cx, cy as four float32 (any bits, NaN included)
//   [bit 3]    1 byte: 1..16 columns of padding, half of them before the image
//   raw:       pixel bytes, row by row over the whole matrix (padding included); missing ones 0
//   drawn:     background grey, noise sigma, noise seed, then polygons of: grey, vertex count
//              (3..8, bit 7 anti-aliased), vertices as int16 x, y in 1/16 px
//
// Refused input: a std::exception from QuadDetector::detect(), from the FeatureExtractor
// constructor (intrinsics that are not finite with fx, fy > 0) or from drawFeatureOverlay().
// FeatureExtractor::extract() is documented never to throw for any image, so anything it throws
// is a finding; and its result must be invalid with a reason, or valid with finite features and
// a positive area (the README: never NaN); a valid one's reason is empty or kOverExposedMessage.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "fuzz_image.h"
#include "fuzz_support.h"
#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "fuzzy_visual_servo/features/feature_overlay.h"
#include "fuzzy_visual_servo/features/quad_detector.h"

namespace features = fuzzy_visual_servo::features;

namespace
{
bool finite(const Eigen::Vector2d& v)
{
  return std::isfinite(v.x()) && std::isfinite(v.y());
}

void checkFeatures(const features::QuadFeatures& f)
{
  if (!f.valid)
  {
    fvs_fuzz::require(!f.reason.empty(), "invalid features without a reason");
    return;
  }
  // Valid features carry no reason, or the one that forbids arriving on an over-exposed square
  // (quad_features.h).
  fvs_fuzz::require(f.reason.empty() || f.reason == features::kOverExposedMessage,
                    "valid features with a reason: " + f.reason);
  bool ok = finite(f.centre) && f.vanishing_point_12_34.allFinite() && f.vanishing_point_13_24.allFinite();
  for (const auto& c : f.corners)
    ok = ok && finite(c);
  for (double v : { f.f1, f.f2, f.f3, f.f4, f.f5, f.f6, f.f4_inverse, f.f5_inverse })
    ok = ok && std::isfinite(v);
  fvs_fuzz::require(ok, "valid features that are not finite: F1..F6 = " + std::to_string(f.f1) + ", " +
                            std::to_string(f.f2) + ", " + std::to_string(f.f3) + ", " + std::to_string(f.f4) + ", " +
                            std::to_string(f.f5) + ", " + std::to_string(f.f6));
  fvs_fuzz::require(f.f3 > 0.0, "valid features with an area F3 = " + std::to_string(f.f3) + " <= 0");
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  // OpenCV's worker threads would spin on the other core between the small calls of one image;
  // the algorithms are the same on one thread.
  cv::setNumThreads(0);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  fvs_fuzz::ByteReader in(data, size);
  fvs_fuzz::ImageCase c;
  if (!fvs_fuzz::decodeImageCase(in, &c))
    return 0;

  const features::QuadDetector detector(c.config);
  std::optional<features::QuadDetection> detection;
  fvs_fuzz::refused("", [&] { detection = detector.detect(c.image); });

  std::optional<features::FeatureExtractor> extractor;
  if (fvs_fuzz::refused("", [&] { extractor.emplace(c.config, c.intrinsics); }))
    return 0;
  // Documented never to throw: not guarded, anything it throws ends the run as a finding.
  const features::QuadFeatures f = extractor->extract(c.image);
  checkFeatures(f);
  // The extractor detects with the same configuration, so it marks over-exposure exactly when
  // the detector measured the square's grey level at the top.
  if (f.reason == features::kOverExposedMessage)
    fvs_fuzz::require(detection && detection->ok() && detection->overExposed(),
                      "over-exposure reported on a square the detector did not measure at the top");
  // The debug image, for the images the nodelet passes on (cv_bridge gives mono8 or bgr8). Its
  // contract says nothing about throwing (cvtColor refuses an empty image); the nodelet's
  // callback catches std::exception.
  if (c.overlay && (c.image.type() == CV_8UC1 || c.image.type() == CV_8UC3))
    fvs_fuzz::refused("", [&] {
      const cv::Mat overlay = features::drawFeatureOverlay(c.image, f);
      fvs_fuzz::require(c.image.empty() || (overlay.type() == CV_8UC3 && overlay.size() == c.image.size()),
                        "overlay is no bgr8 image of the input's size");
    });
  return 0;
}
