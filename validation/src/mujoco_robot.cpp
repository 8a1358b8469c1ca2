#include "echelon/validation/mujoco_robot.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace echelon::validation {

const char* to_string(ContactApproach approach) {
  return approach == ContactApproach::kDirect ? "direct" : "indirect";
}

MujocoOptions MujocoOptions::defaults(ContactApproach approach) {
  return MujocoOptions{
      .timestep_s = 0.0005,
      .wheel_friction = 1.0,
      .caster_offset_m = 0.9,
      .caster_radius_m = 0.05,
      .velocity_servo_gain = 200.0,
      .contact_timeconst_s = 0.002,
      .noslip_iterations = approach == ContactApproach::kDirect ? 20 : 0,
      .approach = approach,
  };
}

std::string robot_mjcf(const sim::RobotParams& p, const MujocoOptions& o, sim::InputMode mode) {
  const double r = p.wheel_radius_m;
  // Plate inertia about its own axes for a uniform 2.0 m x 1.5 m plate of m_c (Table 1's I_c
  // is exactly m_c (2^2 + 1.5^2) / 12); only the vertical one enters the planar dynamics.
  const double ixx = p.platform_mass_kg * 1.5 * 1.5 / 12.0;
  const double iyy = p.platform_mass_kg * 2.0 * 2.0 / 12.0;
  std::ostringstream x;
  x.precision(17);
  x << "<mujoco model=\"echelon_robot\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "  <option timestep=\"" << o.timestep_s << "\" integrator=\"implicit\" cone=\"elliptic\""
    << " noslip_iterations=\"" << o.noslip_iterations << "\" gravity=\"0 0 -9.81\"/>\n"
    << "  <default><geom solref=\"" << o.contact_timeconst_s << " 1\"/></default>\n"
    << "  <worldbody>\n"
    // Wheels are spheres: a point contact with no torsional or rolling friction (condim 3),
    // the ideal wheel of the model. A contact takes the larger condim of its two geoms, so the
    // floor is condim 1 and the caster, also condim 1, slides without friction.
    << "    <geom name=\"floor\" type=\"plane\" size=\"0 0 1\" friction=\"" << o.wheel_friction
    << " 0 0\" condim=\"1\"/>\n"
    << "    <body name=\"chassis\" pos=\"0 0 " << r << "\">\n"
    << "      <freejoint name=\"base\"/>\n"
    << "      <inertial pos=\"" << p.com_offset_m << " 0 0\" mass=\"" << p.platform_mass_kg
    << "\" diaginertia=\"" << ixx << " " << iyy << " " << p.platform_inertia_kgm2 << "\"/>\n"
    << "      <geom name=\"caster\" type=\"sphere\" size=\"" << o.caster_radius_m << "\" pos=\""
    << o.caster_offset_m << " 0 " << (o.caster_radius_m - r) << "\" condim=\"1\" mass=\"0\"/>\n";
  for (const auto& [name, side] : {std::pair{"left", 1.0}, std::pair{"right", -1.0}}) {
    x << "      <body name=\"" << name << "_wheel\" pos=\"0 " << side * p.half_track_m << " 0\">\n"
      << "        <joint name=\"" << name << "\" type=\"hinge\" axis=\"0 1 0\" damping=\""
      << p.wheel_viscous_nms << "\"/>\n"
      << "        <inertial pos=\"0 0 0\" mass=\"" << p.wheel_mass_kg << "\" diaginertia=\""
      << p.wheel_yaw_inertia_kgm2 << " " << p.wheel_spin_inertia_kgm2 << " "
      << p.wheel_yaw_inertia_kgm2 << "\"/>\n"
      << "        <geom type=\"sphere\" size=\"" << r << "\" condim=\"3\" friction=\""
      << o.wheel_friction << " 0 0\" mass=\"0\"/>\n"
      << "      </body>\n";
  }
  x << "    </body>\n  </worldbody>\n  <actuator>\n";
  for (const char* name : {"left", "right"}) {
    if (mode == sim::InputMode::kTorque)
      x << "    <motor name=\"" << name << "\" joint=\"" << name << "\" gear=\"1\"/>\n";
    else
      x << "    <velocity name=\"" << name << "\" joint=\"" << name << "\" kv=\""
        << o.velocity_servo_gain << "\"/>\n";
  }
  x << "  </actuator>\n</mujoco>\n";
  return x.str();
}

