#ifndef FUZZY_VISUAL_SERVO_ESTIMATION_SWEEP_VIEWS_H
#define FUZZY_VISUAL_SERVO_ESTIMATION_SWEEP_VIEWS_H

// The calibration sweeps (§2, §4; calibration.h) as views a robot is driven to and a recording
// holds (issue 24, item 3): which sweep and setting, where the camera and the square are for
// it, the relative pose that checks a recorded view, and the rule tables from recorded views.
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "fuzzy_visual_servo/estimation/calibration.h"

namespace fuzzy_visual_servo
{
namespace estimation
{
enum class SweepKind
{
  Yaw,
  Pitch,
  Range
};
std::string toString(SweepKind kind);
/// "yaw", "pitch" or "range"; nothing for anything else.
std::optional<SweepKind> parseSweepKind(const std::string& text);

/// One view of a sweep: its setting, an angle [rad] (yaw, pitch) or a distance [m] (range).
struct SweepView
{
  SweepKind kind = SweepKind::Yaw;
  double setting = 0.0;
};

/// Every view of the three sweeps, in the order the calibration visits them (yaw, pitch, range;
/// angleSettings(), rangeSettings()); each is seen `frames` times.
std::vector<SweepView> sweepViews(const AngleSweep& yaw, const AngleSweep& pitch, const RangeSweep& range);

/// Unit vector from the square's centre toward a viewer in front of it, for its yaw [rad].
Eigen::Vector3d frontNormal(double object_yaw);
/// Relative yaw about the vertical of the square seen from the camera's optical frame
/// (camera_to_object: the square's pose in the camera frame): the angle its calibration turns it.
double relativeYaw(const Eigen::Matrix3d& camera_to_object);
/// Relative pitch about the camera's x axis, in the order objectPoseInCamera() turns.
double relativePitch(const Eigen::Matrix3d& camera_to_object);

/// Where a robot that holds the camera level (the SCARA) puts it for a view, the square resting
/// at `centre` with yaw `object_yaw`: yaw views carry the camera around the square's vertical
/// axis by -setting at T's distance, looking at the centre (the relative pose of the square turned
/// by +setting in front of a fixed camera, Fig. 5); range views put it on the front normal at the
/// setting's distance; pitch views on the front normal at T's distance, the square turned by
/// the setting about its horizontal axis (a level camera cannot pitch).
struct ViewPlacement
{
  Eigen::Vector3d camera_position = Eigen::Vector3d::Zero();  ///< [m]
  double camera_heading = 0.0;                                 ///< [rad]
  double object_pitch_offset = 0.0;                            ///< the square's pitch on top of its own [rad]
};
ViewPlacement placeView(const SweepView& view, const Eigen::Vector3d& centre, double object_yaw,
                        double target_distance);

/// How far a recorded view's relative pose (camera_to_object: the square in the camera frame)
/// is from the view's: the largest of the relative yaw's and pitch's differences [rad] (the
/// setting for its own sweep, 0 for the other angle), and the depth's [m] (the setting for
/// range views, target_distance for the angle views).
struct ViewError
{
  double angle = 0.0;     ///< [rad]
  double distance = 0.0;  ///< [m]
};
ViewError viewError(const SweepView& view, const Eigen::Isometry3d& camera_to_object, double target_distance);

/// Features recorded at the sweeps' views, each setting possibly many times.
class RecordedViews
{
public:
  void add(const SweepView& view, const features::QuadFeatures& features);
  bool has(SweepKind kind) const;
  std::size_t size() const;
  /// The recorded features of the setting asked, in turn and round again: a FeatureProbe for
  /// calibration.h. It throws std::runtime_error naming the sweep and setting when none was
  /// recorded there (within 1e-9).
  FeatureProbe probe(SweepKind kind) const;

private:
  std::map<SweepKind, std::vector<std::pair<double, std::vector<features::QuadFeatures>>>> views_;
};

/// The three rule tables from recorded views (calibrateYawTable() & co. on RecordedViews'
/// probes); the pitch table is `keep_pitch` when the recording has no pitch sweep and one is
/// given. @throws std::runtime_error naming what is missing.
EstimatorTables calibrateFromViews(const RecordedViews& views, const AngleSweep& yaw, const AngleSweep& pitch,
                                   const RangeSweep& range, const io::Provenance& provenance,
                                   const std::optional<io::RuleTable>& keep_pitch = std::nullopt);

}  // namespace estimation
}  // namespace fuzzy_visual_servo

#endif  // FUZZY_VISUAL_SERVO_ESTIMATION_SWEEP_VIEWS_H
