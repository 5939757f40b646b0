#include "logging.h"

#include <spdlog/sinks/rotating_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <stdexcept>

namespace pendular::server {

void setup_logging(const std::string& data_dir, const std::string& level) {
  const auto lvl = spdlog::level::from_str(level);
  // from_str maps anything unknown to "off"; only accept "off" when asked for.
  if (lvl == spdlog::level::off && level != "off")
    throw std::invalid_argument("--log-level must be one of trace, debug, info, warn, error, "
                                "critical, off; got '" + level + "'");
  auto to_stderr = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  constexpr std::size_t kMaxFileBytes = 5 * 1024 * 1024;
  constexpr std::size_t kMaxFiles = 3;
  auto to_file = std::make_shared<spdlog::sinks::rotating_file_sink_mt>(
      data_dir + "/pendulard.log", kMaxFileBytes, kMaxFiles);
  auto logger = std::make_shared<spdlog::logger>("pendulard", spdlog::sinks_init_list{to_stderr, to_file});
  logger->set_level(lvl);
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");
}

}  // namespace pendular::server
