#include "fuzzy_visual_servo/features/quad_detector.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

namespace fuzzy_visual_servo
{
namespace features
{
namespace
{
QuadDetection failure(DetectionStatus status, const std::string& reason, double threshold = 0.0)
{
  QuadDetection d;
  d.status = status;
  d.reason = std::string(detectionStatusName(status)) + ": " + reason;
  d.threshold = threshold;
  return d;
}

double thresholdOf(const cv::Mat& grey, const QuadDetectorConfig& config)
{
  if (config.threshold_mode == ThresholdMode::Fixed)
    return config.fixed_threshold;
  cv::Mat unused;
  return cv::threshold(grey, unused, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
}

struct Blob
{
  std::vector<cv::Point> contour;
  double area;    ///< area enclosed by the contour through boundary pixel centres [px^2]
  double pixels;  ///< pixel count by Pick's theorem; unlike `area`, non-zero for one-pixel blobs
};

/// Bright external contours of `grey` above `threshold`, largest first.
std::vector<Blob> brightBlobs(const cv::Mat& grey, double threshold)
{
  cv::Mat binary;
  cv::threshold(grey, binary, threshold, 255, cv::THRESH_BINARY);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(binary, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  std::vector<Blob> blobs;
  blobs.reserve(contours.size());
  for (auto& c : contours)
  {
    const double area = cv::contourArea(c);
    const double pixels = area + 0.5 * cv::arcLength(c, true) + 1.0;
    blobs.push_back(Blob{ std::move(c), area, pixels });
  }
  std::sort(blobs.begin(), blobs.end(), [](const Blob& a, const Blob& b) { return a.pixels > b.pixels; });
  return blobs;
}

/// Median grey levels of the pixels at or below and above `threshold`: the background and
/// object levels, robust to noise and to the mixed pixels along the outline.
std::pair<double, double> classLevels(const cv::Mat& grey, double threshold)
{
  int histogram[256] = { 0 };
  for (int y = 0; y < grey.rows; ++y)
  {
    const uchar* row = grey.ptr<uchar>(y);
    for (int x = 0; x < grey.cols; ++x)
      ++histogram[row[x]];
  }
  const int split = std::clamp(int(threshold), 0, 254);
  const auto median = [&](int lo, int hi) {
    long total = 0;
    for (int g = lo; g <= hi; ++g)
      total += histogram[g];
    long seen = 0;
    for (int g = lo; g <= hi; ++g)
      if ((seen += histogram[g]) * 2 >= total)
        return double(g);
    return double(hi);
  };
  return { median(0, split), median(split + 1, 255) };
}

/// Sub-pixel points on the edge from `p` to `q`: in each pixel row (column, for a mostly
/// horizontal edge) crossing its middle part, the edge lies where the object's share of the
/// band's grey-level mass ends. For an exact-coverage image of a straight edge this is exact.
std::vector<cv::Point2f> edgePoints(const cv::Mat& grey, const Eigen::Vector2d& p, const Eigen::Vector2d& q,
                                    const Eigen::Vector2d& inside, double background, double object, int half)
{
  std::vector<cv::Point2f> points;
  const bool along_rows = std::abs(q.x() - p.x()) < std::abs(q.y() - p.y());
  // (a, b): coordinate along the scan line and across scan lines.
  const int a_axis = along_rows ? 0 : 1, b_axis = 1 - a_axis;
  const double slope = (q[a_axis] - p[a_axis]) / (q[b_axis] - p[b_axis]);
  const int margin = half + 2;  // keep the band clear of the neighbouring edges
  const int b_first = int(std::ceil(std::min(p[b_axis], q[b_axis]) + margin));
  const int b_last = int(std::floor(std::max(p[b_axis], q[b_axis]) - margin));
  const int a_size = along_rows ? grey.cols : grey.rows;
  const double scale = 1.0 / (object - background);
  for (int b = b_first; b <= b_last; ++b)
  {
    const double a_estimate = p[a_axis] + (b - p[b_axis]) * slope;
    const int a0 = int(std::lround(a_estimate)) - half, a1 = int(std::lround(a_estimate)) + half;
    if (a0 < 0 || a1 >= a_size || b < 0 || b >= (along_rows ? grey.rows : grey.cols))
      continue;
    double mass = 0.0;  // unclamped, so that zero-mean noise stays zero-mean
    for (int a = a0; a <= a1; ++a)
      mass += (along_rows ? grey.at<uchar>(b, a) : grey.at<uchar>(a, b)) - background;
    mass *= scale;
    const double edge = inside[a_axis] < a_estimate ? a0 - 0.5 + mass : a1 + 0.5 - mass;
    points.push_back(along_rows ? cv::Point2f(float(edge), float(b)) : cv::Point2f(float(b), float(edge)));
  }
  return points;
}

/// Replaces cyclically ordered corners by the intersections of lines fitted to their edges;
/// leaves them untouched when an edge is too short to fit.
/// Returns the object's grey level (its class median near the corners).
double refineCornersFromEdges(const cv::Mat& grey, double threshold, int half, const std::optional<Lens>& lens,
                              std::array<Eigen::Vector2d, 4>& c)
{
  const cv::Rect bounds(0, 0, grey.cols, grey.rows);
  cv::Rect box;
  for (const auto& p : c)
    box |= cv::Rect(int(p.x()) - 2 * half, int(p.y()) - 2 * half, 4 * half + 1, 4 * half + 1);
  const auto [background, object] = classLevels(grey(box & bounds), threshold);
  if (object - background < 1.0)
    return object;
  const Eigen::Vector2d inside = 0.25 * (c[0] + c[1] + c[2] + c[3]);
  std::array<Eigen::Vector3d, 4> lines;
  for (std::size_t i = 0; i < 4; ++i)
  {
    auto points = edgePoints(grey, c[i], c[(i + 1) % 4], inside, background, object, half);
    if (points.size() < 3)
      return object;
    if (lens)
    {
      // The edge is straight in the pinhole's pixels: fitted there. Consecutive points are
      // averaged in groups first (at most kLensEdgeGroups per edge): over a group's few pixels
      // the bow is far below the points' noise, and the fit of the groups' centroids weighs the
      // edge as the fit of all points does, at a fraction of the undistortions.
      constexpr std::size_t kLensEdgeGroups = 8;
      const std::size_t group = (points.size() + kLensEdgeGroups - 1) / kLensEdgeGroups;
      std::vector<Eigen::Vector2d> centroids;
      for (std::size_t first = 0; first < points.size(); first += group)
      {
        const std::size_t last = std::min(points.size(), first + group);
        Eigen::Vector2d sum = Eigen::Vector2d::Zero();
        for (std::size_t k = first; k < last; ++k)
          sum += Eigen::Vector2d(points[k].x, points[k].y);
        centroids.push_back(sum / static_cast<double>(last - first));
      }
      const std::vector<Eigen::Vector2d> rectified = lens->undistort(centroids);
      points.clear();  // 3 or more points make 3 or more groups
      for (const Eigen::Vector2d& p : rectified)
        points.emplace_back(float(p.x()), float(p.y()));
    }
    cv::Vec4f l;
    cv::fitLine(points, l, cv::DIST_L2, 0, 1e-6, 1e-6);
    const Eigen::Vector3d a(l[2], l[3], 1.0), b(l[2] + l[0], l[3] + l[1], 1.0);
    lines[i] = a.cross(b);
  }
  std::array<Eigen::Vector2d, 4> refined;
  for (std::size_t i = 0; i < 4; ++i)
  {
    const Eigen::Vector3d x = lines[(i + 3) % 4].cross(lines[i]);
    if (std::abs(x.z()) < 1e-12)
      return object;
    refined[i] = lens ? lens->distort(x.hnormalized()) : Eigen::Vector2d(x.hnormalized());
    if ((refined[i] - c[i]).norm() > 2.0)  // a fit that moved a corner this far is not to be trusted
      return object;
  }
  c = refined;
  return object;
}

double angularDistance(double a, double b)
{
  return std::abs(std::remainder(a - b, 2.0 * M_PI));
}
}  // namespace

const char* detectionStatusName(DetectionStatus status)
{
  switch (status)
  {
    case DetectionStatus::Ok:
      return "ok";
    case DetectionStatus::EmptyImage:
      return "empty_image";
    case DetectionStatus::NoBlob:
      return "no_blob";
    case DetectionStatus::CutByBorder:
      return "cut_by_border";
    case DetectionStatus::NotQuadrilateral:
      return "not_quadrilateral";
    case DetectionStatus::Ambiguous:
      return "ambiguous";
  }
  return "unknown";
}

QuadCorners orderCorners(const QuadCorners& corners)
{
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& c : corners)
    centre += 0.25 * c;
  std::array<std::pair<double, Eigen::Vector2d>, 4> by_angle;
  for (std::size_t i = 0; i < 4; ++i)
  {
    const Eigen::Vector2d d = corners[i] - centre;
    by_angle[i] = { std::atan2(d.y(), d.x()), corners[i] };
  }
  // Ascending angle with y down is clockwise on screen: TL, TR, BR, BL from the right start.
  std::sort(by_angle.begin(), by_angle.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::size_t top_left = 0;
  for (std::size_t i = 1; i < 4; ++i)
    if (angularDistance(by_angle[i].first, -0.75 * M_PI) < angularDistance(by_angle[top_left].first, -0.75 * M_PI))
      top_left = i;
  const auto at = [&](std::size_t k) { return by_angle[(top_left + k) % 4].second; };
  return QuadCorners{ at(0), at(1), at(3), at(2) };
}

QuadDetector::QuadDetector(const QuadDetectorConfig& config) : config_(config)
{
  config_.decimation = std::max(1, config_.decimation);
  config_.subpixel_window = std::max(1, config_.subpixel_window);
}

QuadDetection QuadDetector::detect(const cv::Mat& image) const
{
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    return failure(DetectionStatus::EmptyImage, "expected a non-empty mono8 or bgr8 image");
  // A square inside the border needs at least 3 x 3 pixels, and min_area of them.
  if (image.cols < 3 || image.rows < 3 || double(image.cols) * image.rows < config_.min_area)
    return failure(DetectionStatus::NoBlob, "image of " + std::to_string(image.cols) + " x " +
                                                std::to_string(image.rows) + " px cannot hold a square of " +
                                                std::to_string(config_.min_area) + " px^2 inside its border");
  cv::Mat grey = image;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);

  // Coarse pass on a decimated copy: finds and vets the candidates at a fraction of the cost,
  // then only a window around the winner is examined at full resolution. An image too small to
  // decimate is searched at full size.
  const int dec = grey.cols >= 4 * config_.decimation && grey.rows >= 4 * config_.decimation ? config_.decimation : 1;
  cv::Mat coarse = grey;
  if (dec > 1)
    cv::resize(grey, coarse, cv::Size(), 1.0 / dec, 1.0 / dec, cv::INTER_NEAREST);  // 15x cheaper than INTER_AREA
  double darkest = 0.0, brightest = 0.0;
  cv::minMaxLoc(coarse, &darkest, &brightest);
  if (brightest - darkest < config_.min_contrast)
    return failure(DetectionStatus::NoBlob, "no contrast (grey levels " + std::to_string(int(darkest)) + " to " +
                                                std::to_string(int(brightest)) + ")");
  const double threshold = thresholdOf(coarse, config_);
  const double scale2 = double(dec) * dec;
  std::vector<Blob> blobs = brightBlobs(coarse, threshold);
  // Decimation coarsens a blob's outline, so the coarse pass only screens; min_area is enforced
  // on the full-resolution contour below.
  if (blobs.empty() || blobs.front().pixels * scale2 < 0.5 * config_.min_area)
    return failure(DetectionStatus::NoBlob, "no bright region of at least " + std::to_string(config_.min_area) +
                                                 " px^2 above grey level " + std::to_string(threshold),
                   threshold);
  if (blobs.size() > 1 && blobs[1].pixels >= config_.ambiguity_ratio * blobs[0].pixels)
    return failure(DetectionStatus::Ambiguous,
                   "second bright region has " + std::to_string(blobs[1].pixels / blobs[0].pixels) +
                       " of the largest one's area",
                   threshold);

  const int margin = dec + config_.subpixel_window + 2;
  cv::Rect roi = cv::boundingRect(blobs.front().contour);
  roi = cv::Rect(roi.x * dec - margin, roi.y * dec - margin, roi.width * dec + 2 * margin,
                 roi.height * dec + 2 * margin) &
        cv::Rect(0, 0, grey.cols, grey.rows);
  return detectInWindow(grey, roi, threshold, nullptr);
}

QuadDetection QuadDetector::detectNear(const cv::Mat& image, const QuadCorners& previous, double threshold,
                                       double margin) const
{
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3) || image.cols < 3 ||
      image.rows < 3 || !std::isfinite(threshold))
    return failure(DetectionStatus::EmptyImage, "no image to track the square in");
  cv::Mat grey = image;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  double x0 = previous[0].x(), x1 = x0, y0 = previous[0].y(), y1 = y0;
  for (const Eigen::Vector2d& c : previous)
  {
    if (!c.allFinite())
      return failure(DetectionStatus::EmptyImage, "no previous corners to track from");
    x0 = std::min(x0, c.x()), x1 = std::max(x1, c.x()), y0 = std::min(y0, c.y()), y1 = std::max(y1, c.y());
  }
  const double grow = margin * std::max(x1 - x0, y1 - y0) + config_.subpixel_window + 2;
  const cv::Rect window = cv::Rect(cv::Point(int(std::floor(x0 - grow)), int(std::floor(y0 - grow))),
                                   cv::Point(int(std::ceil(x1 + grow)) + 1, int(std::ceil(y1 + grow)) + 1)) &
                          cv::Rect(0, 0, grey.cols, grey.rows);
  if (window.width < 3 || window.height < 3)
    return failure(DetectionStatus::NoBlob, "the tracked window left the image");
  bool touches_window = false;
  QuadDetection d = detectInWindow(grey, window, threshold, &touches_window);
  if (d.ok() && touches_window)
    return failure(DetectionStatus::CutByBorder, "the bright region reaches the tracked window's edge", threshold);
  return d;
}

QuadDetection QuadDetector::detectInWindow(const cv::Mat& grey, const cv::Rect& roi, double threshold,
                                           bool* touches_window) const
{
  std::vector<Blob> fine = brightBlobs(grey(roi), threshold);
  if (fine.empty() || fine.front().pixels < config_.min_area)
    return failure(DetectionStatus::NoBlob, "bright region smaller than " + std::to_string(config_.min_area) + " px^2",
                   threshold);
  if (touches_window && fine.size() > 1 && fine[1].pixels >= config_.ambiguity_ratio * fine[0].pixels)
    return failure(DetectionStatus::Ambiguous,
                   "second bright region has " + std::to_string(fine[1].pixels / fine[0].pixels) +
                       " of the largest one's area",
                   threshold);
  // Another region cut by the window may be larger outside it: only the whole image can tell.
  for (std::size_t i = 1; touches_window && i < fine.size(); ++i)
  {
    const cv::Rect r = cv::boundingRect(fine[i].contour);
    if (r.x <= 0 || r.y <= 0 || r.br().x >= roi.width || r.br().y >= roi.height)
      return failure(DetectionStatus::Ambiguous, "another bright region reaches the tracked window's edge", threshold);
  }
  std::vector<cv::Point> contour = std::move(fine.front().contour);
  for (auto& p : contour)
  {
    if (touches_window && (p.x <= 0 || p.y <= 0 || p.x >= roi.width - 1 || p.y >= roi.height - 1))
      *touches_window = true;
    p += roi.tl();
    if (p.x <= 0 || p.y <= 0 || p.x >= grey.cols - 1 || p.y >= grey.rows - 1)
      return failure(DetectionStatus::CutByBorder, "the bright region reaches the image border", threshold);
  }

  std::vector<cv::Point> polygon;
  cv::approxPolyDP(contour, polygon, config_.approx_epsilon * cv::arcLength(contour, true), true);
  if (polygon.size() != 4 || !cv::isContourConvex(polygon))
    return failure(DetectionStatus::NotQuadrilateral,
                   "outline approximates to " + std::to_string(polygon.size()) + " vertices" +
                       (polygon.size() == 4 ? " (not convex)" : ""),
                   threshold);
  const double fill = fine.front().area / cv::contourArea(polygon);
  if (fill < config_.min_fill_ratio || fill > 1.0 / config_.min_fill_ratio)
    return failure(DetectionStatus::NotQuadrilateral,
                   "region fills " + std::to_string(fill) + " of its quadrangle (curved outline)", threshold);

  std::vector<cv::Point2f> refined(polygon.begin(), polygon.end());
  double shortest_edge = 1e300;
  for (std::size_t i = 0; i < 4; ++i)
    shortest_edge = std::min(shortest_edge, cv::norm(refined[i] - refined[(i + 1) % 4]));
  // The window must see only the two edges of its own corner. A coarse stop (0.01 px, 10
  // iterations) is enough: the edge-line fit below makes the final sub-pixel step.
  const int window = std::max(1, std::min(config_.subpixel_window, int(shortest_edge / 4.0)));
  cv::cornerSubPix(grey, refined, cv::Size(window, window), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 10, 0.01));

  QuadCorners corners;
  for (std::size_t i = 0; i < 4; ++i)
    corners[i] = Eigen::Vector2d(refined[i].x, refined[i].y);
  const double object_level = refineCornersFromEdges(grey, threshold, std::max(1, config_.edge_window), lens_, corners);
  QuadDetection detection;
  detection.status = DetectionStatus::Ok;
  detection.object_level = object_level;
  detection.corners = orderCorners(corners);
  detection.threshold = threshold;
  return detection;
}

}  // namespace features
}  // namespace fuzzy_visual_servo
