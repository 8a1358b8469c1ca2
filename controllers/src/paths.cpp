#include "echelon/controllers/paths.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace echelon::control {

namespace {

constexpr double kStep = 0.01;  // m, spacing of the arc-length table

struct Raw {
  double x, y, heading, curvature;
};

void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("path: " + what);
}

// Dense samples of a parametric curve p(l), l in [0, 1], with analytic first and second
// derivatives (for the heading and the curvature).
template <class F>
std::vector<Raw> parametric(F curve, int n) {
  std::vector<Raw> raw;
  raw.reserve(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) {
    const double l = static_cast<double>(i) / n;
    double x, y, dx, dy, ddx, ddy;
    curve(l, x, y, dx, dy, ddx, ddy);
    const double speed = std::hypot(dx, dy);
    raw.push_back({x, y, std::atan2(dy, dx), (dx * ddy - dy * ddx) / (speed * speed * speed)});
  }
  return raw;
}

void append_line(std::vector<Raw>& raw, double x, double y, double heading, double length) {
  const int n = std::max(1, static_cast<int>(std::ceil(length / kStep)));
  for (int i = raw.empty() ? 0 : 1; i <= n; ++i) {
    const double s = length * i / n;
    raw.push_back({x + s * std::cos(heading), y + s * std::sin(heading), heading, 0.0});
  }
}

void append_arc(std::vector<Raw>& raw, double x, double y, double heading, double radius,
                double turn) {
  // radius > 0 turns left. The centre is at the left (right) normal.
  const double cx = x - radius * std::sin(heading);
  const double cy = y + radius * std::cos(heading);
  const double length = std::abs(radius * turn);
  const int n = std::max(1, static_cast<int>(std::ceil(length / kStep)));
  for (int i = 1; i <= n; ++i) {
    const double h = heading + turn * i / n;
    raw.push_back({cx + radius * std::sin(h), cy - radius * std::cos(h), h, 1.0 / radius});
  }
}

std::vector<Raw> polyline(const GeometrySpec& g) {
  check(!g.points.empty(), "a polyline needs points after its start");
  std::vector<std::pair<double, double>> v = {{g.x_m, g.y_m}};
  v.insert(v.end(), g.points.begin(), g.points.end());
  std::vector<Raw> raw;
  double x = v[0].first, y = v[0].second;
  for (std::size_t i = 1; i < v.size(); ++i) {
    const double hx = v[i].first - v[i - 1].first, hy = v[i].second - v[i - 1].second;
    check(std::hypot(hx, hy) > 0.0, "two polyline points coincide");
    const double heading = std::atan2(hy, hx);
    double end_x = v[i].first, end_y = v[i].second, turn = 0.0, cut = 0.0;
    if (i + 1 < v.size()) {
      const double next = std::atan2(v[i + 1].second - v[i].second, v[i + 1].first - v[i].first);
      turn = std::remainder(next - heading, 2.0 * M_PI);
      cut = std::abs(g.radius_m) * std::tan(0.5 * std::abs(turn));  // tangent length
      end_x -= cut * std::cos(heading);
      end_y -= cut * std::sin(heading);
    }
    const double length = std::hypot(end_x - x, end_y - y);
    check(cut <= std::hypot(hx, hy) + 1e-9, "fillet radius too large for a polyline segment");
    if (raw.empty()) raw.push_back({x, y, heading, 0.0});
    append_line(raw, x, y, heading, length);
    x = end_x, y = end_y;
    if (turn != 0.0 && g.radius_m > 0.0) {
      append_arc(raw, x, y, heading, std::copysign(g.radius_m, turn), turn);
      x = raw.back().x, y = raw.back().y;
    }
  }
  return raw;
}

}  // namespace

