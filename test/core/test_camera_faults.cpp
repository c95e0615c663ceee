// Camera faults (issue 13): what sim::CameraFaults does to a stream of exposures, its spec
// syntax, and the servo under them on the real simulator: A1..A4 with 10 % dropped images or 3
// samples of occlusion in D->T still arrive within 0.5 mm without ever commanding beyond the
// robot's limits, and with the square gone for good the robot stops and reports LOST.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "fuzzy_visual_servo/control/law_file.h"
#include "fuzzy_visual_servo/control/servo_session.h"
#include "fuzzy_visual_servo/experiments/servo_runner.h"
#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/trajectory_library_file.h"
#include "fuzzy_visual_servo/sim/camera_faults.h"
#include "../support/paper_rig.h"

namespace fuzzy_visual_servo
{
namespace
{
const std::string kSource = FVS_SOURCE_DIR;
const std::string kRules = kSource + "/config/rules/";
constexpr double kFinalErrorGoal = 5e-4;  // [m], issue 13

/// Exposure n: time n [s], an image whose one pixel says n.
sim::VisualSample exposure(int n)
{
  sim::VisualSample s;
  s.time = n;
  s.image = cv::Mat(1, 1, CV_8UC1, cv::Scalar(n % 256));
  return s;
}

/// Runs `count` exposures through the faults; what was delivered at each (nullopt: nothing).
std::vector<std::optional<sim::VisualSample>> stream(sim::CameraFaults& faults, int count,
                                                      std::vector<bool>* occluded = nullptr)
{
  std::vector<std::optional<sim::VisualSample>> out;
  for (int n = 1; n <= count; ++n)
  {
    if (occluded)
      occluded->push_back(faults.occludesNext());
    out.push_back(faults.deliver(exposure(n)));
  }
  return out;
}

TEST(CameraFaults, WithoutFaultsEveryExposureIsDeliveredAsTaken)
{
  sim::CameraFaults faults;
  std::vector<bool> occluded;
  const auto out = stream(faults, 50, &occluded);
  for (int n = 1; n <= 50; ++n)
  {
    ASSERT_TRUE(out[n - 1]) << n;
    EXPECT_EQ(out[n - 1]->time, n);
    EXPECT_FALSE(occluded[n - 1]);
  }
  EXPECT_EQ(faults.counts().delivered, 50u);
  EXPECT_FALSE(faults.settings().any());
}

TEST(CameraFaults, DropsAreAsLikelyAsSetAndDeterministicPerSeed)
{
  for (const double p : { 0.1, 0.5 })
  {
    sim::FaultSettings s;
    s.drop_probability = p;
    s.seed = 11;
    sim::CameraFaults faults(s);
    const int n = 4000;
    const auto out = stream(faults, n);
    std::size_t dropped = 0;
    for (const auto& o : out)
      dropped += o ? 0 : 1;
    EXPECT_EQ(dropped, faults.counts().dropped);
    EXPECT_EQ(faults.counts().delivered + faults.counts().dropped, static_cast<std::size_t>(n));
    const double sigma = std::sqrt(n * p * (1.0 - p));
    EXPECT_NEAR(static_cast<double>(dropped), n * p, 4.0 * sigma) << "p = " << p;
    // A delivered image is the exposure of its sample, never another.
    for (int i = 0; i < n; ++i)
      EXPECT_TRUE(!out[i] || out[i]->time == i + 1) << i;

    // The same seed after a reset, the same drops; another seed, others.
    faults.reset();
    const auto again = stream(faults, n);
    for (int i = 0; i < n; ++i)
      EXPECT_EQ(static_cast<bool>(out[i]), static_cast<bool>(again[i])) << i;
    s.seed = 12;
    sim::CameraFaults other(s);
    const auto different = stream(other, n);
    int differ = 0;
    for (int i = 0; i < n; ++i)
      differ += static_cast<bool>(out[i]) != static_cast<bool>(different[i]) ? 1 : 0;
    EXPECT_GT(differ, 0);
  }
}

TEST(CameraFaults, ADelayedImageArrivesExactlyKSamplesLateWithItsOwnStamp)
{
  for (const int k : { 1, 3, 10 })
  {
    sim::FaultSettings s;
    s.delay_samples = k;
    sim::CameraFaults faults(s);
    const auto out = stream(faults, 40);
    for (int n = 1; n <= 40; ++n)
    {
      if (n <= k)
      {
        EXPECT_FALSE(out[n - 1]) << "k = " << k << ", sample " << n;
        continue;
      }
      ASSERT_TRUE(out[n - 1]) << "k = " << k << ", sample " << n;
      EXPECT_EQ(out[n - 1]->time, n - k);
      EXPECT_EQ(out[n - 1]->image.at<unsigned char>(0, 0), (n - k) % 256);
    }
  }
}

TEST(CameraFaults, AJitteredImageArrivesInTheSampleItsLatenessReachesWithItsOwnStamp)
{
  // Periods of 1 s (the exposures' times are 1, 2, ...): jitter up to 1.5 samples.
  sim::FaultSettings s;
  s.jitter_ms = 1500.0;
  s.seed = 3;
  sim::CameraFaults faults(s);
  faults.setVisualPeriod(1.0);
  const int n = 2000;
  const auto out = stream(faults, n);
  double last_stamp = 0.0, largest = 0.0;
  std::size_t late = 0;
  for (int i = 0; i < n; ++i)
  {
    if (!out[i])
      continue;
    const double arrival = out[i]->time + out[i]->delivery_delay;
    // Delivered in the sample it arrives in, never before its exposure, newer than the last.
    EXPECT_GE(out[i]->delivery_delay, 0.0) << i;
    EXPECT_LE(i + 1, arrival + 1e-9) << i;
    EXPECT_LT(arrival, i + 2) << i;
    EXPECT_GT(out[i]->time, last_stamp) << i;
    EXPECT_EQ(out[i]->image.at<unsigned char>(0, 0), static_cast<int>(out[i]->time) % 256);
    last_stamp = out[i]->time;
    largest = std::max(largest, out[i]->delivery_delay);
    late += out[i]->time < i + 1 ? 1 : 0;
  }
  EXPECT_LE(largest, 1.5 + 1e-9);
  EXPECT_GT(largest, 1.4);
  EXPECT_GT(late, 0u);
  EXPECT_GT(faults.counts().overtaken, 0u);
  // Every exposure delivered or overtaken, but the last two or fewer, still on the link.
  const std::size_t accounted = faults.counts().delivered + faults.counts().overtaken;
  EXPECT_LE(accounted, static_cast<std::size_t>(n));
  EXPECT_GE(accounted + 2, static_cast<std::size_t>(n));

  // Under one period every image arrives in its own sample, and the drops are the drops of the
  // same seed without jitter (the jitter draws from a stream of its own).
  s.jitter_ms = 900.0;
  s.drop_probability = 0.3;
  sim::CameraFaults jittered(s);
  jittered.setVisualPeriod(1.0);
  s.jitter_ms = 0.0;
  sim::CameraFaults plain(s);
  plain.setVisualPeriod(1.0);
  const auto a = stream(jittered, 500), b = stream(plain, 500);
  for (int i = 0; i < 500; ++i)
  {
    ASSERT_EQ(static_cast<bool>(a[i]), static_cast<bool>(b[i])) << i;
    if (!a[i])
      continue;
    EXPECT_EQ(a[i]->time, i + 1);
    EXPECT_GE(a[i]->delivery_delay, 0.0);
    EXPECT_LE(a[i]->delivery_delay, 0.9 + 1e-9);
    EXPECT_EQ(b[i]->delivery_delay, 0.0);
  }
  EXPECT_THROW(faults.setVisualPeriod(0.0), std::invalid_argument);
}

TEST(CameraFaults, ARepeatedFrameIsThePreviousOneStampAndPixels)
{
  sim::FaultSettings s;
  s.repeat_probability = 0.3;
  s.seed = 5;
  sim::CameraFaults faults(s);
  const auto out = stream(faults, 500);
  std::size_t repeats = 0;
  for (std::size_t i = 1; i < out.size(); ++i)
  {
    ASSERT_TRUE(out[i]);
    if (out[i]->time != static_cast<double>(i + 1))
    {
      ++repeats;
      EXPECT_EQ(out[i]->time, out[i - 1]->time) << "a repeat is the frame before, not an older one";
      EXPECT_EQ(out[i]->image.at<unsigned char>(0, 0), out[i - 1]->image.at<unsigned char>(0, 0));
    }
  }
  EXPECT_EQ(repeats, faults.counts().repeated);
  EXPECT_GT(repeats, 100u);
  EXPECT_LT(repeats, 200u);
}

TEST(CameraFaults, AnOcclusionHidesExactlyItsSamplesFromItsStartOrFromD)
{
  sim::FaultSettings s;
  s.occlusion_start = 4;
  s.occlusion_samples = 3;
  sim::CameraFaults faults(s);
  std::vector<bool> occluded;
  stream(faults, 12, &occluded);
  for (int n = 1; n <= 12; ++n)
    EXPECT_EQ(occluded[n - 1], n >= 4 && n < 7) << n;
  EXPECT_EQ(faults.counts().occluded, 3u);

  s.occlusion_from_d = true;
  s.occlusion_start = 2;
  s.occlusion_samples = -1;  // for good
  faults.setSettings(s);
  occluded.clear();
  stream(faults, 5, &occluded);  // before D nothing is hidden
  faults.markD();                // D on the image of exposure 5
  faults.markD();                // only the first counts
  stream(faults, 30, &occluded);
  for (int n = 1; n <= 35; ++n)
    EXPECT_EQ(occluded[n - 1], n >= 7) << n;
}

TEST(CameraFaults, AnExposureStepScalesEveryGreyLevelFromItsStartAndSaturates)
{
  // Issue 23: a change of light, 2^EV on every grey level from exposure S on, clipped to 8 bits.
  sim::FaultSettings s = sim::parseFaultSpec("exposure=1@3", nullptr);
  EXPECT_DOUBLE_EQ(s.exposure_ev, 1.0);
  EXPECT_EQ(s.exposure_start, 3);
  EXPECT_TRUE(s.any());
  sim::CameraFaults faults(s);
  const auto out = stream(faults, 200);
  for (int n = 1; n <= 200; ++n)
  {
    ASSERT_TRUE(out[n - 1]) << n;
    const int grey = out[n - 1]->image.at<std::uint8_t>(0, 0);
    EXPECT_EQ(grey, n < 3 ? n : std::min(255, 2 * n)) << n;  // saturates from n = 128 on
  }
  EXPECT_EQ(faults.counts().relit, 198u);
  // -2 EV from two images after D: a quarter, before D nothing.
  s = sim::parseFaultSpec("exposure=-2@D+2", nullptr);
  EXPECT_TRUE(s.exposure_from_d);
  faults.setSettings(s);
  const auto before = stream(faults, 4);
  faults.markD();
  const auto after = stream(faults, 4);
  for (int n = 1; n <= 4; ++n)
    EXPECT_EQ(before[n - 1]->image.at<std::uint8_t>(0, 0), n) << n;
  // The stream's pixels say 1..4 again: exposure 5 (D + 1) as taken, exposure 8 (D + 4) 4 / 4.
  EXPECT_EQ(after[0]->image.at<std::uint8_t>(0, 0), 1);
  EXPECT_EQ(after[3]->image.at<std::uint8_t>(0, 0), 1);
  EXPECT_EQ(faults.counts().relit, 3u);
}

TEST(CameraFaults, SpecsParseAndBadOnesAreRefusedNamingTheKey)
{
  sim::RenderSettings render;
  const sim::FaultSettings s = sim::parseFaultSpec(
      "drop=0.1,delay=2,jitter=40,repeat=0.05,occlude=3@D+4,noise=10,blur=1.5,seed=9", &render);
  EXPECT_DOUBLE_EQ(s.drop_probability, 0.1);
  EXPECT_EQ(s.delay_samples, 2);
  EXPECT_DOUBLE_EQ(s.jitter_ms, 40.0);
  EXPECT_DOUBLE_EQ(s.repeat_probability, 0.05);
  EXPECT_EQ(s.occlusion_samples, 3);
  EXPECT_EQ(s.occlusion_start, 4);
  EXPECT_TRUE(s.occlusion_from_d);
  EXPECT_EQ(s.seed, 9u);
  EXPECT_DOUBLE_EQ(render.noise_sigma, 10.0);
  EXPECT_DOUBLE_EQ(render.blur_sigma, 1.5);
  EXPECT_EQ(sim::parseFaultSpec("occlude=forever@12", nullptr).occlusion_samples, -1);
  EXPECT_EQ(sim::parseFaultSpec("occlude=2", nullptr).occlusion_start, 1);

  const std::vector<std::pair<std::string, std::string>> bad = {
    { "drop=1.5", "drop_probability" }, { "drop=nan", "drop" },      { "delay=-1", "delay_samples" },
    { "delay=0.5", "delay" },           { "repeat=x", "repeat" },    { "jitter=-1", "jitter_ms" },
    { "jitter=x", "jitter" },           { "jitter=2001", "jitter_ms" }, { "occlude=0", "occlusion_samples" },
    { "occlude=3@0", "occlude" },       { "noise=60", "noise" },     { "blur=-1", "blur" },
    { "speed=3", "unknown" },           { "drop", "key=value" },     { "seed=-2", "seed" },
    { "drop=0.1,drop=0.2", "twice" },   { "", "empty" },             { "noise=3,delay=1,noise=4", "twice" },
    { "exposure=7", "exposure_ev" },    { "exposure=x@2", "exposure" }, { "exposure=1@0", "exposure" },
  };
  for (const auto& [spec, named] : bad)
  {
    try
    {
      render = sim::RenderSettings();
      sim::parseFaultSpec(spec, &render);
      ADD_FAILURE() << spec << " was accepted";
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find(named), std::string::npos) << spec << ": " << e.what();
      EXPECT_DOUBLE_EQ(render.noise_sigma, sim::RenderSettings().noise_sigma) << spec << " changed the render settings";
    }
  }
}

/// The servo of Fig. 10 with the shipped tables, under faults.
class FaultedServoTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    rig = test_support::makePaperRig();
    networks = learning::loadFmfnnSet(kRules + "fmfnn.yaml").set;
    library = learning::loadTrajectoryLibrary(kRules + "trajectories.yaml").library;
  }

  control::ServoParameters parameters(control::ControlLaw law = control::kDefaultLaw) const
  {
    return control::applyLawFile(kSource + "/config/law_" + control::toString(law) + ".yaml",
                                 rig->servoParameters(library->fullSpeedF3AtD()));
  }

  experiments::ServoRun servo(const Eigen::Vector3d& start, const std::string& spec)
  {
    rig->setFaults(sim::parseFaultSpec(spec, nullptr));
    experiments::ServoRunner runner(*rig, *networks, *library, parameters());
    experiments::ServoRunOptions options;
    options.library = &*library;
    return experiments::runServo(runner, start, 0.0, options);
  }

  /// Arrived within the goal, never beyond the robot's per-sample limits.
  void expectArrivedWithinLimits(const experiments::ServoRun& run, const std::string& what)
  {
    const experiments::ServoMetrics& m = run.metrics;
    EXPECT_TRUE(m.arrived) << what;
    EXPECT_LE(m.final_error, kFinalErrorGoal) << what;
    EXPECT_LE(m.largest_translation_command, rig->scenario().motion.max_translation_per_sample + 1e-12) << what;
    EXPECT_LE(m.largest_rotation_command, rig->scenario().motion.max_rotation_per_sample + 1e-12) << what;
    EXPECT_EQ(run.saturated_commands, 0u) << what << ": the simulator had to clip a command";
  }

  std::unique_ptr<experiments::ExperimentRig> rig;
  std::optional<learning::FmfnnSet> networks;
  std::optional<learning::TrajectoryLibrary> library;
};

