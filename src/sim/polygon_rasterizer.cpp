#include "fuzzy_visual_servo/sim/polygon_rasterizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace fuzzy_visual_servo
{
namespace sim
{
namespace
{
struct Point
{
  double x;
  double y;
};

using Polygon = std::vector<Point>;

enum class Axis
{
  X,
  Y
};

inline double coordinate(const Point& p, Axis axis)
{
  return axis == Axis::X ? p.x : p.y;
}

/// One Sutherland–Hodgman pass against the axis-aligned half-plane
/// keep_greater ? coordinate >= bound : coordinate <= bound.
void clipHalfPlane(const Polygon& in, Axis axis, double bound, bool keep_greater, Polygon& out)
{
  out.clear();
  const std::size_t n = in.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    const Point& a = in[i];
    const Point& b = in[(i + 1) % n];
    const double da = keep_greater ? coordinate(a, axis) - bound : bound - coordinate(a, axis);
    const double db = keep_greater ? coordinate(b, axis) - bound : bound - coordinate(b, axis);
    if (da >= 0.0)
      out.push_back(a);
    if ((da >= 0.0) != (db >= 0.0))
    {
      const double t = da / (da - db);
      Point p{ a.x + t * (b.x - a.x), a.y + t * (b.y - a.y) };
      // Pin the clipped coordinate so that neighbouring pixels share the cut exactly.
      if (axis == Axis::X)
        p.x = bound;
      else
        p.y = bound;
      out.push_back(p);
    }
  }
}

void clipSlab(const Polygon& in, Axis axis, double low, double high, Polygon& scratch, Polygon& out)
{
  clipHalfPlane(in, axis, low, true, scratch);
  clipHalfPlane(scratch, axis, high, false, out);
}

/// Shoelace area relative to the first vertex, which keeps the products small for polygons far
/// from the origin.
double area(const Polygon& polygon)
{
  const std::size_t n = polygon.size();
  if (n < 3)
    return 0.0;
  const Point& o = polygon[0];
  double twice = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i)
  {
    const double ax = polygon[i].x - o.x;
    const double ay = polygon[i].y - o.y;
    const double bx = polygon[i + 1].x - o.x;
    const double by = polygon[i + 1].y - o.y;
    twice += ax * by - bx * ay;
  }
  return 0.5 * std::fabs(twice);
}

/// x-interval where the horizontal line at y meets the convex polygon; false when it misses.
bool intervalAt(const Polygon& polygon, double y, double* x_min, double* x_max)
{
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    const Point& a = polygon[i];
    const Point& b = polygon[(i + 1) % n];
    if (y < std::min(a.y, b.y) || y > std::max(a.y, b.y))
      continue;
    if (a.y == b.y)
    {
      lo = std::min({ lo, a.x, b.x });
      hi = std::max({ hi, a.x, b.x });
    }
    else
    {
      const double x = a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  *x_min = lo;
  *x_max = hi;
  return lo <= hi;
}

}  // namespace

double polygonArea(const std::vector<Eigen::Vector2d>& polygon)
{
  Polygon p;
  p.reserve(polygon.size());
  for (const auto& v : polygon)
    p.push_back({ v.x(), v.y() });
  return area(p);
}

void addConvexPolygonCoverage(const std::vector<Eigen::Vector2d>& polygon, float value, cv::Mat& image)
{
  if (image.type() != CV_32FC1)
    throw std::invalid_argument("addConvexPolygonCoverage: image must be CV_32FC1");
  for (const auto& v : polygon)
    if (!std::isfinite(v.x()) || !std::isfinite(v.y()))
      throw std::invalid_argument("addConvexPolygonCoverage: polygon vertex is not finite");
  if (polygon.size() < 3 || image.empty())
    return;

  const int width = image.cols;
  const int height = image.rows;
  Polygon input;
  input.reserve(polygon.size());
  for (const auto& v : polygon)
    input.push_back({ v.x(), v.y() });

  // Every pass adds at most one vertex; reserving once keeps the per-pixel clipping allocation-free.
  const std::size_t capacity = polygon.size() + 16;
  Polygon scratch, clipped, strip, cell;
  scratch.reserve(capacity);
  clipped.reserve(capacity);
  strip.reserve(capacity);
  cell.reserve(capacity);

  Polygon inside_columns;
  inside_columns.reserve(capacity);
  clipSlab(input, Axis::X, -0.5, width - 0.5, scratch, inside_columns);
  clipSlab(inside_columns, Axis::Y, -0.5, height - 0.5, scratch, clipped);
  if (clipped.size() < 3)
    return;

  double y_min = clipped[0].y, y_max = clipped[0].y;
  for (const Point& p : clipped)
  {
    y_min = std::min(y_min, p.y);
    y_max = std::max(y_max, p.y);
  }
  const int v_first = std::max(0, static_cast<int>(std::floor(y_min + 0.5)));
  const int v_last = std::min(height - 1, static_cast<int>(std::floor(y_max + 0.5)));

  for (int v = v_first; v <= v_last; ++v)
  {
    const double top = v - 0.5;
    const double bottom = v + 0.5;
    clipSlab(clipped, Axis::Y, top, bottom, scratch, strip);
    if (strip.size() < 3)
      continue;
    double x_min = strip[0].x, x_max = strip[0].x;
    for (const Point& p : strip)
    {
      x_min = std::min(x_min, p.x);
      x_max = std::max(x_max, p.x);
    }
    const int u_first = std::max(0, static_cast<int>(std::floor(x_min + 0.5)));
    const int u_last = std::min(width - 1, static_cast<int>(std::floor(x_max + 0.5)));

    // Between the strip's top and bottom chords the convex polygon spans the full pixel height,
    // so those pixels are fully covered and need no clipping.
    int full_first = u_last + 1;
    int full_last = u_last;
    double t0, t1, b0, b1;
    if (intervalAt(clipped, top, &t0, &t1) && intervalAt(clipped, bottom, &b0, &b1))
    {
      const double a = std::max(t0, b0);
      const double b = std::min(t1, b1);
      full_first = static_cast<int>(std::ceil(a + 0.5));
      full_last = static_cast<int>(std::floor(b - 0.5));
    }

    float* row = image.ptr<float>(v);
    const auto add_partial = [&](int from, int to) {
      for (int u = from; u <= to; ++u)
      {
        clipSlab(strip, Axis::X, u - 0.5, u + 0.5, scratch, cell);
        const double covered = area(cell);
        if (covered > 0.0)
          row[u] += static_cast<float>(value * covered);
      }
    };
    if (full_first > full_last)
    {
      add_partial(u_first, u_last);
      continue;
    }
    add_partial(u_first, full_first - 1);
    for (int u = full_first; u <= full_last; ++u)
      row[u] += value;
    add_partial(full_last + 1, u_last);
  }
}

}  // namespace sim
}  // namespace fuzzy_visual_servo
