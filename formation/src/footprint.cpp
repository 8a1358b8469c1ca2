#include "echelon/formation/footprint.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace echelon::formation {

namespace {

struct Point {
  double x, y;
};

std::array<Point, 4> corners(const Footprint& f, double x, double y, double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  const double hl = 0.5 * f.length_m, hw = 0.5 * f.width_m;
  std::array<Point, 4> out;
  const double sx[] = {hl, -hl, -hl, hl}, sy[] = {hw, hw, -hw, -hw};  // counter-clockwise
  for (int k = 0; k < 4; ++k) out[k] = {x + c * sx[k] - s * sy[k], y + s * sx[k] + c * sy[k]};
  return out;
}

double point_segment(Point p, Point a, Point b) {
  const double ux = b.x - a.x, uy = b.y - a.y;
  const double u = std::clamp(((p.x - a.x) * ux + (p.y - a.y) * uy) / (ux * ux + uy * uy), 0.0, 1.0);
  return std::hypot(p.x - a.x - u * ux, p.y - a.y - u * uy);
}

// Whether an edge of `a` separates the two convex outlines (separating axis theorem).
bool separated_by_edge_of(const std::array<Point, 4>& a, const std::array<Point, 4>& b) {
  for (int k = 0; k < 4; ++k) {
    const Point p = a[k], q = a[(k + 1) % 4];
    const double nx = q.y - p.y, ny = p.x - q.x;  // outward normal of a counter-clockwise edge
    bool all_outside = true;
    for (const Point& v : b) all_outside = all_outside && (v.x - p.x) * nx + (v.y - p.y) * ny > 0.0;
    if (all_outside) return true;
  }
  return false;
}

}  // namespace

double footprint_clearance(const Footprint& f, double xa, double ya, double phia, double xb,
                           double yb, double phib) {
  const auto a = corners(f, xa, ya, phia), b = corners(f, xb, yb, phib);
  if (!separated_by_edge_of(a, b) && !separated_by_edge_of(b, a)) return 0.0;
  // Apart: the gap between two convex polygons is reached at a vertex of one of them.
  double gap = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k)
    for (int e = 0; e < 4; ++e) {
      gap = std::min(gap, point_segment(a[k], b[e], b[(e + 1) % 4]));
      gap = std::min(gap, point_segment(b[k], a[e], a[(e + 1) % 4]));
    }
  return gap;
}

}  // namespace echelon::formation