ReferencePath::ReferencePath(const GeometrySpec& g, const SpeedProfile& speed) : speed_(speed) {
  check(!speed.knots.empty(), "the speed profile needs at least one (t, v) knot");
  for (std::size_t i = 1; i < speed.knots.size(); ++i)
    check(speed.knots[i].first > speed.knots[i - 1].first, "speed knot times must increase");
  std::vector<Raw> raw;
  using K = GeometrySpec::Kind;
  const double c = std::cos(g.heading_rad), s = std::sin(g.heading_rad);
  auto place = [&](double u, double w, double& x, double& y) {  // local axis -> world
    x = g.x_m + c * u - s * w;
    y = g.y_m + s * u + c * w;
  };
  switch (g.kind) {
    case K::kLine:
      check(g.length_m > 0.0, "a line needs length_m > 0");
      append_line(raw, g.x_m, g.y_m, g.heading_rad, g.length_m);
      break;
    case K::kCircle:
      check(g.radius_m != 0.0, "a circle needs a radius_m (> 0 turns left, < 0 right)");
      raw.push_back({g.x_m, g.y_m, g.heading_rad, 1.0 / g.radius_m});
      append_arc(raw, g.x_m, g.y_m, g.heading_rad, g.radius_m,
                 std::copysign(2.0 * M_PI, g.radius_m));
      periodic_ = true;
      break;
    case K::kLemniscate: {
      check(g.amplitude_m > 0.0, "a lemniscate needs amplitude_m > 0");
      // Gerono's figure eight along the local u axis: u = A sin(2 pi l), w = A sin(4 pi l) / 2,
      // turned so that it leaves its start along heading_rad.
      const double a = g.amplitude_m, tilt = std::atan2(1.0, 1.0);  // start tangent is 45 deg
      const double ct = std::cos(-tilt), st = std::sin(-tilt);
      raw = parametric(
          [&](double l, double& x, double& y, double& dx, double& dy, double& ddx, double& ddy) {
            const double w = 2.0 * M_PI;
            const double u0 = a * std::sin(w * l), w0 = 0.5 * a * std::sin(2.0 * w * l);
            const double du = a * w * std::cos(w * l), dw = a * w * std::cos(2.0 * w * l);
            const double ddu = -a * w * w * std::sin(w * l);
            const double ddw = -2.0 * a * w * w * std::sin(2.0 * w * l);
            auto rot = [&](double p, double q, double& rp, double& rq) {
              rp = ct * p - st * q;
              rq = st * p + ct * q;
            };
            double pu, pw;
            rot(u0, w0, pu, pw);
            place(pu, pw, x, y);
            double ru, rw;
            rot(du, dw, ru, rw);
            dx = c * ru - s * rw, dy = s * ru + c * rw;
            rot(ddu, ddw, ru, rw);
            ddx = c * ru - s * rw, ddy = s * ru + c * rw;
          },
          40000);
      periodic_ = true;
      break;
    }
    case K::kSine: {
      check(g.length_m > 0.0 && g.wavelength_m > 0.0 && g.amplitude_m > 0.0,
            "a sine path needs length_m, wavelength_m and amplitude_m > 0");
      const double k = 2.0 * M_PI / g.wavelength_m, a = g.amplitude_m, len = g.length_m;
      raw = parametric(
          [&](double l, double& x, double& y, double& dx, double& dy, double& ddx, double& ddy) {
            const double u = l * len;
            place(u, a * std::sin(k * u), x, y);
            const double du = len, dw = a * k * std::cos(k * u) * len;
            const double ddw = -a * k * k * std::sin(k * u) * len * len;
            dx = c * du - s * dw, dy = s * du + c * dw;
            ddx = -s * ddw, ddy = c * ddw;
          },
          static_cast<int>(len / kStep) * 4);
      break;
    }
    case K::kPolyline:
      raw = polyline(g);
      break;
  }
  // Unwrap the headings, then resample on a uniform arc-length grid.
  for (std::size_t i = 1; i < raw.size(); ++i)
    raw[i].heading =
        raw[i - 1].heading + std::remainder(raw[i].heading - raw[i - 1].heading, 2.0 * M_PI);
  std::vector<double> arc(raw.size(), 0.0);
  for (std::size_t i = 1; i < raw.size(); ++i)
    arc[i] = arc[i - 1] + std::hypot(raw[i].x - raw[i - 1].x, raw[i].y - raw[i - 1].y);
  const double total = arc.back();
  check(total > 0.0, "the path has zero length");
  const std::size_t n = static_cast<std::size_t>(std::ceil(total / kStep));
  std::size_t j = 0;
  for (std::size_t i = 0; i <= n; ++i) {
    const double si = std::min(total, static_cast<double>(i) * kStep);
    while (j + 2 < arc.size() && arc[j + 1] < si) ++j;
    const double f = arc[j + 1] > arc[j] ? (si - arc[j]) / (arc[j + 1] - arc[j]) : 0.0;
    const Raw& a = raw[j];
    const Raw& b = raw[j + 1];
    s_.push_back(si);
    points_.push_back({a.x + f * (b.x - a.x), a.y + f * (b.y - a.y),
                       a.heading + f * (b.heading - a.heading),
                       a.curvature + f * (b.curvature - a.curvature)});
  }
  // Arc length at each speed knot: the integral of the piecewise-linear speed.
  knot_s_.push_back(0.0);
  for (std::size_t i = 1; i < speed_.knots.size(); ++i) {
    const auto& [t0, v0] = speed_.knots[i - 1];
    const auto& [t1, v1] = speed_.knots[i];
    knot_s_.push_back(knot_s_.back() + 0.5 * (v0 + v1) * (t1 - t0));
  }
}

