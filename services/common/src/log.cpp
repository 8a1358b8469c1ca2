#include "echelon/common/log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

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

}  // namespace echelon::log
