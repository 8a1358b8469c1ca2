#include "echelon/common/log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <sys/resource.h>

#include "echelon/common/error.hpp"

namespace echelon::log {

void init(const std::string& level, const std::string& name) {
  const auto parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off")
    throw InputError("unknown log level '" + level + "'");
  auto logger = spdlog::stderr_color_mt(name);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  logger->set_level(parsed);
  spdlog::set_default_logger(logger);
}

void resources(const std::string& who) {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6;
  };
  info("{}: peak resident memory {:.1f} MB, CPU {:.2f} s", who,
       static_cast<double>(usage.ru_maxrss) / 1024.0,
       seconds(usage.ru_utime) + seconds(usage.ru_stime));
}

}  // namespace echelon::log
