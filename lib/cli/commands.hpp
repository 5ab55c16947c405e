// The subcommands of the `cellpotts` executable. Each returns the process exit code and
// throws io::config_error for bad input (exit 2) or io::io_error (exit 4).
#pragma once

#include <string>
#include <vector>

namespace cellpotts::cli {

int run_command(const std::vector<std::string>& args);
int analyze_command(const std::vector<std::string>& args);
int theory_command(const std::vector<std::string>& args);
int compare_command(const std::vector<std::string>& args);
int batch_command(const std::vector<std::string>& args);
/// `cellpotts run` of a tissue model file (a TOML model or CompuCell3D XML, or the --resume of
/// such a run); other kinds of model: model_kinds.hpp.
int model_run_command(const std::vector<std::string>& args);
[[nodiscard]] const char* model_run_usage();
int convert_command(const std::vector<std::string>& args);

}  // namespace cellpotts::cli