TEST_F(FaultedServoTest, TenPercentDroppedImagesStillArriveFromA1ToA4)
{
  for (const std::uint64_t seed : { 1, 2 })
    for (const Eigen::Vector3d& a : rig->scenario().points.test_starts)
    {
      const experiments::ServoRun run = servo(a, "drop=0.1,seed=" + std::to_string(seed));
      const std::string what = "from " + experiments::describePose(a, 0.0) + ", seed " + std::to_string(seed);
      EXPECT_GT(run.faults.dropped, 0u) << what << ": the fault did not happen";
      EXPECT_EQ(run.metrics.samples_without_image, run.faults.dropped) << what;
      expectArrivedWithinLimits(run, what);
    }
}

// Issue 23, item 4: a camera with vignetting (40 % at the corners) and shot noise (full well
// 3000 electrons: std dev 4.5 grey levels on the square) arrives from A1..A4 with the shipped
// tables; the settings do change the image.
TEST_F(FaultedServoTest, VignettingAndShotNoiseStillArriveFromA1ToA4)
{
  sim::RenderSettings settings = rig->simulator().renderer().settings();
  const cv::Mat plain = rig->simulator().renderer().render({});
  settings.vignetting = 0.4;
  settings.full_well = 3000.0;
  rig->simulator().renderer().setSettings(settings);
  const cv::Mat lit = rig->simulator().renderer().render({});
  EXPECT_LT(cv::mean(lit)[0], cv::mean(plain)[0] - 1.0) << "vignetting did not darken the image";
  for (const Eigen::Vector3d& a : rig->scenario().points.test_starts)
    expectArrivedWithinLimits(servo(a, "seed=1"), "from " + experiments::describePose(a, 0.0));
}

