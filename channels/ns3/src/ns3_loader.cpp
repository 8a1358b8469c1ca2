#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>

#include "echelon/channels/ns3_channel.hpp"

namespace echelon::channels {

namespace {

using Abi = std::uint64_t (*)();
using Make = formation::Channel* (*)(const formation::RadioSpec*, const std::vector<std::uint32_t>*,
                                     std::uint64_t, double);

// Loaded once, never unloaded (channels made from it may outlive any caller).
Make load() {
  static std::once_flag once;
  static Make make = nullptr;
  static std::string tried;
  std::call_once(once, [] {
    namespace fs = std::filesystem;
    // The one named, and nothing else; or the one beside the executable (an installed copy),
    // then the build tree's.
    std::vector<std::string> places;
    if (const char* env = std::getenv("ECHELON_NS3_MODULE"); env && *env) {
      places.push_back(env);
    } else {
      char exe[PATH_MAX] = {};
      if (const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1); n > 0)
        places.push_back((fs::path(std::string(exe, static_cast<std::size_t>(n))).parent_path() /
                          "libechelon_ns3.so")
                             .string());
      places.push_back(ECHELON_NS3_MODULE_BUILT);
    }
    for (const auto& place : places) {
      std::error_code ec;
      if (!fs::exists(place, ec)) {
        tried += (tried.empty() ? "" : ", ") + place;
        continue;
      }
      void* module = dlopen(place.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!module) {
        tried += (tried.empty() ? "" : ", ") + place + " (" + dlerror() + ")";
        continue;
      }
      const auto abi = reinterpret_cast<Abi>(dlsym(module, "echelon_ns3_abi"));
      if (!abi || abi() != formation::kChannelAbi) {
        tried += (tried.empty() ? "" : ", ") + place + " (built from another version of echelon)";
        continue;
      }
      make = reinterpret_cast<Make>(dlsym(module, "echelon_make_ns3_channel"));
      if (make) return;
      tried += (tried.empty() ? "" : ", ") + place + " (no echelon_make_ns3_channel)";
    }
  });
  if (!make)
    throw std::runtime_error(
        "network.model ns3: the ns-3 channel module libechelon_ns3.so is "
        "not here (looked in " +
        tried + "; set ECHELON_NS3_MODULE)");
  return make;
}

}  // namespace

formation::ChannelFactory ns3_channel_factory() {
  return [](const formation::RadioSpec& radio, const std::vector<std::uint32_t>& ids,
            std::uint64_t seed, double period_s) {
    return std::unique_ptr<formation::Channel>(load()(&radio, &ids, seed, period_s));
  };
}

}  // namespace echelon::channels
