#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzzy_visual_servo/learning/fmfnn_file.h"
#include "fuzzy_visual_servo/learning/recording_rig.h"
#include "fuzzy_visual_servo/learning/retraining.h"
#include "../support/synthetic_approach.h"

namespace fuzzy_visual_servo
{
namespace learning
{
namespace
{
constexpr double EPS = 1e-12;  // the bound on replayed weights; the replay is in fact bit-exact

using test_support::areaAt;
using test_support::kSamplePeriod;
using test_support::kTargetDepth;
using test_support::makeTrajectory;

class RetrainingTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    library = std::make_unique<TrajectoryLibrary>(
        kSamplePeriod, std::vector<DesiredTrajectory>{ makeTrajectory(0.008, 9), makeTrajectory(0.011, 10) });
    initial = std::make_unique<FmfnnSet>(initialFmfnnSet(*library, FmfnnLayout{}, 0.8));
    learning.rule = LearningRule::MembershipWeighted;
    learning.eta = 2e-6;
    learning.credit_delay = 2;
  }

  // Online training of class c in a closed loop with a lagging plant: the robot executes 60 %
  // of a step in its sample and the rest in the next. Returns the records step() produced.
  std::vector<TrajectorySample> trainOnline(std::size_t c, std::size_t trials, FmfnnSet* trained) const
  {
    FmfnnTrainer trainer(initial->network(c), library->trajectory(c), c, kSamplePeriod, learning);
    std::vector<TrajectorySample> records;
    const DesiredTrajectory& trajectory = library->trajectory(c);
    for (std::size_t trial = 0; trial < trials; ++trial)
    {
      trainer.beginTrial();
      double depth = kTargetDepth + trajectory.distance_to_target[0];
      double pending = trajectory.approachStepAtD() * 0.4;
      for (std::size_t t = 0; t < trajectory.size() + 4; ++t)
      {
        const TrajectorySample record = trainer.step(areaAt(depth));
        records.push_back(record);
        depth -= pending + 0.6 * record.commanded_dx3;
        pending = 0.4 * record.commanded_dx3;
      }
    }
    trained->replaceNetwork(c, trainer.network());
    return records;
  }

  std::vector<RecordedSegment> segmentsOf(const std::vector<TrajectorySample>& records,
                                          const std::string& source = "run.bag, topic trajectory_samples") const
  {
    return splitIntoSegments(records, source);
  }

  RecordedSegment segmentOfClass(std::size_t c, std::size_t trial, std::size_t samples) const
  {
    FmfnnSet scratch = *initial;
    std::vector<TrajectorySample> records = trainOnline(c, 1, &scratch);
    records.resize(samples);
    for (TrajectorySample& r : records)
      r.trial = trial;
    return RecordedSegment{ "run.bag, topic trajectory_samples", trial, c, records };
  }

  void expectSameWeights(const FmfnnSet& actual, const FmfnnSet& expected) const
  {
    ASSERT_EQ(actual.size(), expected.size());
    for (std::size_t c = 0; c < actual.size(); ++c)
      for (std::size_t i = 0; i < actual.network(c).size(); ++i)
      {
        EXPECT_NEAR(actual.network(c).weights()[i], expected.network(c).weights()[i], EPS) << "class " << c << " rule " << i;
        EXPECT_EQ(actual.network(c).weights()[i], expected.network(c).weights()[i]) << "class " << c << " rule " << i;
      }
  }

  void expectRefused(const std::vector<RecordedSegment>& segments, const std::vector<std::string>& parts) const
  {
    try
    {
      retrainOpenLoop(*initial, *library, segments, learning);
      FAIL() << "accepted";
    }
    catch (const std::invalid_argument& e)
    {
      for (const std::string& part : parts)
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what() << "\n  lacks: " << part;
    }
  }

