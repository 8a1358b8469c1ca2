// Robot outlines and the gap between two of them (collision checks of runs and of planned
// formation transitions).
#pragma once

namespace echelon::formation {

// A robot's outline for collision checks: a rectangle centred on the axle midpoint p0, its
// length along the heading.
struct Footprint {
  double length_m = 2.0;
  double width_m = 1.5;
};

// The gap between two robots' outlines at poses (x, y, phi); 0 when they overlap.
double footprint_clearance(const Footprint& f, double xa, double ya, double phia, double xb,
                           double yb, double phib);

}  // namespace echelon::formation