// Issue 23, item 4: a 20 ms exposure blurs a moving square (the servo's own motion), and the
// servo still arrives from A1..A4; at rest the image is the instant's.
TEST_F(FaultedServoTest, AMotionBlurOfA20msExposureStillArrivesFromA1ToA4)
{
  const Eigen::Vector3d a1 = rig->scenario().points.test_starts.at(0);
  const sim::RenderSettings paper = rig->simulator().renderer().settings();
  sim::RenderSettings quiet = paper;  // without noise, the two images compare pixel for pixel
  quiet.noise_sigma = 0.0;
  const auto imageAtRest = [&](double exposure_time) {
    quiet.exposure_time = exposure_time;
    rig->simulator().renderer().setSettings(quiet);
    rig->placeCamera(a1, 0.0);
    rig->simulator().stepVisualSample();
    return rig->simulator().stepVisualSample().image;  // a whole control period at rest before it
  };
  const cv::Mat instant = imageAtRest(0.0), exposed = imageAtRest(0.02);
  cv::Mat difference;
  cv::absdiff(instant, exposed, difference);
  double largest = 0.0;
  cv::minMaxLoc(difference, nullptr, &largest);
  EXPECT_LE(largest, 1.0) << "at rest, an exposure is the instant (up to rounding)";
  // In motion (the robot's linear move toward T), the same state rendered with the exposure
  // differs from the instant: the square's edges are smeared along the motion.
  rig->placeCamera(a1, 0.0);
  rig->simulator().startLinearMove(rig->scenario().points.target);
  for (int i = 0; i < 3; ++i)
    rig->simulator().stepVisualSample();
  quiet.exposure_time = 0.0;
  rig->simulator().renderer().setSettings(quiet);
  const cv::Mat moving_instant = rig->simulator().renderImage();
  quiet.exposure_time = 0.02;
  rig->simulator().renderer().setSettings(quiet);
  cv::absdiff(moving_instant, rig->simulator().renderImage(), difference);
  cv::minMaxLoc(difference, nullptr, &largest);
  EXPECT_GE(largest, 10.0) << "a 20 ms exposure in motion blurred nothing";
  sim::RenderSettings settings = paper;
  settings.exposure_time = 0.02;
  rig->simulator().renderer().setSettings(settings);
  for (const Eigen::Vector3d& a : rig->scenario().points.test_starts)
    expectArrivedWithinLimits(servo(a, "seed=1"), "from " + experiments::describePose(a, 0.0));
}

