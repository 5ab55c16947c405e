// Uses the compiled library (logging, progress) through cellpotts::cellpotts.
#include <cellpotts/io/logging.hpp>
#include <cellpotts/io/progress.hpp>
#include <cellpotts/version.hpp>
#include <spdlog/spdlog.h>

int main() {
  cellpotts::io::configure_logging("info");
  spdlog::info("consumer linked against cellpotts {}", cellpotts::version_string);
  cellpotts::io::progress_meter meter(3, "steps");
  for (int i = 1; i <= 3; ++i) meter.update(i);
  meter.finish();
  return 0;
}
