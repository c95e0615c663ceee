// extract_features IMAGE... : prints the features of Eq. (1) of each image as YAML.
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "fuzzy_visual_servo/features/feature_extractor.h"
#include "tool_support.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
const char* const kUsage =
    "usage: extract_features [--fixed-threshold N] [--fx PX] [--fy PX] [--cx PX] [--cy PX] IMAGE...\n"
    "Prints, for each image, YAML with file, valid, reason, corners and F1..F6 (Eq. 1 of Suh & Kim 2000).\n"
    "Intrinsics default to the package's camera: fx = fy = 750 px, principal point at the image centre;\n"
    "fx, fy in (0, 1e6] px, cx, cy in [-1e6, 1e6] px, the fixed threshold a grey level 0..255.\n"
    "Exit status 1 if any file could not be read, 2 on a usage error.\n";

void printFeatures(YAML::Emitter& out, const std::string& file, const fvs::features::QuadFeatures& f)
{
  out << YAML::BeginMap << YAML::Key << "file" << YAML::Value << file << YAML::Key << "valid" << YAML::Value
      << f.valid << YAML::Key << "reason" << YAML::Value << YAML::DoubleQuoted << f.reason;
  out << YAML::Key << "corners" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  if (f.valid)
    for (const auto& c : f.corners)
      out << YAML::Flow << YAML::BeginSeq << c.x() << c.y() << YAML::EndSeq;
  out << YAML::EndSeq;
  const double values[6] = { f.f1, f.f2, f.f3, f.f4, f.f5, f.f6 };
  for (int i = 0; i < 6; ++i)
  {
    out << YAML::Key << "F" + std::to_string(i + 1) << YAML::Value;
    if (f.valid)
      out << values[i];
    else
      out << YAML::Null;
  }
  out << YAML::EndMap;
}
}  // namespace

int main(int argc, char** argv)
{
  return fvs::tools::runTool("extract_features", kUsage, [&] {
    const fvs::tools::Options o(argc, argv, { "--fixed-threshold", "--fx", "--fy", "--cx", "--cy" }, { "--help", "-h" });
    if (o.has("--help") || o.has("-h"))
    {
      std::cout << kUsage;
      return 0;
    }
    if (o.positional().empty())
      throw fvs::tools::UsageError("no IMAGE given");
    fvs::features::QuadDetectorConfig detector;
    if (o.has("--fixed-threshold"))
    {
      detector.threshold_mode = fvs::features::ThresholdMode::Fixed;
      detector.fixed_threshold = int(o.count("--fixed-threshold", 0));
      if (detector.fixed_threshold > 255)
        throw fvs::tools::UsageError("--fixed-threshold: a grey level is 0..255, not " +
                                     std::to_string(detector.fixed_threshold));
    }
    const double fx = o.number("--fx", 750.0, 1e-9, 1e6), fy = o.number("--fy", 750.0, 1e-9, 1e6);
    // Our own message names an unreadable file; OpenCV's warning would only repeat it.
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
    int status = 0;
    YAML::Emitter out;
    out.SetDoublePrecision(10);
    out << YAML::BeginSeq;
    for (const std::string& file : o.positional())
    {
      const cv::Mat image = cv::imread(file, cv::IMREAD_GRAYSCALE);
      if (image.empty())
      {
        std::cerr << "extract_features: cannot read image '" << file << "'\n";
        status = 1;
        continue;
      }
      fvs::CameraIntrinsics k;
      k.fx = fx;
      k.fy = fy;
      k.cx = o.number("--cx", 0.5 * (image.cols - 1), -1e6, 1e6);
      k.cy = o.number("--cy", 0.5 * (image.rows - 1), -1e6, 1e6);
      k.width = image.cols;
      k.height = image.rows;
      printFeatures(out, file, fvs::features::FeatureExtractor(detector, k).extract(image));
    }
    out << YAML::EndSeq;
    std::cout << out.c_str() << std::endl;
    return status;
  });
}