// Issue 23: image noise of sigma = 6 grey levels scatters one image's estimate of T by about
// 0.6 mm across the line of sight (the relative yaw from F4 by 2.4 mrad), twice the 0.3 mm
// tolerance. From four seeded starts of `experiment benchmark --fault noise=6` (seed 1) the
// servo arrives within 0.5 mm, keeping its images at rest through each correction toward their
// mean (ServoParameters::carry_rest_views). The ablation, which starts the mean again after
// each correction, corrects back and forth about T: at least two of the four do not arrive
// within the 300 samples.
TEST_F(FaultedServoTest, WithSigma6NoiseTheImagesAtRestKeptThroughCorrectionsArriveAndTheAblationDoesNot)
{
  const sim::CameraPose starts[] = {
    { Eigen::Vector3d(0.14605353822948525, 0.5043267347986793, 0.12343085832285661), -0.1301154798233111 },
    { Eigen::Vector3d(0.18414095817091883, 0.4648789224750639, 0.1308128056094552), 0.12958878524747314 },
    { Eigen::Vector3d(0.17024609044862477, 0.641605110335343, 0.10667937326506892), 0.04195494205109268 },
    { Eigen::Vector3d(0.1848301199737759, 0.5465318488070806, 0.08640937800870066), -0.09701815032839184 },
  };
  std::size_t ablation_arrivals = 0;
  for (const bool carry : { true, false })
    for (const sim::CameraPose& start : starts)
    {
      const std::string what = "from " + experiments::describePose(start) + (carry ? "" : ", the ablation");
      sim::RenderSettings render = rig->simulator().renderer().settings();
      rig->setFaults(sim::parseFaultSpec("noise=6", &render));
      ASSERT_EQ(render.noise_sigma, 6.0);
      rig->simulator().renderer().setSettings(render);
      control::ServoParameters p = parameters();
      p.carry_rest_views = carry;
      experiments::ServoRunner runner(*rig, *networks, *library, p);
      experiments::ServoRunOptions options;
      options.library = &*library;
      const experiments::ServoRun run = experiments::runServo(runner, start, options);
      if (carry)
      {
        expectArrivedWithinLimits(run, what);
      }
      else
      {
        ablation_arrivals += run.metrics.arrived ? 1 : 0;
        EXPECT_TRUE(!run.metrics.arrived || run.metrics.final_error <= kFinalErrorGoal) << what << ": a false arrival";
      }
    }
  EXPECT_LE(ablation_arrivals, 2u) << "the ablation arrived as often: the views kept do nothing";
}

