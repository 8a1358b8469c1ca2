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

double point_segment(Point p, Point a, Point b) {
  const double ux = b.x - a.x, uy = b.y - a.y;
  const double u =
      std::clamp(((p.x - a.x) * ux + (p.y - a.y) * uy) / (ux * ux + uy * uy), 0.0, 1.0);
  return std::hypot(p.x - a.x - u * ux, p.y - a.y - u * uy);
}

// Whether an edge of `a` separates the two convex outlines (separating axis theorem).
bool separated_by_edge_of(const Outline& a, const Outline& b) {
  for (int k = 0; k < 4; ++k) {
    const int n = (k + 1) % 4;
    const double nx = a.y[n] - a.y[k], ny = a.x[k] - a.x[n];  // outward normal of a ccw edge
    bool all_outside = true;
    for (int v = 0; v < 4; ++v)
      all_outside = all_outside && (b.x[v] - a.x[k]) * nx + (b.y[v] - a.y[k]) * ny > 0.0;
    if (all_outside) return true;
  }
  return false;
}

}  // namespace

Outline place(const Footprint& f, double x, double y, double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  const double hl = 0.5 * f.length_m, hw = 0.5 * f.width_m;
  const double sx[] = {hl, -hl, -hl, hl}, sy[] = {hw, hw, -hw, -hw};  // counter-clockwise
  Outline out;
  for (int k = 0; k < 4; ++k)
    out.x[k] = x + c * sx[k] - s * sy[k], out.y[k] = y + s * sx[k] + c * sy[k];
  return out;
}

double outline_clearance(const Outline& a, const Outline& b) {
  if (!separated_by_edge_of(a, b) && !separated_by_edge_of(b, a)) return 0.0;
  // Apart: the gap between two convex polygons is reached at a vertex of one of them.
  double gap = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k)
    for (int e = 0; e < 4; ++e) {
      const int n = (e + 1) % 4;
      gap = std::min(gap, point_segment({a.x[k], a.y[k]}, {b.x[e], b.y[e]}, {b.x[n], b.y[n]}));
      gap = std::min(gap, point_segment({b.x[k], b.y[k]}, {a.x[e], a.y[e]}, {a.x[n], a.y[n]}));
    }
  return gap;
}

double footprint_clearance(const Footprint& f, double xa, double ya, double phia, double xb,
                           double yb, double phib) {
  return outline_clearance(place(f, xa, ya, phia), place(f, xb, yb, phib));
}

}  // namespace echelon::formation
