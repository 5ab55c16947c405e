// The subcommands of the `cellpotts` executable. Each returns the process exit code and
// throws io::config_error for bad input (exit 2) or io::io_error (exit 4).
#pragma once

#include <exception>
#include <string>
#include <vector>

namespace cellpotts::cli {

/// The message of a command's failure on stderr ("cellpotts: error: …") and its exit code: 2 for
/// bad input, 4 for I/O, 1 else (what `cellpotts` returns; an MPI rank 0 aborts the others with it).
int report_failure(const std::exception& e);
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