TEST_F(FaultedServoTest, ThreeSamplesOfOcclusionInDToTStillArriveFromA1ToA4)
{
  for (const std::string spec : { "occlude=3@D+1", "occlude=3@D+4" })
    for (const Eigen::Vector3d& a : rig->scenario().points.test_starts)
    {
      const experiments::ServoRun run = servo(a, spec);
      const std::string what = spec + " from " + experiments::describePose(a, 0.0);
      EXPECT_EQ(run.faults.occluded, 3u) << what;
      EXPECT_EQ(run.metrics.lost_samples, 3u) << what << ": each occluded image is a LOST sample";
      expectArrivedWithinLimits(run, what);
    }
}

TEST_F(FaultedServoTest, ALightStepInDToTArrivesWhenDarkerAndRefusesToArriveWhenTheSquareSaturates)
{
  // Issue 23: -2 EV two images after D (grey levels a quarter): A1 still arrives within the
  // goal. +1.5 EV: the square clips at 255, its edges read too far out, the area about 1 % too
  // large; the servo came to rest 1.7-2.0 mm short of T and reported ARRIVED. The features now say
  // so (kOverExposedMessage), and the controller does not arrive on them: no false arrival.
  const Eigen::Vector3d a1 = rig->scenario().points.test_starts.front();
  const experiments::ServoRun darker = servo(a1, "exposure=-2@D+2");
  EXPECT_GT(darker.faults.relit, 0u);
  expectArrivedWithinLimits(darker, "-2 EV");
  const experiments::ServoRun brighter = servo(a1, "exposure=1.5@D+2");
  EXPECT_FALSE(brighter.metrics.arrived);
  EXPECT_GT(brighter.metrics.final_error, 1e-3) << "the over-exposed square did not bias the range (the check is moot)";
  std::size_t refused = 0;
  for (const experiments::ServoSample& s : brighter.samples)
    if (s.status.arrival_refused)
    {
      ++refused;
      EXPECT_EQ(s.features.reason, features::kOverExposedMessage);
    }
  EXPECT_GT(refused, 0u) << "the estimate never reached T: nothing was refused";
}

