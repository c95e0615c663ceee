// Writes the generated part of the seed corpus of `make fuzz` (the shipped files are copied by
// the Makefile): images in the input layout of fuzz_quad_detector (fuzz_image.h), and small
// bags of the recording's topics, as `retrain` reads them, made from a trajectory library file.
//
//     make_seeds --images DIR --bags DIR --trajectories config/rules/trajectories.yaml
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <rosbag/bag.h>

#include "fuzz_image.h"
#include "fuzzy_visual_servo/FeatureTrajectorySample.h"
#include "fuzzy_visual_servo/ServoState.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/ros/message_conversions.h"

namespace fvs = fuzzy_visual_servo;

namespace
{
void writeFile(const std::string& path, const std::string& bytes)
{
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  if (!out.flush())
    throw std::runtime_error(path + ": cannot write");
}

// --- images ------------------------------------------------------------------------------
struct Quad
{
  int grey;
  std::vector<std::pair<double, double>> vertices;  // [px]
  bool anti_aliased = true;
};

/// Header, then what the flags add before the pixels: intrinsics (fx, fy, cx, cy), padding.
std::string preamble(std::uint8_t flags, int width, int height, int pad)
{
  std::string s = fvs_fuzz::encodeHeader(flags, width, height);
  if (flags & fvs_fuzz::kIntrinsics)
    for (float v : { 700.0f, 760.0f, 0.5f * width, 0.4f * height })
    {
      char bytes[sizeof v];
      std::memcpy(bytes, &v, sizeof v);
      s.append(bytes, sizeof v);
    }
  if (flags & fvs_fuzz::kPadded)
    s += char(pad - 1);
  return s;
}

/// A drawn image: background, noise, polygons.
std::string drawn(std::uint8_t flags, int width, int height, int background, int sigma, const std::vector<Quad>& quads)
{
  std::string s = preamble(flags | fvs_fuzz::kDrawn, width, height, 3);
  s += char(background);
  s += char(sigma);
  s += char(7);
  s += char(0);
  for (const Quad& q : quads)
  {
    s += char(q.grey);
    s += char((int(q.vertices.size()) - 3) | (q.anti_aliased ? 0x80 : 0));
    for (const auto& [x, y] : q.vertices)
    {
      fvs_fuzz::appendInt16(&s, int(std::lround(x * (1 << fvs_fuzz::kSubpixelBits))));
      fvs_fuzz::appendInt16(&s, int(std::lround(y * (1 << fvs_fuzz::kSubpixelBits))));
    }
  }
  return s;
}

/// A raw image: a bright axis-aligned square on a dark background, channels bytes per pixel;
/// with kPadded, `pad` columns of the matrix the image is an ROI of (pad / 2 of them before it).
std::string raw(std::uint8_t flags, int width, int height, int channels, int x0, int y0, int side, int pad = 4)
{
  std::string s = preamble(flags, width, height, pad);
  const int before = (flags & fvs_fuzz::kPadded) ? pad / 2 : 0, columns = width + ((flags & fvs_fuzz::kPadded) ? pad : 0);
  for (int y = 0; y < height; ++y)
    for (int col = 0; col < columns; ++col)
    {
      const int x = col - before;
      for (int k = 0; k < channels; ++k)
        s += char(x >= x0 && x < x0 + side && y >= y0 && y < y0 + side ? 230 : 25);
    }
  return s;
}

Quad square(double cx, double cy, double half, double roll, double squeeze = 1.0, int grey = 235)
{
  Quad q{ grey, {}, true };
  for (int i = 0; i < 4; ++i)
  {
    const double a = roll + M_PI / 4.0 + i * M_PI / 2.0;
    const double sx = half * std::sqrt(2.0) * std::cos(a), sy = half * std::sqrt(2.0) * std::sin(a);
    q.vertices.emplace_back(cx + sx * (sy < 0 ? squeeze : 1.0), cy + sy);  // top edge shorter: pitch
  }
  return q;
}

void writeImageSeeds(const std::string& dir)
{
  using namespace fvs_fuzz;
  const std::uint8_t mono = 0, bgr = 1;
  const std::vector<std::pair<std::string, std::string>> seeds = {
    { "raw_mono8_64x48", raw(mono, 64, 48, 1, 22, 14, 20) },
    { "raw_bgr8_48x40", raw(bgr, 48, 40, 3, 12, 10, 18) },
    { "raw_mono8_padded_32x32", raw(mono | kPadded, 32, 32, 1, 8, 8, 14, 6) },
    { "raw_mono8_1x1", encodeHeader(mono, 1, 1) + std::string(1, char(255)) },
    { "raw_mono8_3x5", encodeHeader(mono, 3, 5) + std::string(15, char(200)) },
    { "raw_mono8_0x0", encodeHeader(mono, 0, 0) },
    { "raw_mono8_100000x1", encodeHeader(mono, 100000, 1) },
    { "raw_16u_8x8", encodeHeader(4, 8, 8) + std::string(128, char(9)) },
    { "drawn_mono8_320x240_target", drawn(mono, 320, 240, 20, 2, { square(159.5, 119.5, 30.5, 0.02) }) },
    { "drawn_mono8_160x120_tilted", drawn(mono, 160, 120, 30, 3, { square(70.2, 66.7, 22.3, -0.3, 0.8) }) },
    { "drawn_bgr8_320x240_overlay", drawn(bgr | kOverlay, 320, 240, 15, 1, { square(150.0, 110.0, 35.0, 0.4, 0.9) }) },
    { "drawn_mono8_fixed_threshold", drawn(mono | kFixedThreshold, 120, 90, 40, 0, { square(60.0, 45.0, 20.0, 0.1) }) },
    { "drawn_mono8_two_squares", drawn(mono, 200, 100, 10, 2, { square(50, 50, 20, 0.0), square(150, 50, 18, 0.2) }) },
    { "drawn_mono8_cut_by_border", drawn(mono, 100, 100, 10, 1, { square(95, 50, 20, 0.0) }) },
    { "drawn_mono8_triangle", drawn(mono, 100, 100, 10, 1, { Quad{ 240, { { 20, 80 }, { 80, 80 }, { 50, 20 } }, true } }) },
    { "drawn_mono8_intrinsics", drawn(mono | kIntrinsics, 100, 80, 10, 1, { square(50, 40, 15, 0.1) }) },
    { "drawn_16u_padded", drawn(4 | kPadded, 90, 70, 10, 4, { square(45, 35, 15, 0.0, 1.0, 250) }) },
  };
  for (const auto& [name, bytes] : seeds)
    writeFile(dir + "/" + name, bytes);
}

// --- bags --------------------------------------------------------------------------------
struct BagSeed
{
  std::string name;
  rosbag::compression::CompressionType compression = rosbag::compression::Uncompressed;
  std::uint32_t chunk_threshold = 768 * 1024;
  bool samples = true;
  bool references = true;
  bool states = true;
};

void writeBag(const std::string& path, const BagSeed& seed, const fvs::learning::TrajectoryLibraryFile& library,
              const std::string& library_path)
{
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  bag.setCompression(seed.compression);
  bag.setChunkThreshold(seed.chunk_threshold);
  std_msgs::Header header;
  header.stamp = ros::Time(100.0);
  header.frame_id = "camera_optical_frame";
  if (seed.references)
    bag.write("/reference_trajectories", header.stamp, fvs::toMsg(library, library_path, header));
  // Two short D->T trials of the first two classes, on their reference exactly.
  const std::size_t classes = std::min<std::size_t>(2, library.library.size());
  for (std::size_t c = 0; c < classes; ++c)
  {
    const fvs::learning::DesiredTrajectory& t = library.library.trajectory(c);
    for (std::size_t k = 0; k < std::min<std::size_t>(4, t.size()); ++k)
    {
      header.stamp += ros::Duration(library.library.samplePeriod());
      fvs::FeatureTrajectorySample sample;
      sample.header = header;
      sample.trial = c + 1;
      sample.trajectory_class = c;
      sample.t = k;
      sample.time_since_d = k * library.library.samplePeriod();
      sample.f3 = t.f3[k] * (1.0 - 0.002 * k);
      sample.f3_reference = t.f3[k];
      sample.delta_f3 = t.delta_f3_at_d;
      sample.commanded_dx3 = 0.004;
      if (seed.samples)
        bag.write("/trajectory_samples", header.stamp, sample);
      fvs::ServoState state;
      state.header = header;
      state.phase = fvs::ServoState::D_TO_T;
      state.phase_name = "D_TO_T";
      state.trial = std::uint32_t(c + 1);
      state.samples_in_phase = std::uint32_t(k);
      state.f3 = sample.f3;
      state.f3_reference = sample.f3_reference;
      state.delta_f3 = sample.delta_f3;
      state.approach_step = sample.commanded_dx3;
      if (seed.states)
        bag.write("/servo_state", header.stamp, state);
    }
  }
  bag.close();
}

void writeBagSeeds(const std::string& dir, const std::string& library_path)
{
  const fvs::learning::TrajectoryLibraryFile library = fvs::learning::loadTrajectoryLibrary(library_path);
  std::vector<BagSeed> seeds(7);
  seeds[0].name = "open_loop_uncompressed.bag";
  seeds[1].name = "open_loop_bz2.bag";
  seeds[1].compression = rosbag::compression::BZ2;
  seeds[2].name = "open_loop_lz4.bag";
  seeds[2].compression = rosbag::compression::LZ4;
  seeds[3].name = "open_loop_small_chunks.bag";
  seeds[3].chunk_threshold = 256;
  seeds[4].name = "closed_loop_references_only.bag";
  seeds[4].samples = seeds[4].states = false;
  seeds[5].name = "samples_only.bag";
  seeds[5].references = seeds[5].states = false;
  seeds[6].name = "states_without_samples.bag";
  seeds[6].samples = false;
  for (const BagSeed& seed : seeds)
    writeBag(dir + "/" + seed.name, seed, library, "trajectories.yaml");
}
}  // namespace

int main(int argc, char** argv)
{
  std::string images, bags, trajectories;
  for (int i = 1; i + 1 < argc; i += 2)
  {
    const std::string key = argv[i];
    if (key == "--images")
      images = argv[i + 1];
    else if (key == "--bags")
      bags = argv[i + 1];
    else if (key == "--trajectories")
      trajectories = argv[i + 1];
  }
  if (argc != 7 || images.empty() || bags.empty() || trajectories.empty())
  {
    std::cerr << "usage: make_seeds --images DIR --bags DIR --trajectories FILE\n";
    return 2;
  }
  try
  {
    writeImageSeeds(images);
    writeBagSeeds(bags, trajectories);
  }
  catch (const std::exception& e)
  {
    std::cerr << "make_seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
