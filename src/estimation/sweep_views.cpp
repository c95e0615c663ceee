#include "fuzzy_visual_servo/estimation/sweep_views.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace fuzzy_visual_servo
{
namespace estimation
{
std::string toString(SweepKind kind)
{
  switch (kind)
  {
    case SweepKind::Yaw:
      return "yaw";
    case SweepKind::Pitch:
      return "pitch";
    case SweepKind::Range:
      return "range";
  }
  return "?";
}

std::optional<SweepKind> parseSweepKind(const std::string& text)
{
  for (const SweepKind k : { SweepKind::Yaw, SweepKind::Pitch, SweepKind::Range })
    if (text == toString(k))
      return k;
  return std::nullopt;
}

std::vector<SweepView> sweepViews(const AngleSweep& yaw, const AngleSweep& pitch, const RangeSweep& range)
{
  std::vector<SweepView> views;
  for (const double a : angleSettings(yaw))
    views.push_back({ SweepKind::Yaw, a });
  for (const double a : angleSettings(pitch))
    views.push_back({ SweepKind::Pitch, a });
  for (const double d : rangeSettings(range))
    views.push_back({ SweepKind::Range, d });
  return views;
}

Eigen::Vector3d frontNormal(double object_yaw)
{
  return Eigen::Vector3d(-std::cos(object_yaw), -std::sin(object_yaw), 0.0);
}

double relativeYaw(const Eigen::Matrix3d& camera_to_object)
{
  // The object frame is an optical frame rotated about the camera's -y (up) axis by this angle.
  return std::atan2(-camera_to_object(0, 2), camera_to_object(2, 2));
}

double relativePitch(const Eigen::Matrix3d& camera_to_object)
{
  // R = Ry(-beta) Rx(alpha) Rz(gamma) has R(1, 2) = -sin alpha whatever beta and gamma.
  return std::asin(std::clamp(-camera_to_object(1, 2), -1.0, 1.0));
}

ViewPlacement placeView(const SweepView& view, const Eigen::Vector3d& centre, double object_yaw,
                        double target_distance)
{
  ViewPlacement p;
  const double heading = view.kind == SweepKind::Yaw ? object_yaw - view.setting : object_yaw;
  const double distance = view.kind == SweepKind::Range ? view.setting : target_distance;
  p.camera_position = centre + distance * frontNormal(heading);
  p.camera_heading = heading;
  p.object_pitch_offset = view.kind == SweepKind::Pitch ? view.setting : 0.0;
  return p;
}

ViewError viewError(const SweepView& view, const Eigen::Isometry3d& camera_to_object, double target_distance)
{
  const double yaw = view.kind == SweepKind::Yaw ? view.setting : 0.0;
  const double pitch = view.kind == SweepKind::Pitch ? view.setting : 0.0;
  const double depth = view.kind == SweepKind::Range ? view.setting : target_distance;
  ViewError e;
  e.angle = std::max(std::abs(relativeYaw(camera_to_object.linear()) - yaw),
                     std::abs(relativePitch(camera_to_object.linear()) - pitch));
  e.distance = std::abs(camera_to_object.translation().z() - depth);
  return e;
}

void RecordedViews::add(const SweepView& view, const features::QuadFeatures& f)
{
  auto& settings = views_[view.kind];
  for (auto& [setting, recorded] : settings)
    if (std::abs(setting - view.setting) <= 1e-9)
    {
      recorded.push_back(f);
      return;
    }
  settings.push_back({ view.setting, { f } });
}

bool RecordedViews::has(SweepKind kind) const
{
  return views_.count(kind) > 0;
}

std::size_t RecordedViews::size() const
{
  std::size_t n = 0;
  for (const auto& [kind, settings] : views_)
    for (const auto& [setting, recorded] : settings)
      n += recorded.size();
  return n;
}

FeatureProbe RecordedViews::probe(SweepKind kind) const
{
  const auto it = views_.find(kind);
  const auto* settings = it == views_.end() ? nullptr : &it->second;
  auto next = std::make_shared<std::map<double, std::size_t>>();
  return [settings, kind, next](double setting) {
    if (settings)
      for (const auto& [s, recorded] : *settings)
        if (std::abs(s - setting) <= 1e-9)
          return recorded[(*next)[s]++ % recorded.size()];
    throw std::runtime_error("the recording has no " + toString(kind) + " view at " + std::to_string(setting) +
                             (kind == SweepKind::Range ? " m" : " rad") + ": record the sweep with these settings");
  };
}

EstimatorTables calibrateFromViews(const RecordedViews& views, const AngleSweep& yaw, const AngleSweep& pitch,
                                   const RangeSweep& range, const io::Provenance& provenance,
                                   const std::optional<io::RuleTable>& keep_pitch)
{
  io::RuleTable yaw_table = calibrateYawTable(views.probe(SweepKind::Yaw), yaw, provenance);
  io::RuleTable pitch_table = !views.has(SweepKind::Pitch) && keep_pitch
                                  ? *keep_pitch
                                  : calibratePitchTable(views.probe(SweepKind::Pitch), pitch, provenance);
  io::RuleTable range_table = calibrateRangeTable(views.probe(SweepKind::Range), range, provenance);
  return EstimatorTables{ std::move(yaw_table), std::move(pitch_table), std::move(range_table) };
}

}  // namespace estimation
}  // namespace fuzzy_visual_servo
