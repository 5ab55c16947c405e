// The PDE row kernel's versions (pde/row_kernel.hpp): each one the CPU has gives the portable
// version's bits, on random rows with values at and around the cut, and a whole solver with each
// version gives the same field as with the portable one, in both regions.
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "cellpotts/core/random.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/pde/diffusion_solver.hpp"
#include "cellpotts/pde/row_kernel.hpp"
#include "support/catch.hpp"

namespace cp = cellpotts;
using cp::boundary;

namespace {
constexpr std::array<cp::kernel_isa, 3> every_isa{cp::kernel_isa::portable, cp::kernel_isa::avx2, cp::kernel_isa::avx512};

template <std::size_t Faces, bool Cut>
std::vector<std::uint64_t> run_kernel(cp::kernel_isa isa, const std::vector<double>& in, const std::array<std::int32_t, Faces>& faces,
                                      std::int32_t lo, std::int32_t hi, std::int32_t base, double d, double k, double negligible) {
  std::vector<double> out(in.size(), -1.0);
  cp::diffuse_span_kernel<Faces, Cut>(isa)(in.data() + base, out.data() + base, lo, hi, faces, d, k, negligible);
  std::vector<std::uint64_t> bits;
  for (double v : out) bits.push_back(std::bit_cast<std::uint64_t>(v));
  return bits;
}

template <std::size_t Faces>
void compare_versions(std::uint64_t seed) {
  cp::rng g(seed);
  const std::int32_t width = 1000, base = 2 * width;
  std::vector<double> in(static_cast<std::size_t>(5 * width));
  for (auto& v : in) {
    // Ordinary values, tiny ones around the cut, exact zeros and negative values.
    const double u = cp::uniform01(g);
    v = u < 0.2 ? 0.0 : u < 0.4 ? (cp::uniform01(g) - 0.5) * 4e-15 : (cp::uniform01(g) - 0.3) * std::exp(20 * cp::uniform01(g) - 10);
  }
  std::array<std::int32_t, Faces> faces{};
  for (std::size_t f = 0; f < Faces; ++f) faces[f] = (f % 2 ? -1 : 1) * static_cast<std::int32_t>(f < 2 ? 1 : f < 4 ? 37 : width);
  for (int trial = 0; trial < 40; ++trial) {
    const auto lo = static_cast<std::int32_t>(cp::uniform_below(g, 200));
    const auto hi = lo + static_cast<std::int32_t>(cp::uniform_below(g, 700));  // odd and even lengths, short and long
    const double d = 0.01 + 0.2 * cp::uniform01(g), k = 0.3 * cp::uniform01(g);
    const auto ref_cut = run_kernel<Faces, true>(cp::kernel_isa::portable, in, faces, lo, hi, base, d, k, 1e-15);
    const auto ref_full = run_kernel<Faces, false>(cp::kernel_isa::portable, in, faces, lo, hi, base, d, k, 0.0);
    for (auto isa : every_isa) {
      if (!cp::cpu_supports(isa)) continue;
      INFO("version " << cp::name_of(isa) << ", span " << lo << ".." << hi);
      CHECK(run_kernel<Faces, true>(isa, in, faces, lo, hi, base, d, k, 1e-15) == ref_cut);
      CHECK(run_kernel<Faces, false>(isa, in, faces, lo, hi, base, d, k, 0.0) == ref_full);
    }
  }
}
}  // namespace

TEST_CASE("every row-kernel version this CPU has gives the portable version's bits", "[pde][kernel]") {
  CHECK(cp::cpu_supports(cp::kernel_isa::portable));
  compare_versions<4>(3);  // 2D
  compare_versions<6>(5);  // 3D
  // The version the solver uses by default is one the CPU has.
  CHECK(cp::cpu_supports(cp::chosen_kernel_isa()));
}

TEST_CASE("a solver gives the same field with every row-kernel version, in both regions", "[pde][kernel]") {
  for (auto region : {cp::solve_region::full, cp::solve_region::restricted}) {
    cp::lattice<3> lat(cp::geometry<3>({23, 17, 9}, {boundary::periodic, boundary::bounded, boundary::bounded}));
    lat.track_members();
    const auto src_type = lat.add_type("source");
    const auto src = lat.add_compartment(lat.new_cell(), src_type);
    for (int x = 3; x < 9; ++x) lat.set_label(lat.index({x, 8, 4}), src);
    const cp::diffusion_parameters p{0.3, 0.05, {{src_type, 1.0, std::nullopt}}};
    std::vector<std::uint64_t> reference;
    for (auto isa : every_isa) {
      if (!cp::cpu_supports(isa)) continue;
      cp::diffusion_solver<3> solver(lat.geo(), p, region);
      solver.use_kernel(isa);
      CHECK(solver.kernel() == isa);
      cp::scalar_field<3> f(lat.geo());
      for (int t = 0; t < 40; ++t) solver.step(lat, f);
      std::vector<std::uint64_t> bits;
      lat.for_each_site([&](cp::site_index s) { bits.push_back(std::bit_cast<std::uint64_t>(f[s])); });
      if (reference.empty()) reference = bits;
      INFO("version " << cp::name_of(isa));
      CHECK(bits == reference);
    }
  }
  cp::lattice<2> small(cp::geometry<2>({8, 8}, {boundary::periodic, boundary::periodic}));
  cp::diffusion_solver<2> s(small.geo(), {0.1, 0.0, {}});
  for (auto isa : every_isa)
    if (!cp::cpu_supports(isa)) CHECK_THROWS_AS(s.use_kernel(isa), std::invalid_argument);
}