  std::unique_ptr<TrajectoryLibrary> library;
  std::unique_ptr<FmfnnSet> initial;
  LearningParameters learning;
};

TEST_F(RetrainingTest, OpenLoopReplayOfOnlineTrainingReproducesItsWeights)
{
  FmfnnSet online = *initial;
  std::vector<TrajectorySample> records = trainOnline(0, 6, &online);
  const std::vector<TrajectorySample> class1 = trainOnline(1, 4, &online);
  records.insert(records.end(), class1.begin(), class1.end());
  ASSERT_NE(online, *initial);

  const RetrainingResult result = retrainOpenLoop(*initial, *library, segmentsOf(records), learning);
  expectSameWeights(result.networks, online);
  EXPECT_EQ(result.networks, online);
}

TEST_F(RetrainingTest, InterleavedClassesGiveTheSameWeightsAsClassByClass)
{
  FmfnnSet online = *initial;
  const std::vector<RecordedSegment> a = segmentsOf(trainOnline(0, 3, &online));
  const std::vector<RecordedSegment> b = segmentsOf(trainOnline(1, 3, &online));
  std::vector<RecordedSegment> interleaved;
  for (std::size_t i = 0; i < 3; ++i)
  {
    interleaved.push_back(a[i]);
    interleaved.push_back(b[i]);
  }
  expectSameWeights(retrainOpenLoop(*initial, *library, interleaved, learning).networks, online);
}

TEST_F(RetrainingTest, SegmentsOfSeveralBagsWithTheSameTrialNumberAreSeparateTrials)
{
  FmfnnSet online = *initial;
  const std::vector<TrajectorySample> records = trainOnline(0, 2, &online);
  std::vector<RecordedSegment> segments = segmentsOf(records);
  ASSERT_EQ(segments.size(), 2u);
  // Two recordings that both numbered their trial 1, as two bags of two runs do.
  for (RecordedSegment& s : segments)
  {
    s.trial = 1;
    for (TrajectorySample& r : s.samples)
      r.trial = 1;
  }
  segments[1].source = "second.bag, topic trajectory_samples";
  expectSameWeights(retrainOpenLoop(*initial, *library, segments, learning).networks, online);
}

TEST_F(RetrainingTest, TheSameRunGivenTwiceIsRefusedNamingBoth)
{
  // Issue 26, row 10: a copy of a bag under another name trained twice. Two different trials
  // pass; the same samples from a second source are refused.
  FmfnnSet online = *initial;
  std::vector<RecordedSegment> segments = segmentsOf(trainOnline(0, 2, &online));
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_NO_THROW(refuseRepeatedSegments(segments));
  RecordedSegment copy = segments[0];
  copy.source = "copy.bag, topic trajectory_samples";
  segments.push_back(copy);
  try
  {
    refuseRepeatedSegments(segments);
    ADD_FAILURE() << "the same run twice accepted";
  }
  catch (const std::invalid_argument& e)
  {
    const std::string m = e.what();
    EXPECT_NE(m.find("copy.bag, topic trajectory_samples, trial"), std::string::npos) << m;
    EXPECT_NE(m.find("as run.bag, topic trajectory_samples, trial"), std::string::npos) << m;
    EXPECT_NE(m.find("given twice"), std::string::npos) << m;
  }
  // One sample that differs (another image's noise) is another run.
  segments.back().samples.back().f3 += 1e-9;
  EXPECT_NO_THROW(refuseRepeatedSegments(segments));
}

TEST_F(RetrainingTest, ClassesWithoutSegmentsKeepTheirNetworks)
{
  FmfnnSet online = *initial;
  const RetrainingResult result = retrainOpenLoop(*initial, *library, segmentsOf(trainOnline(1, 2, &online)), learning);
  EXPECT_EQ(result.networks.network(0), initial->network(0));
  EXPECT_NE(result.networks.network(1), initial->network(1));
  EXPECT_EQ(result.summary.segments_per_class, (std::vector<std::size_t>{ 0, 2 }));
}

TEST_F(RetrainingTest, SummaryCountsSamplesUpdatesAndTheRecordedErrors)
{
  FmfnnSet online = *initial;
  const std::vector<TrajectorySample> records = trainOnline(0, 5, &online);
  const std::vector<RecordedSegment> segments = segmentsOf(records);
  std::vector<SegmentReport> progress;
  const RetrainingResult result =
      retrainOpenLoop(*initial, *library, segments, learning, [&](const SegmentReport& r) { progress.push_back(r); });
  const RetrainingSummary& s = result.summary;
  EXPECT_EQ(s.samples, records.size());
  const std::size_t per_trial = library->trajectory(0).size() + 4;
  EXPECT_EQ(s.updates, 5 * (per_trial - learning.credit_delay));
  ASSERT_EQ(progress.size(), 5u);
  EXPECT_EQ(s.segments.size(), 5u);
  auto rms = [&](const RecordedSegment& segment) {
    double sum = 0.0;
    for (const TrajectorySample& r : segment.samples)
      sum += std::pow(r.f3_reference - r.f3, 2);
    return std::sqrt(sum / double(segment.samples.size()));
  };
  EXPECT_NEAR(s.rms_f3_error_first, rms(segments.front()), EPS * rms(segments.front()));
  EXPECT_NEAR(s.rms_f3_error_last, rms(segments.back()), EPS * rms(segments.back()));
  EXPECT_LT(s.rms_f3_error_last, s.rms_f3_error_first);  // the online training learnt
  EXPECT_NEAR(progress[2].rms_f3_error, rms(segments[2]), EPS * rms(segments[2]));
  EXPECT_GT(s.max_step_change, 0.0);
}

TEST_F(RetrainingTest, SamplesLostFromARecordingAreCountedPerSegment)
{
  // A recorder that lost messages leaves gaps in t: retrain learns around them (and says so,
  // src/tools/retrain.cpp), so the report counts them.
  FmfnnSet online = *initial;
  std::vector<RecordedSegment> segments = segmentsOf(trainOnline(0, 2, &online));
  ASSERT_GE(segments[1].samples.size(), 10u);
  segments[1].samples.erase(segments[1].samples.begin() + 4, segments[1].samples.begin() + 7);  // 3 lost
  std::vector<SegmentReport> progress;
  retrainOpenLoop(*initial, *library, segments, learning, [&](const SegmentReport& r) { progress.push_back(r); });
  ASSERT_EQ(progress.size(), 2u);
  EXPECT_EQ(progress[0].missing, 0u);
  EXPECT_EQ(progress[1].missing, 3u);
}

TEST_F(RetrainingTest, SplitStartsASegmentWhereTheTrialOrTheClassChanges)
{
  std::vector<TrajectorySample> records(6);
  const std::size_t trials[] = { 1, 1, 2, 2, 2, 1 };
  const std::size_t classes[] = { 0, 0, 0, 1, 1, 1 };
  for (std::size_t i = 0; i < records.size(); ++i)
  {
    records[i].trial = trials[i];
    records[i].trajectory_class = classes[i];
    records[i].t = i;
  }
  const std::vector<RecordedSegment> segments = splitIntoSegments(records, "x");
  ASSERT_EQ(segments.size(), 4u);
  EXPECT_EQ(segments[0].samples.size(), 2u);
  EXPECT_EQ(segments[1].samples.size(), 1u);
  EXPECT_EQ(segments[2].samples.size(), 2u);
  EXPECT_EQ(segments[3].trial, 1u);
  EXPECT_EQ(segments[3].trajectory_class, 1u);
}

TEST_F(RetrainingTest, UpdatesNeedCreditDelayConsecutiveSamplesBefore)
{
  std::vector<TrajectorySample> records;
  for (std::size_t t : { 0, 1, 2, 3, 5, 6, 7, 9 })
  {
    TrajectorySample r;
    r.t = t;
    records.push_back(r);
  }
  EXPECT_EQ(countUpdates(records, 1), 5u);  // t = 1, 2, 3, 6, 7
  EXPECT_EQ(countUpdates(records, 2), 3u);  // t = 2, 3, 7
  EXPECT_EQ(countUpdates(records, 4), 0u);
}

TEST_F(RetrainingTest, NoSegmentAtAllIsRefused)
{
  expectRefused({}, { "no D->T segment" });
}

TEST_F(RetrainingTest, EmptySegmentIsRefusedNamingSourceAndTrial)
{
  expectRefused({ segmentOfClass(0, 1, 8), RecordedSegment{ "b.bag, topic trajectory_samples", 7, 0, {} } },
                { "b.bag, topic trajectory_samples", "trial 7", "empty D->T segment" });
}

TEST_F(RetrainingTest, SegmentTooShortToLearnFromIsRefused)
{
  // credit_delay 2: two samples give no update of Eq. (11).
  expectRefused({ segmentOfClass(1, 4, 2) }, { "run.bag", "trial 4, class 1", "too short", "credit_delay + 1 = 3" });
  RecordedSegment gappy = segmentOfClass(1, 4, 6);
  for (std::size_t i = 0; i < gappy.samples.size(); ++i)
  {
    gappy.samples[i].t = 3 * i;
    gappy.samples[i].time_since_d =
        (static_cast<double>(3 * i) + library->trajectory(1).crossing_offset) * library->samplePeriod();
    gappy.samples[i].f3_reference = library->trajectory(1).reference(3 * i);
  }
  expectRefused({ gappy }, { "too short", "at most 1 of them consecutive" });
}

TEST_F(RetrainingTest, ReferencesAtTheTimeSinceTheCrossingAreAccepted)
{
  // A servo that crossed F3^D a quarter sample before its first D->T image: its records carry F3^R
  // at that time since the crossing, not at whole samples.
  RecordedSegment s = segmentOfClass(1, 4, 6);
  for (std::size_t i = 0; i < s.samples.size(); ++i)
  {
    const double since = static_cast<double>(s.samples[i].t) + 0.25;
    s.samples[i].time_since_d = since * library->samplePeriod();
    s.samples[i].f3_reference = library->trajectory(1).referenceSinceCrossing(since);
  }
  EXPECT_NO_THROW(validateSegments({ s }, *library, learning));
  s.samples[2].time_since_d += 0.5 * library->samplePeriod();
  expectRefused({ s }, { "t = 2: f3_reference", "recorded against another library" });
}

TEST_F(RetrainingTest, SamplesOutOfOrderAreRefused)
{
  RecordedSegment s = segmentOfClass(0, 2, 8);
  std::swap(s.samples[3], s.samples[4]);
  expectRefused({ s }, { "trial 2, class 0", "t: sample t = 3 follows t = 4" });
}

TEST_F(RetrainingTest, NonFiniteOrNonPositiveAreasAreRefusedNamingTheField)
{
  RecordedSegment s = segmentOfClass(0, 2, 8);
  s.samples[5].f3 = std::numeric_limits<double>::quiet_NaN();
  expectRefused({ s }, { "t = 5: f3:", "not a finite area" });
  s = segmentOfClass(0, 2, 8);
  s.samples[1].f3_reference = -1.0;
  expectRefused({ s }, { "t = 1: f3_reference:" });
}

TEST_F(RetrainingTest, ReferenceOfAnotherLibraryIsRefused)
{
  RecordedSegment s = segmentOfClass(0, 2, 8);
  s.samples[3].f3_reference += 1.0;
  expectRefused({ s }, { "t = 3: f3_reference", "recorded against another library" });
}

TEST_F(RetrainingTest, ClassOutsideTheLibraryIsRefused)
{
  RecordedSegment s = segmentOfClass(0, 2, 8);
  s.trajectory_class = 2;
  for (TrajectorySample& r : s.samples)
    r.trajectory_class = 2;
  expectRefused({ s }, { "class 2", "trajectory_class: 2, but the trajectory library has 2 classes" });
}

TEST_F(RetrainingTest, SegmentMixingTrialsIsRefused)
{
  RecordedSegment s = segmentOfClass(0, 2, 8);
  s.samples[6].trial = 3;
  expectRefused({ s }, { "sample 6 (t = 6) is of trial 3" });
}

TEST_F(RetrainingTest, TableOfAnotherLibraryIsRefused)
{
  const FmfnnSet one({ initial->deltaF3Keys()[0] }, { initial->network(0) });
  EXPECT_THROW(requireMatchingClasses(one, *library, "t.yaml and l.yaml"), std::invalid_argument);
  const FmfnnSet shifted({ initial->deltaF3Keys()[0], initial->deltaF3Keys()[1] + 1.0 },
                         { initial->network(0), initial->network(1) });
  try
  {
    requireMatchingClasses(shifted, *library, "t.yaml and l.yaml");
    FAIL() << "accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("network 1 has delta_f3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(retrainOpenLoop(shifted, *library, { segmentOfClass(0, 1, 8) }, learning), std::invalid_argument);
}

TEST_F(RetrainingTest, InvalidLearningParametersAreRefused)
{
  learning.eta = 0.0;
  EXPECT_THROW(retrainOpenLoop(*initial, *library, { segmentOfClass(0, 1, 8) }, learning), std::invalid_argument);
}

TEST_F(RetrainingTest, LearningParametersAndLayoutRecordedWithATableAreReadBack)
{
  FmfnnLayout layout;
  layout.rule_count = 9;
  layout.spacing_ratio = 0.7;
  io::Provenance provenance;
  recordTraining(layout, 0.8, learning, 12, &provenance);
  const LearningParameters read = recordedLearningParameters(provenance, LearningParameters{}, "t.yaml");
  EXPECT_EQ(read.rule, learning.rule);
  EXPECT_EQ(read.eta, learning.eta);
  EXPECT_EQ(read.credit_delay, learning.credit_delay);
  const FmfnnLayout read_layout = recordedLayout(provenance, FmfnnLayout{}, "t.yaml");
  EXPECT_EQ(read_layout.rule_count, 9u);
  EXPECT_EQ(read_layout.spacing_ratio, 0.7);
  EXPECT_EQ(recordedSlope(provenance, 1.0, "t.yaml"), 0.8);

  const io::Provenance none;
  EXPECT_EQ(recordedLearningParameters(none, learning, "t.yaml").eta, learning.eta);
  EXPECT_EQ(recordedSlope(none, 1.5, "t.yaml"), 1.5);

  // Each refusal names the file, the field and the text.
  const auto refusal = [&] {
    try
    {
      recordedLearningParameters(provenance, LearningParameters{}, "t.yaml");
    }
    catch (const std::invalid_argument& e)
    {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  provenance.parameters["eta"] = "fast";
  EXPECT_EQ(refusal(), "t.yaml: provenance.parameters.eta: 'fast' is not a finite number");
  provenance.parameters["eta"] = "1e-6";
  provenance.parameters["credit_delay"] = "-1";
  EXPECT_EQ(refusal(), "t.yaml: provenance.parameters.credit_delay: '-1' is not a count");
  provenance.parameters["credit_delay"] = "2";
  provenance.parameters["learning_rule"] = "gradient";
  EXPECT_EQ(refusal(),
            "t.yaml: provenance.parameters.learning_rule: 'gradient' is not printed, paper_sign or membership_weighted");
}

TEST_F(RetrainingTest, StartsRecordedInAProvenanceAreReadBackExactly)
{
  const std::vector<Eigen::Vector3d> starts = { { 0.13, 0.558, 0.108 }, { 0.1 / 3.0, -0.2, 1e-9 } };
  io::Provenance provenance;
  recordStarts(starts, &provenance);
  const std::vector<std::optional<Eigen::Vector3d>> read = recordedStarts(provenance, 3, "lib.yaml");
  ASSERT_EQ(read.size(), 3u);
  EXPECT_EQ(*read[0], starts[0]);
  EXPECT_EQ(*read[1], starts[1]);
  EXPECT_FALSE(read[2]);
  for (const char* bad : { "1,2", "1,2,3,", "1,x,3", "1,2,3,4", "" })
  {
    provenance.parameters["start_1"] = bad;
    EXPECT_THROW(recordedStarts(provenance, 2, "lib.yaml"), std::invalid_argument) << bad;
  }
}

// Issue 26, item 6: the rig a table records (robot, square, camera) reads back exactly, over
// random rigs; a table that records none is the paper's (what the shipped tables were made on).
TEST(RecordingRig, ARecordedRigReadsBackExactlyAndNoneIsThePapers)
{
  std::mt19937_64 random(26);
  std::uniform_real_distribution<double> focal(100.0, 3000.0), centre(-50.0, 2000.0), side(1e-3, 0.5);
  for (int i = 0; i < 200; ++i)
  {
    RecordingRig rig;
    rig.robot = i % 2 ? "scara" : "free_camera";
    rig.object_side = side(random);
    rig.camera.fx = focal(random);
    rig.camera.fy = focal(random);
    rig.camera.cx = centre(random);
    rig.camera.cy = centre(random);
    rig.camera.width = 1 + int(random() % 4000);
    rig.camera.height = 1 + int(random() % 4000);
    io::Provenance provenance;
    recordRig(rig, &provenance);
    const RecordingRig back = recordedRig(provenance, "t.yaml");
    EXPECT_EQ(back.robot, rig.robot);
    EXPECT_EQ(back.object_side, rig.object_side);
    EXPECT_EQ(back.camera, rig.camera);
  }
  const RecordingRig none = recordedRig(io::Provenance{}, "old.yaml");
  const RecordingRig paper = paperRig();
  EXPECT_EQ(none.robot, "scara");
  EXPECT_EQ(none.object_side, 0.04);
  EXPECT_EQ(none.camera, paper.camera);
  EXPECT_NEAR(paper.camera.fx, 750.0, 1e-9);
}

TEST(RecordingRig, AnInvalidOrPartialRecordIsRefusedNamingTheField)
{
  const auto refuses = [](const std::string& key, const std::string& value, const std::string& field) {
    io::Provenance provenance;
    recordRig(paperRig(), &provenance);
    if (value.empty())
      provenance.parameters.erase(key);
    else
      provenance.parameters[key] = value;
    try
    {
      recordedRig(provenance, "t.yaml");
      ADD_FAILURE() << key << " = '" << value << "' accepted";
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find("t.yaml: provenance.parameters" + field), std::string::npos) << e.what();
    }
  };
  refuses("robot", "puma", ".robot");
  refuses("object_side", "-0.04", ".object_side");
  refuses("object_side", "nan", ".object_side");
  refuses("object_side", "4 cm", ".object_side");
  refuses("camera_fx", "", ".camera_fx");  // a partial camera
  refuses("camera_fy", "0", " (the camera the file was made with): fy");  // not a camera
}

// A recording is refused exactly when its robot, its square (beyond a relative 1e-6) or its
// features' camera differs from the table's; a part it does not record is not checked.
TEST(RecordingRig, ARecordingOfAnotherRobotSquareOrCameraIsRefusedNamingBoth)
{
  const RecordingRig table = paperRig();
  RecordedRig same{ "run.bag", std::string("scara"), 0.04 * (1.0 + 1e-9), "topic rig_description", table.camera,
                    "topic features" };
  EXPECT_NO_THROW(requireSameRig(same, table, "fmfnn.yaml"));
  EXPECT_NO_THROW(requireSameRig(RecordedRig{ "real.bag", std::nullopt, std::nullopt, "", std::nullopt, "" }, table,
                                 "fmfnn.yaml"));
  const auto refused = [&](RecordedRig r, const std::vector<std::string>& parts) {
    try
    {
      requireSameRig(r, table, "fmfnn.yaml");
      ADD_FAILURE() << "accepted";
    }
    catch (const std::runtime_error& e)
    {
      for (const std::string& part : parts)
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << part << " not in: " << e.what();
    }
  };
  RecordedRig free = same;
  free.robot = "free_camera";
  refused(free, { "run.bag", "free_camera", "field robot", "fmfnn.yaml", "scara" });
  std::mt19937_64 random(8);
  std::uniform_real_distribution<double> factor(-0.3, 0.3);
  for (int i = 0; i < 100; ++i)
  {
    const double f = factor(random);
    if (std::abs(f) < 1e-5)
      continue;
    RecordedRig bigger = same;
    bigger.object_side = 0.04 * (1.0 + f);
    refused(bigger, { "run.bag", "field object_side", "fmfnn.yaml", "0.04 m" });
    RecordedRig other_camera = same;
    (i % 4 == 0 ? other_camera.camera->fx : i % 4 == 1 ? other_camera.camera->fy
                                        : i % 4 == 2 ? other_camera.camera->cx
                                                     : other_camera.camera->cy) *= 1.0 + f;
    refused(other_camera, { "run.bag", "topic features, fields fx, fy, cx, cy", "fmfnn.yaml" });
  }
  // Unknown parts are said so.
  EXPECT_NE(describeRigCheck(RecordedRig{ "real.bag", std::nullopt, std::nullopt, "", table.camera, "topic features" })
                .find("not recorded, so not checked: robot, square"),
            std::string::npos);
}

}  // namespace
}  // namespace learning
}  // namespace fuzzy_visual_servo
