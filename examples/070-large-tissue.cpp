// A large tissue on several threads: CompuCell3D's cellsort_3D (its J table, T, V = width³, λ,
// copies and contacts over the second neighbour order) filling a whole 224³ box (11.2 million
// sites) with 4³ cubes — 175 616 cells, beyond 16-bit labels, so the lattice holds 32-bit ones —
// swept by the parallel sweep (mc/parallel_sweep.hpp: --subdomains pieces on --threads threads).
//
// Every --every MCS it writes the like–like share of cell–cell contacts and the speed to
// DIR/sorting.csv (and at the end as DIR/sorting.png); at the start and the end, the section
// through the middle coloured by type (DIR/section_mcs_<t>.png). At the end it reports the
// attempts per MCS and the peak resident memory per site.
//
// usage: 070-large-tissue [--side N] [--width W] [--mcs N] [--threads T] [--subdomains S] [--seed S] [--every K] [--out DIR]
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/io/figures.hpp"
#include "cellpotts/io/lattice_image.hpp"
#include "cellpotts/io/png.hpp"
#include "cellpotts/lattice/contacts.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/mc/parallel_sweep.hpp"
#include "cellpotts/model/initializers.hpp"
#include "command_line.hpp"

namespace cp = cellpotts;
namespace fs = std::filesystem;

namespace {

/// The peak resident memory of this process (VmHWM), in bytes; 0 where /proc does not say.
double peak_resident_bytes() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) * 1024.0;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int side = 224, width = 4, threads = 2, subdomains = 0, every = 10;
  std::uint64_t mcs = 100, seed = 1;
  std::string out = "large-tissue";
  example::command_line cl("070-large-tissue", "cellsort_3D filling a large box, on several threads");
  cl.option("--side", side, "lattice side (every axis)")
      .option("--width", width, "side of each initial cube")
      .option("--mcs", mcs, "Monte Carlo steps")
      .option("--threads", threads, "threads of the sweep")
      .option("--subdomains", subdomains, "pieces of the lattice (0: up to four per thread); the output depends on these only")
      .option("--seed", seed, "random seed")
      .option("--every", every, "MCS between rows of sorting.csv")
      .option("--out", out, "output folder");
  if (!cl.parse(argc, argv)) return cl.exit_code();
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // a line as each row is measured, also into a file
  try {
    if (every < 1) throw std::invalid_argument("--every must be >= 1");
    fs::create_directories(out);
    using lattice_type = cp::lattice<3, std::uint32_t>;
    lattice_type lat(cp::geometry<3>({side, side, side}, {}));
    const auto condensing = lat.add_type("Condensing"), noncondensing = lat.add_type("NonCondensing");
    cp::rng g(seed);
    const auto t_build = std::chrono::steady_clock::now();
    const auto cells = cp::model::uniform_initializer(lat, {{0, 0, 0}, {side, side, side}, width, 0, {condensing, noncondensing}}, g);
    cp::interface_energy<3, 2> contact(lat.geo(), lat.type_count());
    contact.set_external(cp::medium_type, condensing, 16);
    contact.set_external(cp::medium_type, noncondensing, 16);
    contact.set_external(condensing, condensing, 2);
    contact.set_external(noncondensing, noncondensing, 16);
    contact.set_external(condensing, noncondensing, 11);
    cp::volume_constraint volume;
    for (const auto l : cells) volume.set(l, 2, static_cast<double>(width * width * width));
    cp::hamiltonian<cp::interface_energy<3, 2>, cp::volume_constraint> h{contact, volume};
    cp::metropolis<lattice_type, decltype(h), cp::uniform_sampler> mc(lat, h, 10.0, 2);
    using sweep_type = cp::parallel_sweep<decltype(mc)>;
    const int pieces = subdomains > 0 ? subdomains : cp::decomposition<3>::default_count(lat.geo(), threads, sweep_type::separation_for(mc));
    sweep_type sweep(mc, pieces, threads);
    std::printf("%d^3 = %zu sites, %zu cells, %s on %d thread(s); built in %.1f s\n", side, lat.site_count(), cells.size(),
                sweep.layout().describe().c_str(), sweep.threads(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t_build).count());

    const auto like_share = [&] {
      const auto m = cp::contact_bonds_by_type(lat);
      const std::size_t n = lat.type_count(), c = cp::index_of(condensing), nc = cp::index_of(noncondensing);
      const double like = static_cast<double>(m[c * n + c] + m[nc * n + nc]);
      return like / (like + static_cast<double>(m[c * n + nc]));
    };
    const auto section = [&](std::uint64_t t) {
      const auto img = cp::io::render(lat, {cp::io::view_kind::section, side / 2, cp::io::colour_mode::type, 3, true, true});
      cp::io::write_png(fs::path(out) / ("section_mcs_" + std::to_string(t) + ".png"), img.width, img.height, img.pixels,
                        "cellpotts 070-large-tissue, MCS " + std::to_string(t));
    };
    std::ofstream csv(fs::path(out) / "sorting.csv");
    cp::io::plot_series shares{"like-like share of cell-cell contacts", {0.0}, {like_share()}, cp::io::plot_series::style::line_points, 9};
    csv << "mcs,like_share,seconds\n";
    csv << 0 << ',' << shares.y[0] << ",0\n";
    section(0);
    const auto t0 = std::chrono::steady_clock::now();
    cp::sweep_counts counts;
    for (std::uint64_t t = 0; t < mcs; ++t) {
      counts += sweep.sweep(seed, t);
      if ((t + 1) % static_cast<std::uint64_t>(every) == 0 || t + 1 == mcs) {
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double share = like_share();
        csv << t + 1 << ',' << share << ',' << s << '\n' << std::flush;
        shares.x.push_back(static_cast<double>(t + 1)), shares.y.push_back(share);
        std::printf("MCS %llu: like-like share %.4f, %.2f MCS/s\n", static_cast<unsigned long long>(t + 1), share, static_cast<double>(t + 1) / s);
      }
    }
    section(mcs);
    cp::io::write_plot_png(fs::path(out) / "sorting.png",
                           {std::to_string(cells.size()) + " cells on " + std::to_string(side) + "^3 sites, " + sweep.layout().describe(), "MCS",
                            "like-like share", false, false, {shares}, {}, 900, 650});
    const double peak = peak_resident_bytes();
    std::printf("per MCS: %.0f evaluated, %.0f accepted attempts of %zu\n", static_cast<double>(counts.evaluated) / static_cast<double>(mcs),
                static_cast<double>(counts.accepted) / static_cast<double>(mcs), lat.site_count());
    std::printf("peak resident memory %.0f MB: %.1f bytes per site; %llu attempts held back (a cell in several blocks' zones)\n", peak / 1e6,
                peak / static_cast<double>(lat.site_count()), static_cast<unsigned long long>(sweep.held_back()));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "070-large-tissue: %s\n", e.what());
    return 2;
  }
}
