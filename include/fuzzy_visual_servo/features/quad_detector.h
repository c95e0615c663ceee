#ifndef FUZZY_VISUAL_SERVO_FEATURES_QUAD_DETECTOR_H
#define FUZZY_VISUAL_SERVO_FEATURES_QUAD_DETECTOR_H

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "fuzzy_visual_servo/common/lens_distortion.h"
#include "fuzzy_visual_servo/features/quad_features.h"

namespace fuzzy_visual_servo
{
namespace features
{
enum class ThresholdMode
{
  Otsu,  ///< threshold chosen per image by Otsu's method
  Fixed  ///< QuadDetectorConfig::fixed_threshold
};

/// Why a detection failed; each has a stable snake_case name (detectionStatusName()).
enum class DetectionStatus
{
  Ok,
  EmptyImage,        ///< image has no pixels or is not 8-bit mono/bgr
  NoBlob,            ///< no bright region of at least min_area
  CutByBorder,       ///< the largest bright region touches the image border
  NotQuadrilateral,  ///< the largest region is not a convex quadrangle
  Ambiguous          ///< a second bright region of similar size competes with the largest
};

const char* detectionStatusName(DetectionStatus status);

struct QuadDetectorConfig
{
  ThresholdMode threshold_mode = ThresholdMode::Otsu;
  int fixed_threshold = 128;       ///< grey level used in Fixed mode [0..255]
  double min_area = 100.0;         ///< smallest accepted blob area [px^2]
  int subpixel_window = 4;         ///< half size of the cv::cornerSubPix search window [px]
  double ambiguity_ratio = 0.5;    ///< second blob at least this fraction of the largest => Ambiguous
  double approx_epsilon = 0.02;    ///< cv::approxPolyDP tolerance as a fraction of the contour perimeter
  double min_fill_ratio = 0.95;    ///< blob area / quadrangle area below this => not a quadrangle
  int decimation = 4;              ///< coarse search on an image this many times smaller; 1 = full size
  double min_contrast = 30.0;      ///< darkest to brightest (decimated) grey level below this => NoBlob
  int edge_window = 3;             ///< half width of the band across an edge used to locate it [px]

  bool operator==(const QuadDetectorConfig& o) const
  {
    return threshold_mode == o.threshold_mode && fixed_threshold == o.fixed_threshold && min_area == o.min_area &&
           subpixel_window == o.subpixel_window && ambiguity_ratio == o.ambiguity_ratio &&
           approx_epsilon == o.approx_epsilon && min_fill_ratio == o.min_fill_ratio && decimation == o.decimation &&
           min_contrast == o.min_contrast && edge_window == o.edge_window;
  }
  bool operator!=(const QuadDetectorConfig& o) const { return !(*this == o); }
};

/// A square whose grey level is this or more is over-exposed: the sensor clips it, so its
/// anti-aliased edge pixels read brighter than their share of the square, and the edges come
/// out up to half a pixel too far out (the area some 1 % too large at T: 1.7-2.0 mm short of it,
/// measured with a +1.5 EV step) [grey level].
constexpr double kOverExposedLevel = 254.5;

struct QuadDetection
{
  DetectionStatus status = DetectionStatus::EmptyImage;
  std::string reason;     ///< human readable explanation, empty when status == Ok
  QuadCorners corners{};  ///< ordered corners [px], full-image coordinates; meaningful only when Ok
  double threshold = 0.0; ///< grey level that separated object and background
  double object_level = 0.0;  ///< the square's grey level, its class median near the corners
  /// The square's grey level at the top of an 8-bit sensor (kOverExposedLevel): over-exposed.
  bool overExposed() const { return object_level >= kOverExposedLevel; }
  bool ok() const { return status == DetectionStatus::Ok; }
};

/// Orders four corners of a convex quadrangle as in the paper's Fig. 2, with image x right and
/// y down: 1 top-left, 2 top-right, 3 bottom-left, 4 bottom-right. Edges l12 and l34 are the
/// top and bottom edges (their intersection gives F4), l13 and l24 the left and right edges
/// (F5). "Top-left" is the corner whose direction from the centre is closest to -135 deg, so
/// the order is well defined for rolls within +-45 deg.
QuadCorners orderCorners(const QuadCorners& corners);

/// Finds the white square on a dark background: threshold, largest bright external contour,
/// convex quadrangle by polygon approximation, corners refined with cv::cornerSubPix, then each
/// edge located to a small fraction of a pixel from the grey-level mass across it and the
/// corners re-taken as the intersections of the fitted edge lines (cornerSubPix alone is biased
/// by ~0.1-0.2 px toward the inside on the outer corners of a blob).
class QuadDetector
{
public:
  explicit QuadDetector(const QuadDetectorConfig& config = QuadDetectorConfig());

  /// @param image CV_8UC1 (mono8) or CV_8UC3 (bgr8)
  QuadDetection detect(const cv::Mat& image) const;

  /// The same square found again near where it was: only a window around the previous corners,
  /// grown by `margin` times their extent on each side, is searched, at full resolution, with
  /// the grey level `threshold` of the previous detection (no coarse pass over the frame). Any
  /// doubt — the region reaching the window's edge, a second bright region in the window, no
  /// quadrangle — is a failure, after which a caller searches the whole frame (FeatureTracker).
  QuadDetection detectNear(const cv::Mat& image, const QuadCorners& previous, double threshold,
                           double margin = 0.25) const;

  const QuadDetectorConfig& config() const { return config_; }

  /// A lens that is no pinhole: the sub-pixel edge points are undistorted (Lens::undistort())
  /// before the edge lines are fitted, the lines intersected in the pinhole's pixels, and the
  /// corners mapped back into the image (Lens::distort()): a straight edge the lens bowed is
  /// fitted straight, and the corners stay the image's own. None (the default) for a pinhole.
  void setLens(std::optional<Lens> lens) { lens_ = std::move(lens); }
  const std::optional<Lens>& lens() const { return lens_; }

private:
  /// The full-resolution stage: the largest bright region in `roi` of `grey`, its quadrangle and
  /// sub-pixel corners. With touches_window, also says whether the region reaches roi's edge and
  /// refuses a second large region in it.
  QuadDetection detectInWindow(const cv::Mat& grey, const cv::Rect& roi, double threshold, bool* touches_window) const;

  QuadDetectorConfig config_;
  std::optional<Lens> lens_;
};

}  // namespace features
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_FEATURES_QUAD_DETECTOR_H