TEST_F(FaultedServoTest, WithTheSquareGoneForGoodTheRobotStopsAndReportsLost)
{
  // Lost in D->T, and at full speed in A->D; with the default law, which stops, and the paper's,
  // which commands nothing and lets the lag run out (the ablation that shows the stop matters).
  for (const control::ControlLaw law : { control::kDefaultLaw, control::ControlLaw::Paper })
  for (const std::string spec : { "occlude=forever@D+2", "occlude=forever@6" })
  {
    rig->setFaults(sim::parseFaultSpec(spec, nullptr));
    experiments::ServoRunner runner(*rig, *networks, *library, parameters(law));
    runner.begin(rig->scenario().points.test_starts.front(), 0.0);
    std::vector<experiments::ServoSample> samples;
    for (int i = 0; i < 60; ++i)
      samples.push_back(runner.step());
    const std::string what = spec + " from A1, law " + control::toString(law);
    EXPECT_EQ(samples.back().status.phase, control::ServoPhase::Lost) << what;
    std::size_t first = 0;
    while (first < samples.size() && samples[first].status.phase != control::ServoPhase::Lost)
      ++first;
    ASSERT_LT(first, samples.size()) << what;
    ASSERT_GT(first, 0u) << what;
    // The first image without the square stops what is under way; after it nothing is commanded.
    for (std::size_t i = first + 1; i < samples.size(); ++i)
      EXPECT_EQ(samples[i].command.translation.norm() + samples[i].command.rotation.norm(), 0.0) << what << ", " << i;
    // The robot moves on for the one sample its command delay gives it, by no more than it moved
    // in the sample before, and is then at rest.
    const Eigen::Vector3d at_loss = samples[first].camera.position;
    const double last_step = (at_loss - samples[first - 1].camera.position).norm();
    const double travel = (samples.back().camera.position - at_loss).norm();
    EXPECT_GT(last_step, 1e-3) << what << ": the robot was not moving when the square went";
    std::printf("%s: last step %.2f mm, ran on %.2f mm\n", what.c_str(), last_step * 1e3, travel * 1e3);
    if (law == control::ControlLaw::Paper)
    {
      EXPECT_GT(travel, 1.2 * last_step) << what << ": without the stop the lag runs out over more than a sample";
      continue;
    }
    // One sample at the speed it had: 2 % more than the last step while still accelerating in A->D.
    EXPECT_LE(travel, 1.02 * last_step) << what << ": ran on " << travel * 1e3 << " mm after a last step of "
                                        << last_step * 1e3 << " mm";
    EXPECT_LE(travel, std::sqrt(3.0) * rig->scenario().motion.max_translation_per_sample) << what;
    EXPECT_LT((samples[first + 2].camera.position - samples.back().camera.position).norm(), 1e-5)
        << what << ": not at rest two samples after the loss";
  }
}

