#include "echelon/common/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace echelon::checkpoint {

namespace {

constexpr const char* kMagic = "echelon-checkpoint 1";

std::uint64_t fnv1a(const char* data, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i)
    h = (h ^ static_cast<unsigned char>(data[i])) * 1099511628211ull;
  return h;
}

void put(std::string& out, double v) {
  char b[40];
  std::snprintf(b, sizeof b, " %a", v);
  out += b;
}
void put(std::string& out, std::uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, " %" PRIu64, v);
  out += b;
}

// Reads whitespace-separated fields; any failure marks the whole read bad.
class Fields {
 public:
  explicit Fields(const std::string& line) : in_(line) {}
  double real() {
    std::string w;
    if (!(in_ >> w)) return fail();
    char* end = nullptr;
    const double v = std::strtod(w.c_str(), &end);
    if (*end != '\0') return fail();
    return v;
  }
  std::uint64_t whole() {
    std::string w;
    if (!(in_ >> w) || w.empty() || w[0] == '-') return static_cast<std::uint64_t>(fail());
    char* end = nullptr;
    const unsigned long long v = std::strtoull(w.c_str(), &end, 10);
    if (*end != '\0') return static_cast<std::uint64_t>(fail());
    return v;
  }
  // The rest of the line after one space and a '=' (a name that may hold spaces, or nothing).
  std::string rest() {
    std::string r;
    std::getline(in_, r);
    if (r.size() < 2 || r[0] != ' ' || r[1] != '=') fail();
    return r.size() < 2 ? std::string() : r.substr(2);
  }
  bool ok() const { return ok_; }

 private:
  double fail() {
    ok_ = false;
    return 0.0;
  }
  std::istringstream in_;
  bool ok_ = true;
};

}  // namespace

std::string encode(const experiment::Fleet::Checkpoint& c) {
  std::string out;
  encode(c, out);
  return out;
}

void encode(const experiment::Fleet::Checkpoint& c, std::string& out) {
  out.assign(kMagic);
  out += "\ntick";
  put(out, c.tick);
  out += "\ntime";
  put(out, c.world.time_s);
  out += "\nrobots";
  put(out, static_cast<std::uint64_t>(c.drivers.size()));
  for (std::size_t i = 0; i < c.drivers.size(); ++i) {
    const auto& s = c.world.states[i];
    out += "\nrobot";
    for (double v :
         {s.x0_m, s.y0_m, s.phi_rad, s.theta_l_rad, s.theta_r_rad, s.wl_radps, s.wr_radps,
          c.world.commands[i].left_nm, c.world.commands[i].right_nm, c.world.previous[i].left_nm,
          c.world.previous[i].right_nm, c.world.rates[i].left_radps, c.world.rates[i].right_radps,
          c.drivers[i].silent_s})
      put(out, v);
    for (std::uint64_t v :
         {c.world.counters[i].accepted, c.world.counters[i].saturated, c.world.counters[i].refused,
          static_cast<std::uint64_t>(c.drivers[i].braking)})
      put(out, v);
  }
  out += "\nsupervisor";
  put(out, static_cast<std::uint64_t>(c.supervisor.next_epoch));
  put(out, static_cast<std::uint64_t>(c.supervisor.lost.size()));
  for (auto id : c.supervisor.lost) put(out, static_cast<std::uint64_t>(id));
  put(out, static_cast<std::uint64_t>(c.supervisor.returned.size()));
  for (auto id : c.supervisor.returned) put(out, static_cast<std::uint64_t>(id));
  out += "\nplans";
  put(out, static_cast<std::uint64_t>(c.plans.size()));
  for (const auto& p : c.plans) {
    // The shape's name last on its line: it may hold anything but a line break.
    out += "\nplan";
    put(out, static_cast<std::uint64_t>(p.epoch));
    put(out, static_cast<std::uint64_t>(p.leader_id));
    put(out, p.switch_time_s);
    put(out, p.path_delay_s);
    put(out, p.path_offset_m);
    put(out, static_cast<std::uint64_t>(p.assignments.size()));
    for (const auto& a : p.assignments) {
      put(out, static_cast<std::uint64_t>(a.follower_id));
      put(out, static_cast<std::uint64_t>(a.reference_id));
      put(out, a.offset.distance_m);
      put(out, a.offset.angle_rad);
    }
    std::string shape = p.shape;
    for (char& ch : shape)
      if (ch == '\n' || ch == '\r') ch = ' ';
    out += " =" + shape;
  }
  out += "\n";
  char sum[40];
  std::snprintf(sum, sizeof sum, "end %016" PRIx64 "\n", fnv1a(out.data(), out.size()));
  out += sum;
}

