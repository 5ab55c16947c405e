// `cellpotts theory`: the optimal interval of the modified Fürth equation.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cellpotts/analysis/theory.hpp"
#include "cellpotts/io/files.hpp"
#include "arguments.hpp"
#include "commands.hpp"

namespace cellpotts::cli {

int theory_command(const std::vector<std::string>& args) {
  if (printed_help(args, "usage: cellpotts theory --S VALUE | cellpotts theory --table\n"
                         "  dtau_opt and alpha_opt of the modified Fürth equation at S (Eq. 12-13), or a table over S.\n"))
    return 0;
  namespace th = analysis::theory;
  if (args.size() == 2 && args[0] == "--S") {
    const double s = parse_number("--S", args[1]);
    if (!(s > 0 && s < 1)) throw io::config_error("--S: " + args[1] + " is outside (0, 1)");
    std::printf("S = %.6g\ndtau_opt = %.6f\nalpha_opt = %.6f\n", s, th::optimal_interval(s), th::optimal_slope(s));
    std::printf("(power laws of the paper: dtau_opt = %.6f, alpha_opt = %.6f; small-S limits: %.6f, %.6f)\n",
                th::power_law_interval(s), th::power_law_slope(s), th::small_s_interval(s), th::small_s_slope(s));
    return 0;
  }
  if (args.size() == 1 && args[0] == "--table") {
    std::printf("%-10s %-12s %-12s %-12s %-12s %-12s %-12s\n", "S", "dtau_opt", "alpha_opt", "power_tau", "power_alpha",
                "sqrt(6S)", "2-1.633sqrtS");
    for (int e = -80; e <= -1; e += 4) {
      const double s = std::pow(10.0, e / 10.0);
      std::printf("%-10.3g %-12.6g %-12.6f %-12.6g %-12.6f %-12.6g %-12.6f\n", s, th::optimal_interval(s), th::optimal_slope(s),
                  th::power_law_interval(s), th::power_law_slope(s), th::small_s_interval(s), th::small_s_slope(s));
    }
    for (double s : {0.2, 0.3, 0.5, 0.7, 0.9})
      std::printf("%-10.3g %-12.6g %-12.6f %-12.6g %-12.6f %-12.6g %-12.6f\n", s, th::optimal_interval(s), th::optimal_slope(s),
                  th::power_law_interval(s), th::power_law_slope(s), th::small_s_interval(s), th::small_s_slope(s));
    return 0;
  }
  throw io::config_error("usage: cellpotts theory --S VALUE | cellpotts theory --table");
}

}  // namespace cellpotts::cli
