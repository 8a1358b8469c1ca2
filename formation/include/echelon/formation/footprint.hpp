// Robot outlines and the gap between two of them (collision checks of runs and of planned
// formation transitions).
#pragma once

namespace echelon::formation {

// A robot's outline for collision checks: a rectangle centred on the axle midpoint p0, its
// length along the heading.
struct Footprint {
  double length_m = 2.0;
  double width_m = 1.5;
  // Its keys in the robot model, as footprint_length_m and footprint_width_m.
  template <class Fields>
  void fields(Fields& f) {
    f.positive("footprint_length_m", length_m);
    f.positive("footprint_width_m", width_m);
  }
};

// The gap between two robots' outlines at poses (x, y, phi); 0 when they overlap.
double footprint_clearance(const Footprint& f, double xa, double ya, double phia, double xb,
                           double yb, double phib);

// An outline placed at a pose (its corners counter-clockwise), for checks that compare one
// pose with many: placed once, compared without trigonometry.
struct Outline {
  double x[4], y[4];
};
Outline place(const Footprint& f, double x, double y, double phi);
double outline_clearance(const Outline& a, const Outline& b);

}  // namespace echelon::formation