double ReferencePath::speed(double t) const {
  const auto& k = speed_.knots;
  if (t <= k.front().first) return k.front().second;
  if (t >= k.back().first) return k.back().second;
  const auto hi = std::upper_bound(k.begin(), k.end(), t,
                                   [](double v, const auto& knot) { return v < knot.first; });
  const auto lo = hi - 1;
  return lo->second + (hi->second - lo->second) * (t - lo->first) / (hi->first - lo->first);
}

double ReferencePath::arc_length(double t) const {
  const auto& k = speed_.knots;
  if (t <= k.front().first) return k.front().second * (t - k.front().first);
  if (t >= k.back().first) return knot_s_.back() + k.back().second * (t - k.back().first);
  const auto hi = std::upper_bound(k.begin(), k.end(), t,
                                   [](double v, const auto& knot) { return v < knot.first; });
  const std::size_t i = static_cast<std::size_t>(hi - k.begin()) - 1;
  const double dt = t - k[i].first;
  const double accel = (k[i + 1].second - k[i].second) / (k[i + 1].first - k[i].first);
  return knot_s_[i] + k[i].second * dt + 0.5 * accel * dt * dt;
}

ReferencePath::Point ReferencePath::at(double s) const {
  const double total = s_.back();
  double heading_shift = 0.0;
  if (periodic_) {
    const double laps = std::floor(s / total);
    s -= laps * total;
    heading_shift = laps * (points_.back().heading - points_.front().heading);
  } else if (s < 0.0 || s > total) {  // straight continuation beyond either end
    const Point& e = s < 0.0 ? points_.front() : points_.back();
    const double ds = s < 0.0 ? s : s - total;
    return {e.x + ds * std::cos(e.heading), e.y + ds * std::sin(e.heading), e.heading, 0.0};
  }
  const double pos = s / kStep;
  const std::size_t i = std::min(points_.size() - 2, static_cast<std::size_t>(pos));
  const double f = std::clamp(pos - static_cast<double>(i), 0.0, 1.0);
  const Point& a = points_[i];
  const Point& b = points_[i + 1];
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y),
          a.heading + f * (b.heading - a.heading) + heading_shift,
          a.curvature + f * (b.curvature - a.curvature)};
}

PathSample ReferencePath::sample(double t) const {
  const double s = arc_length(t);
  const double v = speed(t);
  const double h = 1e-3;
  const double a = (speed(t + h) - speed(t - h)) / (2.0 * h);
  const Point p = at(s);
  constexpr double kDs = 0.05;  // curvature slope by central difference over 10 cm
  const double dk = (at(s + kDs).curvature - at(s - kDs).curvature) / (2.0 * kDs);
  return {p.x, p.y, p.heading, v, p.curvature * v, a, dk * v * v + p.curvature * a, s};
}

}  // namespace echelon::control
