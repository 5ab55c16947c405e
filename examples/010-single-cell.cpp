// 010 — the paper's cell without its F-actin drive: lattice, interface energy over 32
// neighbours, volume constraints, boundary-set Metropolis sweep. Prints a summary.
//
//   010-single-cell [--radius R] [--mcs N] [--seed S] [--sampler pairs|boundary|uniform]
#include <cellpotts/core/random.hpp>
#include <cellpotts/io/logging.hpp>
#include <cellpotts/io/progress.hpp>
#include <cellpotts/mc/metropolis.hpp>
#include <cellpotts/model/crawling_cell/cell.hpp>
#include <cellpotts/version.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <string_view>

#include "command_line.hpp"

namespace cp = cellpotts;

namespace {

struct options {
  double radius = 15.0;
  std::uint64_t mcs = 2000;
  std::uint64_t seed = 1;
  std::string sampler = "pairs";
};

/// The options, or nothing when the program should stop (--help, a bad command line: `code`).
std::optional<options> parse(int argc, char** argv, int& code) {
  options o;
  example::command_line cl("010-single-cell", "the paper's cell, contact and volume terms only, timed");
  cl.option("--radius", o.radius, "cell radius R").option("--mcs", o.mcs, "Monte Carlo steps").option("--seed", o.seed, "random seed")
      .option("--sampler", o.sampler, "pairs, boundary or uniform");
  if (!cl.parse(argc, argv)) return code = cl.exit_code(), std::nullopt;
  if (o.sampler != "pairs" && o.sampler != "boundary" && o.sampler != "uniform")
    throw std::invalid_argument("--sampler: '" + o.sampler + "' (allowed: pairs, boundary, uniform)");
  return o;
}

template <class Sampler>
void run(const options& o) {
  cp::model::crawling_cell_params p;
  p.radius = o.radius;
  auto cell = cp::model::make_crawling_cell(p);
  auto& lat = cell.lat;
  cp::hamiltonian<cp::model::contact32, cp::volume_constraint> h(std::move(cell.contact), std::move(cell.volume));
  cp::metropolis<cp::model::lattice3, decltype(h), Sampler> mc(lat, h, 100.0);
  cp::rng g(o.seed);
  const auto& ext = lat.geo().extent();
  spdlog::info("cellpotts {}: R = {}, lattice {}x{}x{}, {} sampler, seed {}", cp::version_string, o.radius, ext[0],
               ext[1], ext[2], o.sampler, o.seed);

  cp::sweep_counts total;
  cp::io::progress_meter meter(o.mcs);
  for (std::uint64_t t = 1; t <= o.mcs; ++t) {
    total += mc.sweep(g);
    meter.update(t);
  }
  meter.finish();
  const auto& l = cell.labels;
  const auto& vol = h.term<cp::volume_constraint>();
  std::printf("MCS %llu, %.3f s, %.0f MCS/s, acceptance %.4f of evaluated attempts\n",
              static_cast<unsigned long long>(o.mcs), meter.elapsed_seconds(),
              static_cast<double>(o.mcs) / meter.elapsed_seconds(),
              static_cast<double>(total.accepted) / static_cast<double>(total.evaluated ? total.evaluated : 1));
  for (auto [name, label] : {std::pair{"cytoplasm", l.cytoplasm}, std::pair{"nucleus", l.nucleus}}) {
    const auto c = lat.center_of_mass(label);
    std::printf("%-10s V = %6lld (target %.1f)  centre of mass (%.2f, %.2f, %.2f)\n", name,
                static_cast<long long>(lat.volume(label)), vol.target(label), c[0], c[1], c[2]);
  }
  std::printf("energy: interface %.1f, volume %.1f\n", h.term<cp::model::contact32>().total(lat), vol.total(lat));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    cp::io::configure_logging("info");
    int code = 0;
    const auto parsed = parse(argc, argv, code);
    if (!parsed) return code;
    const options& o = *parsed;
    if (o.sampler == "pairs") run<cp::pair_sampler>(o);
    else if (o.sampler == "boundary") run<cp::boundary_sampler>(o);
    else run<cp::uniform_sampler>(o);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "010-single-cell: error: %s\n", e.what());
    return 2;
  }
}
