#include "cellpotts/io/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <stdexcept>
#include <string>

namespace cellpotts::io {

void configure_logging(std::string_view level) {
  const auto lvl = spdlog::level::from_str(std::string(level));
  if (lvl == spdlog::level::off && level != "off")
    throw std::invalid_argument("unknown log level '" + std::string(level) +
                                "' (allowed: trace, debug, info, warn, error, off)");
  // Idempotent: a batch on MPI ranks runs many commands in one process.
  auto logger = spdlog::get("cellpotts");
  if (!logger) logger = spdlog::stderr_color_mt("cellpotts");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S] [%^%l%$] %v");
  spdlog::set_level(lvl);
}

}  // namespace cellpotts::io
