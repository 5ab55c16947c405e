// Logging set-up for drivers. The core never logs; drivers and lib/ use spdlog through here.
#pragma once

#include <string_view>

namespace cellpotts::io {

/// Sets the level of spdlog's default logger ("trace", "debug", "info", "warn", "error",
/// "off"); throws std::invalid_argument naming the value otherwise. Logs go to stderr.
void configure_logging(std::string_view level);

}  // namespace cellpotts::io
