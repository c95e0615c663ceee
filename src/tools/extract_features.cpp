// extract_features IMAGE... : prints the features of Eq. (1) of each image as YAML.
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "fuzzy_visual_servo/features/feature_extractor.h"

namespace
{
const char* const kUsage =
    "usage: extract_features [--fixed-threshold N] [--fx PX] [--fy PX] [--cx PX] [--cy PX] IMAGE...\n"
    "Prints, for each image, YAML with file, valid, reason, corners and F1..F6 (Eq. 1 of Suh & Kim 2000).\n"
    "Intrinsics default to the package's camera: fx = fy = 750 px, principal point at the image centre.\n"
    "Exit status 1 if any file could not be read, 2 on a usage error.\n";

struct Options
{
  fuzzy_visual_servo::features::QuadDetectorConfig detector;
  double fx = 750.0, fy = 750.0, cx = -1.0, cy = -1.0;
  std::vector<std::string> files;
};

bool parse(int argc, char** argv, Options* o)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    const auto value = [&](double* out) {
      if (i + 1 >= argc)
        return false;
      char* end = nullptr;
      *out = std::strtod(argv[++i], &end);
      return end && *end == '\0';
    };
    double v = 0.0;
    if (a == "-h" || a == "--help")
    {
      std::cout << kUsage;
      std::exit(0);
    }
    else if (a == "--fixed-threshold")
    {
      if (!value(&v))
        return false;
      o->detector.threshold_mode = fuzzy_visual_servo::features::ThresholdMode::Fixed;
      o->detector.fixed_threshold = int(v);
    }
    else if (a == "--fx" || a == "--fy" || a == "--cx" || a == "--cy")
    {
      double* target = a == "--fx" ? &o->fx : a == "--fy" ? &o->fy : a == "--cx" ? &o->cx : &o->cy;
      if (!value(target))
        return false;
    }
    else if (a.rfind("--", 0) == 0)
    {
      std::cerr << "extract_features: unknown option " << a << "\n";
      return false;
    }
    else
      o->files.push_back(a);
  }
  return !o->files.empty();
}
}  // namespace

int main(int argc, char** argv)
{
  namespace fvs = fuzzy_visual_servo;
  Options options;
  if (!parse(argc, argv, &options))
  {
    std::cerr << kUsage;
    return 2;
  }
  // Our own message names an unreadable file; OpenCV's warning would only repeat it.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  int status = 0;
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << YAML::BeginSeq;
  for (const auto& file : options.files)
  {
    const cv::Mat image = cv::imread(file, cv::IMREAD_GRAYSCALE);
    if (image.empty())
    {
      std::cerr << "extract_features: cannot read image '" << file << "'\n";
      status = 1;
      continue;
    }
    fvs::CameraIntrinsics k;
    k.fx = options.fx;
    k.fy = options.fy;
    k.cx = options.cx >= 0.0 ? options.cx : 0.5 * (image.cols - 1);
    k.cy = options.cy >= 0.0 ? options.cy : 0.5 * (image.rows - 1);
    k.width = image.cols;
    k.height = image.rows;
    const fvs::features::QuadFeatures f = fvs::features::FeatureExtractor(options.detector, k).extract(image);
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
  out << YAML::EndSeq;
  std::cout << out.c_str() << std::endl;
  return status;
}