struct MujocoRobot::Impl {
  mjModel* model = nullptr;
  mjData* data = nullptr;
  int base_qpos = 0, base_qvel = 0;
  int left_qpos = 0, left_qvel = 0, right_qpos = 0, right_qvel = 0;
  double t0 = 0.0, x0 = 0.0, y0 = 0.0, yaw0 = 0.0;
  double yaw_unwrapped = 0.0, yaw_last = 0.0;
  sim::RobotParams params{};

  double raw_yaw() const {
    const double* q = data->qpos + base_qpos + 3;  // w x y z
    return std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
  }
  void track_yaw() {
    const double y = raw_yaw();
    double delta = y - yaw_last;
    delta -= 2.0 * M_PI * std::round(delta / (2.0 * M_PI));
    yaw_unwrapped += delta;
    yaw_last = y;
  }
};

MujocoRobot::MujocoRobot(const sim::RobotParams& params, const MujocoOptions& options,
                         sim::InputMode mode)
    : impl_(std::make_unique<Impl>()) {
  impl_->params = params;
  const std::string xml = robot_mjcf(params, options, mode);
  // (On the heap: MuJoCo 2.2's mjVFS is about 2 MB of fixed arrays.)
  const auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* file = "echelon_robot.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("mujoco: cannot allocate the virtual model file");
  const int index = mj_findFileVFS(vfs.get(), file);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  impl_->model = mj_loadXML(file, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (impl_->model == nullptr) throw std::runtime_error(std::string("mujoco: ") + error);
  impl_->data = mj_makeData(impl_->model);
  auto joint = [&](const char* name, int& qpos, int& qvel) {
    const int id = mj_name2id(impl_->model, mjOBJ_JOINT, name);
    if (id < 0) throw std::runtime_error(std::string("mujoco: no joint ") + name);
    qpos = impl_->model->jnt_qposadr[id];
    qvel = impl_->model->jnt_dofadr[id];
  };
  joint("base", impl_->base_qpos, impl_->base_qvel);
  joint("left", impl_->left_qpos, impl_->left_qvel);
  joint("right", impl_->right_qpos, impl_->right_qvel);
  mj_forward(impl_->model, impl_->data);
}

MujocoRobot::~MujocoRobot() {
  if (impl_->data) mj_deleteData(impl_->data);
  if (impl_->model) mj_deleteModel(impl_->model);
}

void MujocoRobot::settle(double duration_s) {
  impl_->data->ctrl[0] = impl_->data->ctrl[1] = 0.0;
  const double end = impl_->data->time + duration_s;
  while (impl_->data->time < end) mj_step(impl_->model, impl_->data);
  const double* q = impl_->data->qpos + impl_->base_qpos;
  impl_->t0 = impl_->data->time;
  impl_->x0 = q[0];
  impl_->y0 = q[1];
  impl_->yaw0 = impl_->raw_yaw();
  impl_->yaw_last = impl_->yaw0;
  impl_->yaw_unwrapped = impl_->yaw0;
}

void MujocoRobot::start_rolling(double wl, double wr) {
  const double r = impl_->params.wheel_radius_m;
  const double u = 0.5 * r * (wl + wr);
  const double w = 0.5 * r * (wr - wl) / impl_->params.half_track_m;
  const double yaw = impl_->raw_yaw();
  double* v = impl_->data->qvel + impl_->base_qvel;
  v[0] = u * std::cos(yaw);
  v[1] = u * std::sin(yaw);
  v[5] = w;  // free joint angular velocity is in the body frame: yaw about its z
  impl_->data->qvel[impl_->left_qvel] = wl;
  impl_->data->qvel[impl_->right_qvel] = wr;
  set_wheel_speed(wl, wr);
  mj_forward(impl_->model, impl_->data);
}

void MujocoRobot::set_torque(sim::WheelTorque torque) {
  impl_->data->ctrl[0] = torque.left_nm;
  impl_->data->ctrl[1] = torque.right_nm;
}

void MujocoRobot::set_wheel_speed(double wl, double wr) {
  impl_->data->ctrl[0] = wl;
  impl_->data->ctrl[1] = wr;
}

void MujocoRobot::step() {
  mj_step(impl_->model, impl_->data);
  impl_->track_yaw();
}

double MujocoRobot::time_s() const { return impl_->data->time - impl_->t0; }

sim::TrajectorySample MujocoRobot::sample() const {
  const double* q = impl_->data->qpos + impl_->base_qpos;
  // Express the pose in the frame of the settled start pose.
  const double c = std::cos(impl_->yaw0);
  const double s = std::sin(impl_->yaw0);
  const double dx = q[0] - impl_->x0;
  const double dy = q[1] - impl_->y0;
  const double x = c * dx + s * dy;
  const double y = -s * dx + c * dy;
  const double phi = impl_->yaw_unwrapped - impl_->yaw0;
  const double d = impl_->params.com_offset_m;
  return {time_s(),
          x,
          y,
          phi,
          x + d * std::cos(phi),
          y + d * std::sin(phi),
          impl_->data->qvel[impl_->left_qvel],
          impl_->data->qvel[impl_->right_qvel]};
}

int MujocoRobot::warnings() const {
  int n = 0;
  for (int i = 0; i < mjNWARNING; ++i) n += impl_->data->warning[i].number;
  return n;
}

std::string MujocoRobot::first_warning() const {
  // mjtWarning's order (mjdata.h, MuJoCo 2.2).
  static const char* const kNames[mjNWARNING] = {"inertia",
                                                 "contact buffer full",
                                                 "constraint buffer full",
                                                 "vertex buffer full",
                                                 "bad qpos",
                                                 "bad qvel",
                                                 "bad qacc (NaN or huge)",
                                                 "bad ctrl"};
  for (int i = 0; i < mjNWARNING; ++i)
    if (impl_->data->warning[i].number > 0) return kNames[i];
  return "";
}

sim::OpenLoopResult run_mujoco_open_loop(const sim::RobotParams& params,
                                         const MujocoOptions& options,
                                         const sim::OpenLoopInput& input, double duration_s,
                                         double sample_s) {
  MujocoRobot robot(params, options, input.mode);
  robot.settle(1.0);
  if (input.mode == sim::InputMode::kWheelSpeed)
    robot.start_rolling(input.wheel_rates.left_radps, input.wheel_rates.right_radps);
  const double dt = options.timestep_s;
  const long steps = std::lround(duration_s / dt);
  const long every = std::lround(sample_s / dt);
  sim::OpenLoopResult result;
  result.samples.push_back(robot.sample());
  result.samples.back().t_s = 0.0;
  for (long k = 0; k < steps; ++k) {
    if (input.mode == sim::InputMode::kTorque)
      robot.set_torque(input.torque.at((static_cast<double>(k) + 0.5) * dt));
    robot.step();
    if ((k + 1) % every == 0) {
      result.samples.push_back(robot.sample());
      result.samples.back().t_s = static_cast<double>(k + 1) * dt;
    }
  }
  if (const int n = robot.warnings())
    throw std::runtime_error("mujoco: " + std::to_string(n) + " warning(s) (" +
                             robot.first_warning() + ") in the reference run: not a reference");
  return result;
}

}  // namespace echelon::validation
