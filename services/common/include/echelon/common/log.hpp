// The one logging convention: spdlog's default logger, configured once by the CLI.
// Include this from .cpp files only; the cores (simulator/, controllers/, formation/) never log.
#pragma once

#include <spdlog/spdlog.h>

#include <string>

namespace echelon::log {

// "trace", "debug", "info", "warn", "error", "off"; `name` prefixes every line (the service).
void init(const std::string& level, const std::string& name);

// "<who>: peak resident memory M MB, CPU S s" (this process's, so far: at the end of a service;
// bench/security_cost.sh reads it).
void resources(const std::string& who);

using spdlog::debug;
using spdlog::error;
using spdlog::info;
using spdlog::warn;

}  // namespace echelon::log