TEST(ServoSessionTiming, SamplesWithoutAnImageAreCountedAndARepeatedFrameGivesNoMotion)
{
  const auto tables = control::loadServoTables({ kRules + "fmfnn.yaml", kRules + "trajectories.yaml", kRules + "range.yaml" });
  control::ServoParameters p;
  p.f3_at_d = tables->trajectories.library.fullSpeedF3AtD();
  p.sample_period = 0.16;
  control::ServoSession session(tables, p);
  session.start();
  // Any valid view; what matters here is the timing.
  features::QuadFeatures f;
  f.valid = true;
  f.f3 = 2000.0;
  estimation::FuzzyEstimate e;
  e.valid = true;
  e.z = 0.3;
  e.f3_hat = 2000.0;
  const control::SessionSample first = session.update(f, e, 1.00);
  EXPECT_FALSE(first.stale);
  EXPECT_EQ(first.missed_samples, 0u);
  const control::SessionSample repeated = session.update(f, e, 1.00);
  EXPECT_TRUE(repeated.stale);
  EXPECT_EQ(repeated.command.increment.translation.norm(), 0.0);
  EXPECT_EQ(session.update(f, e, 1.16).missed_samples, 0u);
  EXPECT_EQ(session.update(f, e, 1.48).missed_samples, 1u);  // one image missing
  EXPECT_EQ(session.update(f, e, 2.12).missed_samples, 3u);
  EXPECT_THROW(session.update(f, e, NAN), std::invalid_argument);
  session.clockWentBack();  // a bag played again: earlier times are new images
  EXPECT_FALSE(session.update(f, e, 0.16).stale);
}

}  // namespace
}  // namespace fuzzy_visual_servo
