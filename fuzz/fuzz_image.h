// The image input of fuzz_quad_detector (layout in its header comment): decoded by the target,
// encoded by make_seeds for the seed corpus.
#ifndef FUZZY_VISUAL_SERVO_FUZZ_FUZZ_IMAGE_H
#define FUZZY_VISUAL_SERVO_FUZZ_FUZZ_IMAGE_H

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "fuzz_support.h"
#include "fuzzy_visual_servo/common/camera_intrinsics.h"
#include "fuzzy_visual_servo/features/quad_detector.h"

namespace fvs_fuzz
{
/// More pixels than this are skipped: the detector's cost grows with the image (the camera's
/// 640 x 480 takes ~30 ms under the sanitizers, 64 x 48 ~1 ms), and larger images reach no code
/// that these do not. 100000 x 1 fits.
constexpr std::uint64_t kMaxPixels = 1u << 17;

/// Pixel type by flags bits 0-2: mono8 and bgr8 (what the nodelet passes on) twice as often.
constexpr int kPixelTypes[8] = { CV_8UC1, CV_8UC3, CV_8UC1, CV_8UC3, CV_16UC1, CV_8UC4, CV_32FC1, CV_8UC2 };

enum ImageFlags : std::uint8_t
{
  kPadded = 1 << 3,
  kDrawn = 1 << 4,
  kFixedThreshold = 1 << 5,
  kIntrinsics = 1 << 6,
  kOverlay = 1 << 7
};

constexpr int kMaxPolygons = 8;
constexpr int kSubpixelBits = 4;  ///< vertices in 1/16 px

struct ImageCase
{
  cv::Mat image;
  fuzzy_visual_servo::features::QuadDetectorConfig config;
  fuzzy_visual_servo::CameraIntrinsics intrinsics;
  bool overlay = false;
};

inline void drawPolygons(ByteReader& in, cv::Mat& full, cv::Mat& image)
{
  const int background = in.byte();
  const double sigma = in.byte() % 32;
  const std::uint32_t seed = in.uint(2);
  full.setTo(cv::Scalar::all(background));
  for (int p = 0; p < kMaxPolygons && in.remaining() >= 2; ++p)
  {
    const int grey = in.byte();
    const std::uint8_t shape = in.byte();
    const int n = 3 + (shape & 7) % 6;
    std::vector<cv::Point> vertices;
    for (int i = 0; i < n; ++i)
    {
      const int x = std::int16_t(in.uint(2)), y = std::int16_t(in.uint(2));
      vertices.emplace_back(x, y);
    }
    const std::vector<std::vector<cv::Point>> polygons = { vertices };
    cv::fillPoly(image, polygons, cv::Scalar::all(grey), (shape & 0x80) ? cv::LINE_AA : cv::LINE_8, kSubpixelBits);
  }
  if (sigma > 0.0 && !full.empty())
  {
    cv::RNG rng(seed);
    cv::Mat noise(full.size(), CV_MAKETYPE(CV_32F, full.channels()));
    rng.fill(noise, cv::RNG::NORMAL, 0.0, sigma);
    cv::Mat sum;
    full.convertTo(sum, noise.type());
    sum += noise;
    sum.convertTo(full, full.type());  // saturating
  }
}

inline void fillRaw(ByteReader& in, cv::Mat& full)
{
  const std::size_t row_bytes = full.cols * full.elemSize();
  for (int y = 0; y < full.rows; ++y)
  {
    std::uint8_t* row = full.ptr<std::uint8_t>(y);
    const std::size_t n = std::min(row_bytes, in.remaining());
    if (n > 0)
      std::memcpy(row, in.rest(), n);
    if (n < row_bytes)
      std::memset(row + n, 0, row_bytes - n);
    in.skip(n);
  }
}

/// False for an input whose image would be too large.
inline bool decodeImageCase(ByteReader& in, ImageCase* c)
{
  using fuzzy_visual_servo::features::ThresholdMode;
  const std::uint8_t flags = in.byte();
  const std::uint32_t width = in.uint(3), height = in.uint(3);
  // The matrix holds up to 16 columns of padding, which count too (a 0 x 10^7 image is not free).
  if ((std::uint64_t(width) + 16) * height > kMaxPixels)
    return false;
  c->config.threshold_mode = (flags & kFixedThreshold) ? ThresholdMode::Fixed : ThresholdMode::Otsu;
  c->config.fixed_threshold = in.byte();
  c->config.decimation = 1 + in.byte() % 8;
  c->config.subpixel_window = 1 + in.byte() % 8;
  c->config.edge_window = in.byte() % 8;
  c->config.min_area = 4.0 * in.byte();
  c->intrinsics.cx = 0.5 * (double(width) - 1.0);
  c->intrinsics.cy = 0.5 * (double(height) - 1.0);
  if (flags & kIntrinsics)
  {
    c->intrinsics.fx = in.real();
    c->intrinsics.fy = in.real();
    c->intrinsics.cx = in.real();
    c->intrinsics.cy = in.real();
  }
  c->overlay = flags & kOverlay;

  const int type = kPixelTypes[flags & 7];
  const int pad = (flags & kPadded) ? 1 + in.byte() % 16 : 0;
  cv::Mat full(int(height), int(width) + pad, type);
  c->image = full(cv::Rect(pad / 2, 0, int(width), int(height)));
  if (flags & kDrawn)
    drawPolygons(in, full, c->image);
  else
    fillRaw(in, full);
  return true;
}

/// The first bytes of an input, for seeds.
inline std::string encodeHeader(std::uint8_t flags, std::uint32_t width, std::uint32_t height, int fixed_threshold = 128,
                                int decimation = 4, int subpixel_window = 4, int edge_window = 3, int min_area = 100)
{
  std::string s(1, char(flags));
  for (std::uint32_t v : { width, height })
    for (int i = 0; i < 3; ++i)
      s += char((v >> (8 * i)) & 0xff);
  s += char(fixed_threshold);
  s += char(decimation - 1);
  s += char(subpixel_window - 1);
  s += char(edge_window);
  s += char(min_area / 4);
  return s;
}

inline void appendInt16(std::string* s, int v)
{
  const std::uint16_t u = std::uint16_t(std::int16_t(v));
  *s += char(u & 0xff);
  *s += char(u >> 8);
}

}  // namespace fvs_fuzz

#endif  // FUZZY_VISUAL_SERVO_FUZZ_FUZZ_IMAGE_H