std::optional<experiment::Fleet::Checkpoint> decode(const std::string& text) {
  const auto end = text.find("\nend ");
  if (end == std::string::npos || text.compare(0, std::strlen(kMagic), kMagic) != 0)
    return std::nullopt;
  const std::size_t body = end + 1;
  char want[40];
  std::snprintf(want, sizeof want, "end %016" PRIx64, fnv1a(text.data(), body));
  if (text.compare(body, std::strlen(want), want) != 0) return std::nullopt;

  std::istringstream lines(text.substr(0, body));
  std::string line;
  std::getline(lines, line);  // magic
  experiment::Fleet::Checkpoint c;
  bool ok = true;
  auto next = [&](const char* key) -> Fields {
    if (!std::getline(lines, line) || line.compare(0, std::strlen(key), key) != 0) ok = false;
    return Fields(ok ? line.substr(std::strlen(key)) : std::string());
  };
  {
    Fields f = next("tick");
    c.tick = f.whole();
    ok = ok && f.ok();
  }
  {
    Fields f = next("time");
    c.world.time_s = f.real();
    ok = ok && f.ok();
  }
  Fields rf = next("robots");
  const std::uint64_t n = rf.whole();
  ok = ok && rf.ok() && n <= 4096;
  for (std::uint64_t i = 0; ok && i < n; ++i) {
    Fields f = next("robot");
    sim::RobotState s;
    s.x0_m = f.real(), s.y0_m = f.real(), s.phi_rad = f.real(), s.theta_l_rad = f.real();
    s.theta_r_rad = f.real(), s.wl_radps = f.real(), s.wr_radps = f.real();
    c.world.states.push_back(s);
    c.world.commands.push_back({f.real(), f.real()});
    c.world.previous.push_back({f.real(), f.real()});
    c.world.rates.push_back({f.real(), f.real()});
    sim::MotorDriver::State d;
    d.silent_s = f.real();
    sim::CommandCounters k;
    k.accepted = f.whole(), k.saturated = f.whole(), k.refused = f.whole();
    d.braking = f.whole() != 0;
    c.world.counters.push_back(k);
    c.drivers.push_back(d);
    ok = ok && f.ok();
  }
  {
    Fields f = next("supervisor");
    c.supervisor.next_epoch = static_cast<std::uint32_t>(f.whole());
    for (std::uint64_t k = f.whole(); f.ok() && k > 0 && k < 4096; --k)
      c.supervisor.lost.insert(static_cast<std::uint32_t>(f.whole()));
    for (std::uint64_t k = f.whole(); f.ok() && k > 0 && k < 4096; --k)
      c.supervisor.returned.insert(static_cast<std::uint32_t>(f.whole()));
    ok = ok && f.ok();
  }
  Fields pf = next("plans");
  const std::uint64_t plans = pf.whole();
  ok = ok && pf.ok() && plans < (1u << 20);
  for (std::uint64_t i = 0; ok && i < plans; ++i) {
    Fields f = next("plan");
    formation::Plan p;
    p.epoch = static_cast<std::uint32_t>(f.whole());
    p.leader_id = static_cast<std::uint32_t>(f.whole());
    p.switch_time_s = f.real();
    p.path_delay_s = f.real();
    p.path_offset_m = f.real();
    for (std::uint64_t k = f.whole(); f.ok() && k > 0 && k < 4096; --k) {
      formation::Assignment a;
      a.follower_id = static_cast<std::uint32_t>(f.whole());
      a.reference_id = static_cast<std::uint32_t>(f.whole());
      a.offset.distance_m = f.real();
      a.offset.angle_rad = f.real();
      p.assignments.push_back(a);
    }
    p.shape = f.rest();
    ok = ok && f.ok();
    c.plans.push_back(std::move(p));
  }
  if (!ok) return std::nullopt;
  return c;
}

Writer::Writer(const std::string& dir) {
  std::filesystem::create_directories(dir);
  for (int s = 0; s < 2; ++s) {
    const std::string path =
        (std::filesystem::path(dir) / ("checkpoint." + std::to_string(s))).string();
    fd_[s] = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    if (fd_[s] < 0)
      throw std::runtime_error(path + ": cannot write the checkpoint: " + std::strerror(errno));
  }
}

Writer::~Writer() {
  for (int fd : fd_)
    if (fd >= 0) ::close(fd);
}

void Writer::write(const experiment::Fleet::Checkpoint& c) {
  encode(c, buffer_);  // into the same buffer every tick: no allocation once it has grown
  // In place from the start: what an older, longer checkpoint leaves after the end line is
  // never read.
  const int fd = fd_[c.tick % 2];
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n =
        ::pwrite(fd, buffer_.data() + done, buffer_.size() - done, static_cast<off_t>(done));
    if (n <= 0) {
      if (n < 0 && errno == EINTR) continue;
      throw std::runtime_error(std::string("cannot write the checkpoint: ") + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
}

std::optional<experiment::Fleet::Checkpoint> read_newest(const std::string& dir) {
  std::optional<experiment::Fleet::Checkpoint> best;
  for (int s = 0; s < 2; ++s) {
    std::ifstream in(std::filesystem::path(dir) / ("checkpoint." + std::to_string(s)),
                     std::ios::binary);
    if (!in) continue;
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto c = decode(text);
    if (c && (!best || c->tick > best->tick)) best = std::move(c);
  }
  return best;
}

}  // namespace echelon::checkpoint
