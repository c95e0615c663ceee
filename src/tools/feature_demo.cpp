// feature_demo: the feature extractor over a generated image sequence, headless. The camera
// approaches the square from 37 cm to 24.7 cm (the paper's L1 -> T) while the square yaws and
// drifts across the view; every frame is rendered by the simulator's camera with noise, the
// features are extracted and compared with the exact projection. Ends in a summary.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "fuzzy_visual_servo/sim/camera_renderer.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
struct Frame
{
  Eigen::Vector3d centre;  ///< square centre in the camera optical frame [m]
  double yaw;              ///< about the upward vertical [rad]
};

/// Corners of the 4 cm square in the camera frame, Fig. 2 order, and its projected centre.
std::vector<Eigen::Vector3d> squareCorners(const Frame& frame)
{
  const Eigen::Matrix3d r(Eigen::AngleAxisd(-frame.yaw, Eigen::Vector3d::UnitY()));
  std::vector<Eigen::Vector3d> corners;
  for (const auto& c : { Eigen::Vector3d(-0.02, -0.02, 0), Eigen::Vector3d(0.02, -0.02, 0),
                         Eigen::Vector3d(0.02, 0.02, 0), Eigen::Vector3d(-0.02, 0.02, 0) })
    corners.push_back(frame.centre + r * c);
  return corners;
}

const char* const kUsage =
    "usage: feature_demo [FRAMES]\n"
    "Renders FRAMES images (a whole number, 2..100000; default 24) of the 4 cm square as the camera\n"
    "approaches it from 37 cm to 24.7 cm, extracts F1..F6 from each and compares the centre with the\n"
    "exact projection; ends in a summary.\n";

/// FRAMES from the command line; 0 after printing the usage for --help; -1 for anything else.
int parseFrames(int argc, char** argv)
{
  if (argc == 1)
    return 24;
  const std::string arg = argv[1];
  if (argc == 2 && (arg == "--help" || arg == "-h"))
  {
    std::fputs(kUsage, stdout);
    return 0;
  }
  char* end = nullptr;
  const long frames = argc == 2 && !arg.empty() && arg[0] != '-' ? std::strtol(arg.c_str(), &end, 10) : -1;
  if (end == nullptr || *end != '\0' || frames < 2 || frames > 100000)
  {
    std::fprintf(stderr, "feature_demo: expected FRAMES, a whole number from 2 to 100000, not '%s'\n%s",
                 argc == 2 ? arg.c_str() : "several arguments", kUsage);
    return -1;
  }
  return static_cast<int>(frames);
}
}  // namespace

int main(int argc, char** argv)
{
  const int frames = parseFrames(argc, argv);
  if (frames <= 0)
    return frames == 0 ? 0 : 2;
  const fvs::CameraIntrinsics k = fvs::CameraIntrinsics::fromSensor(7.5e-3, 6.4e-3, 4.8e-3, 640, 480);
  fvs::sim::CameraRenderer renderer(k, fvs::sim::RenderSettings(), 7);
  const fvs::features::FeatureExtractor extractor(fvs::features::QuadDetectorConfig(), k);

  std::printf("feature_demo: %d frames, 640x480 mono8, noise sigma %.1f grey levels\n", frames,
              renderer.settings().noise_sigma);
  std::printf("%5s %7s %7s | %8s %8s %9s %10s %8s %7s | %s\n", "frame", "Z[cm]", "yaw[deg]", "F1[px]", "F2[px]",
              "F3[px2]", "F4[px]", "F6[deg]", "err[px]", "status");
  int valid = 0;
  double max_error = 0.0, sum_error = 0.0;
  std::vector<double> area_times_z2;
  for (int i = 0; i < frames; ++i)
  {
    const double s = double(i) / (frames - 1);
    Frame frame;
    frame.centre = Eigen::Vector3d(0.03 * std::sin(2.0 * M_PI * s), -0.01 + 0.02 * s, 0.370 - 0.123 * s);
    frame.yaw = (-15.0 + 30.0 * s) * M_PI / 180.0;
    const auto corners = squareCorners(frame);
    const fvs::features::QuadFeatures f = extractor.extract(renderer.render(corners));
    Eigen::Vector2d truth;
    k.project(frame.centre, &truth);
    if (!f.valid)
    {
      std::printf("%5d %7.2f %7.2f | %s\n", i, 100 * frame.centre.z(), frame.yaw * 180 / M_PI, f.reason.c_str());
      continue;
    }
    ++valid;
    const double error = (f.centre - truth).norm();
    max_error = std::max(max_error, error);
    sum_error += error;
    area_times_z2.push_back(f.f3 * frame.centre.z() * frame.centre.z() * std::pow(std::cos(frame.yaw), -1.0));
    std::printf("%5d %7.2f %7.2f | %8.2f %8.2f %9.1f %10.1f %8.3f %7.3f | ok\n", i, 100 * frame.centre.z(),
                frame.yaw * 180 / M_PI, f.f1, f.f2, f.f3, f.f4, f.f6 * 180 / M_PI, error);
  }
  const auto [lo, hi] = std::minmax_element(area_times_z2.begin(), area_times_z2.end());
  std::printf("\nsummary: %d/%d frames valid; centre error mean %.3f px, max %.3f px; "
              "F3*Z^2/cos(yaw) spread %.2f %%\n",
              valid, frames, valid ? sum_error / valid : 0.0, max_error,
              area_times_z2.empty() ? 0.0 : 100.0 * (*hi - *lo) / *lo);
  return valid == frames ? 0 : 1;
}
