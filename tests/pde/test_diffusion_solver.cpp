// The forward-Euler diffusion solver against exact discrete solutions: the decay of a
// Fourier mode, mass conservation, the steady state of a point source (by discrete Fourier
// sum), the convergence order, and the restricted region against the full one.
#include <algorithm>
#include <bit>
#include <cstring>
#include <cmath>
#include <numbers>

#include "cellpotts/core/random.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/pde/diffusion_solver.hpp"
#include "support/catch.hpp"

namespace cp = cellpotts;
using cp::boundary;
constexpr double two_pi = 2.0 * std::numbers::pi;

namespace {
cp::lattice<3> medium_lattice(const cp::coord<3>& ext, const std::array<boundary, 3>& bc) {
  cp::lattice<3> lat(cp::geometry<3>(ext, bc));
  lat.track_members();
  return lat;
}
/// Sites within sqrt(r2) of (cx, cy, cz) — distances wrapped on x and y — become `src`
/// with probability 0.8 while `on`; the other sites of `src` return to medium.
void place_source_ball(cp::lattice<3>& lat, cp::lattice<3>::label_type src, double cx, double cy, double cz, double r2,
                       bool on, cp::rng& g) {
  const auto& ext = lat.geo().extent();
  for (int z = 0; z < ext[2]; ++z)
    for (int y = 0; y < ext[1]; ++y)
      for (int x = 0; x < ext[0]; ++x) {
        const double dx = std::remainder(x - cx, ext[0]), dy = std::remainder(y - cy, ext[1]);
        const auto s = lat.index({x, y, z});
        if (on && dx * dx + dy * dy + (z - cz) * (z - cz) < r2 && cp::uniform01(g) < 0.8) lat.set_label(s, src);
        else if (lat[s] == src) lat.set_label(s, cp::lattice<3>::medium);
      }
}
double max_abs_difference(const cp::lattice<3>& lat, const cp::scalar_field<3>& a, const cp::scalar_field<3>& b) {
  double worst = 0.0;
  lat.for_each_site([&](cp::site_index s) { worst = std::fmax(worst, std::fabs(a[s] - b[s])); });
  return worst;
}
}  // namespace

TEST_CASE("a Fourier mode decays by exactly 1 - k_d - 2D sum(1 - cos theta) per substep", "[pde]") {
  for (double d : {0.1, 0.3}) {  // 0.3 > 0.14: three substeps
    INFO("D = " << d);
    auto lat = medium_lattice({12, 10, 6}, {boundary::periodic, boundary::periodic, boundary::periodic});
    cp::scalar_field<3> f(lat.geo());
    const double tx = two_pi * 2 / 12, ty = two_pi * 1 / 10;
    lat.for_each_site([&](cp::site_index s) {
      const auto c = lat.coordinate(s);
      f[s] = std::cos(tx * c[0]) * std::cos(ty * c[1]);
    });
    const double kd = 0.05;
    for (auto region : {cp::solve_region::full, cp::solve_region::restricted}) {
      cp::scalar_field<3> g = f;
      cp::diffusion_solver<3> solver(lat.geo(), {d, kd, {}}, region, 0.0);
      const int n = solver.substeps();
      CHECK(n == static_cast<int>(std::ceil(d / 0.14)));
      const double per_substep = 1.0 - kd / n - 2.0 * (d / n) * ((1 - std::cos(tx)) + (1 - std::cos(ty)));
      constexpr int steps = 20;
      for (int t = 0; t < steps; ++t) solver.step(lat, g);
      const double factor = std::pow(per_substep, n * steps);
      double worst = 0.0;
      lat.for_each_site([&](cp::site_index s) { worst = std::fmax(worst, std::fabs(g[s] - factor * f[s])); });
      CHECK(worst < 1e-13);
    }
  }
}

TEST_CASE("without decay, diffusion conserves mass with periodic and no-flux boundaries", "[pde]") {
  for (auto bc : {std::array{boundary::periodic, boundary::periodic, boundary::bounded},
                  std::array{boundary::bounded, boundary::bounded, boundary::bounded}}) {
    auto lat = medium_lattice({9, 8, 7}, bc);
    cp::scalar_field<3> f(lat.geo());
    cp::rng g(3);
    lat.for_each_site([&](cp::site_index s) { f[s] = cp::uniform01(g); });
    const double mass = f.total();
    cp::diffusion_solver<3> solver(lat.geo(), {0.12, 0.0, {}});
    for (int t = 0; t < 200; ++t) solver.step(lat, f);
    CHECK(std::fabs(f.total() - mass) < 1e-12 * mass);
    // And it flattens: after 200 steps at D = 0.12 the field is close to its mean.
    double spread = 0.0;
    lat.for_each_site([&](cp::site_index s) { spread = std::fmax(spread, std::fabs(f[s] - mass / 504.0)); });
    CHECK(spread < 0.05);
  }
}

TEST_CASE("the steady state of a point source equals the discrete Green's function", "[pde]") {
  auto lat = medium_lattice({8, 6, 5}, {boundary::periodic, boundary::periodic, boundary::periodic});
  const auto src_type = lat.add_type("source");
  const auto src = lat.add_compartment(lat.new_cell(), src_type);
  lat.set_label(lat.index({2, 3, 1}), src);
  const double d = 0.1, kd = 0.3, ks = 0.9;
  cp::diffusion_solver<3> solver(lat.geo(), {d, kd, {{src_type, ks, std::nullopt}}});
  cp::scalar_field<3> f(lat.geo());
  for (int t = 0; t < 200; ++t) solver.step(lat, f);  // 0.7^200: converged to rounding
  // F* = (I - A)^-1 ks e_0, with A's eigenvalues 1 - kd - 2D Σ(1 - cos θ_a) on Fourier modes.
  const int lx = 8, ly = 6, lz = 5;
  double worst = 0.0;
  lat.for_each_site([&](cp::site_index s) {
    const auto c = lat.coordinate(s);
    double sum = 0.0;
    for (int a = 0; a < lx; ++a)
      for (int b = 0; b < ly; ++b)
        for (int e = 0; e < lz; ++e) {
          const double ta = two_pi * a / lx, tb = two_pi * b / ly, te = two_pi * e / lz;
          const double lambda = 1 - kd - 2 * d * ((1 - std::cos(ta)) + (1 - std::cos(tb)) + (1 - std::cos(te)));
          sum += std::cos(ta * (c[0] - 2) + tb * (c[1] - 3) + te * (c[2] - 1)) / (1 - lambda);
        }
    worst = std::fmax(worst, std::fabs(f[s] - ks * sum / (lx * ly * lz)));
  });
  CHECK(worst < 1e-12);
  CHECK(f.at({2, 3, 1}) > 1.0);  // ks / (1 - λ) at the source dominates
}

TEST_CASE("the scheme is second-order accurate in space against the heat equation", "[pde]") {
  // Mode cos(2πx) on [0, 1) with L sites, D_lattice = D dt / h² fixed: the decay rate of the
  // discrete solution approaches D (2π)² with an error O(h²).
  auto rate_error = [](int l) {
    auto lat = medium_lattice({l, 5, 5}, {boundary::periodic, boundary::periodic, boundary::periodic});
    cp::scalar_field<3> f(lat.geo());
    lat.for_each_site([&](cp::site_index s) { f[s] = std::cos(two_pi * lat.coordinate(s)[0] / l); });
    const double d_lattice = 0.1, h = 1.0 / l, dt = d_lattice * h * h;  // D = 1
    const int steps = static_cast<int>(std::lround(0.01 / dt));
    cp::diffusion_solver<3> solver(lat.geo(), {d_lattice, 0.0, {}});
    for (int t = 0; t < steps; ++t) solver.step(lat, f);
    const double rate = -std::log(f.at({0, 0, 0})) / (steps * dt);
    return std::fabs(rate - two_pi * two_pi) / (two_pi * two_pi);
  };
  const double e16 = rate_error(16), e32 = rate_error(32), e64 = rate_error(64);
  INFO("relative errors " << e16 << ", " << e32 << ", " << e64);
  CHECK(std::log2(e16 / e32) == Approx(2.0).margin(0.1));
  CHECK(std::log2(e32 / e64) == Approx(2.0).margin(0.1));
}

TEST_CASE("secretion only on sites touching the given type", "[pde]") {
  auto lat = medium_lattice({6, 6, 5}, {boundary::periodic, boundary::periodic, boundary::bounded});
  const auto floor_type = lat.add_type("floor", true);
  const auto src_type = lat.add_type("source");
  const auto floor_label = lat.add_compartment(cp::environment, floor_type);
  const auto src = lat.add_compartment(lat.new_cell(), src_type);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 6; ++x) lat.set_label(lat.index({x, y, 0}), floor_label);
  for (int z = 1; z <= 3; ++z) lat.set_label(lat.index({2, 2, z}), src);
  for (auto region : {cp::solve_region::full, cp::solve_region::restricted}) {
    cp::diffusion_solver<3> solver(lat.geo(), {0.0, 0.9, {{src_type, 0.9, floor_type}}}, region);
    cp::scalar_field<3> f(lat.geo());
    for (int t = 0; t < 40; ++t) solver.step(lat, f);
    if (region == cp::solve_region::restricted) REQUIRE(solver.sources().size() == 1);  // the full region keeps no list
    CHECK(f.at({2, 2, 1}) == Approx(1.0).epsilon(1e-12));  // c <- 0.1 c + 0.9 converges to 1
    CHECK(f.at({2, 2, 2}) == 0.0);
    CHECK(f.at({2, 2, 3}) == 0.0);
  }
}

TEST_CASE("the restricted region treats a negligible starting value as 0 and never resurrects it", "[pde][restricted]") {
  auto lat = medium_lattice({8, 8, 6}, {boundary::periodic, boundary::periodic, boundary::bounded});
  cp::scalar_field<3> f(lat.geo());
  f.at({1, 1, 1}) = 1e-20;  // below the default negligible level of 1e-15
  f.at({5, 5, 3}) = 1.0;
  cp::diffusion_solver<3> solver(lat.geo(), {1e-4, 0.9, {}}, cp::solve_region::restricted);
  for (int t = 0; t < 5; ++t) {
    solver.step(lat, f);
    REQUIRE(f.at({1, 1, 1}) == 0.0);
  }
  CHECK(f.at({5, 5, 3}) == Approx(std::pow(1.0 - 0.9 - 6e-4, 5)).epsilon(1e-3));  // plus what neighbours feed back
}

TEST_CASE("the restricted region equals the full solve under moving sources", "[pde][restricted]") {
  auto lat = medium_lattice({20, 18, 8}, {boundary::periodic, boundary::periodic, boundary::bounded});
  const auto src_type = lat.add_type("source");
  const auto src = lat.add_compartment(lat.new_cell(), src_type);
  cp::diffusion_parameters p{1e-4, 0.9, {{src_type, 0.9, std::nullopt}}};
  cp::diffusion_solver<3> full(lat.geo(), p, cp::solve_region::full);
  cp::diffusion_solver<3> restricted(lat.geo(), p, cp::solve_region::restricted);
  cp::scalar_field<3> ff(lat.geo()), fr(lat.geo());
  cp::rng g(8);
  double worst = 0.0;
  std::size_t updated = 0;
  for (int t = 0; t < 300; ++t) {
    // A ball of sources that wanders across the periodic x edge, with random holes.
    place_source_ball(lat, src, 0.35 * t, 9.0, 3.0, 6.0, true, g);
    full.step(lat, ff);
    restricted.step(lat, fr);
    worst = std::fmax(worst, max_abs_difference(lat, ff, fr));
    updated = restricted.last_updated();
  }
  CHECK(worst < 1e-12);
  CHECK(updated < lat.site_count());
}

TEST_CASE("every restricted substep equals the full-lattice update cut at negligible, bit for bit", "[pde][restricted]") {
  // The full solve is the reference: from the same field, one substep of it with values of
  // size <= negligible set to 0 must be the restricted substep exactly, at every real site,
  // while a wandering, blinking ball of sources moves the live set across the periodic
  // seams and the bounded edges (and sometimes lets it die out).
  using bcs = std::array<boundary, 3>;
  for (const bcs& bc : {bcs{boundary::periodic, boundary::periodic, boundary::bounded},
                        bcs{boundary::bounded, boundary::periodic, boundary::periodic},
                        bcs{boundary::bounded, boundary::bounded, boundary::bounded}}) {
    auto lat = medium_lattice({22, 17, 9}, bc);
    const auto src_type = lat.add_type("source");
    const auto src = lat.add_compartment(lat.new_cell(), src_type);
    const cp::diffusion_parameters p{0.12, 0.3, {{src_type, 0.9, std::nullopt}}};
    const double negligible = 1e-7;  // large enough that the live set has a moving fringe
    cp::diffusion_solver<3> full(lat.geo(), p, cp::solve_region::full);
    cp::diffusion_solver<3> restricted(lat.geo(), p, cp::solve_region::restricted, negligible);
    REQUIRE(restricted.substeps() == 1);
    cp::scalar_field<3> fr(lat.geo());
    cp::rng g(21);
    std::size_t mismatches = 0, halo_mismatches = 0, cut = 0, emptied = 0;
    for (int t = 0; t < 400; ++t) {
      const bool on = t % 130 < 30;  // the sources switch off for a while: the field dies out
      place_source_ball(lat, src, 0.41 * t, 9.0 + 0.23 * t, 2.0, 5.0, on, g);
      cp::scalar_field<3> ff = fr;  // the same field, halos included
      full.step(lat, ff);
      restricted.step(lat, fr);
      lat.for_each_site([&](cp::site_index s) {
        const double want = std::fabs(ff[s]) <= negligible ? 0.0 : ff[s];
        cut += want != ff[s];
        mismatches += std::bit_cast<std::uint64_t>(want) != std::bit_cast<std::uint64_t>(fr[s]);
        // Face halos mirror their real site (the wrapped value, or the edge value itself).
        const auto c = lat.geo().coordinate(s);
        for (std::size_t a = 0; a < 3; ++a)
          for (int side : {-1, 1}) {
            cp::coord<3> n = c;
            n[a] += side;
            if (n[a] >= 0 && n[a] < lat.geo().extent(a)) continue;
            cp::coord<3> mirrored = c;
            if (bc[a] == boundary::periodic) mirrored[a] = (n[a] + lat.geo().extent(a)) % lat.geo().extent(a);
            halo_mismatches += std::bit_cast<std::uint64_t>(fr[lat.geo().index(n)]) !=
                               std::bit_cast<std::uint64_t>(fr[lat.geo().index(mirrored)]);
          }
      });
      emptied += restricted.last_updated() == 0;
    }
    INFO("boundaries " << static_cast<int>(bc[0]) << static_cast<int>(bc[1]) << static_cast<int>(bc[2]));
    CHECK(mismatches == 0);
    CHECK(halo_mismatches == 0);
    CHECK(cut > 1000);     // the cut did act
    CHECK(emptied > 0);    // and the field did die out between bursts
  }
}

TEST_CASE("uptake removes min(max, relative * F) per MCS, CompuCell3D's Uptake", "[pde][uptake]") {
  // No diffusion, no decay: each uptaking site follows the map F <- F - min(u_max, u_rel F)
  // alone, linear while u_rel F > u_max, geometric after — a closed form to compare with.
  auto lat = medium_lattice({5, 5, 5}, {boundary::periodic, boundary::periodic, boundary::periodic});
  const auto eater_type = lat.add_type("eater");
  const auto eater = lat.add_compartment(lat.new_cell(), eater_type);
  lat.set_label(lat.index({1, 1, 1}), eater);
  cp::diffusion_parameters p{0.0, 0.0, {}};
  p.sinks.push_back({eater_type, 0.5, 0.1});
  cp::diffusion_solver<3> solver(lat.geo(), p);
  cp::scalar_field<3> f(lat.geo());
  f.fill(10.0);
  for (int t = 1; t <= 30; ++t) {
    solver.step(lat, f);
    const double expected = t <= 10 ? 10.0 - 0.5 * t : 5.0 * std::pow(0.9, t - 10);
    INFO("MCS " << t);
    CHECK(f.at({1, 1, 1}) == Approx(expected).epsilon(1e-13));
    CHECK(f.at({2, 1, 1}) == 10.0);  // medium does not take up
  }

  SECTION("the medium takes up when named, and substeps divide both rates") {
    cp::diffusion_parameters q{0.3, 0.0, {}};  // 0.3 > 0.14: three substeps
    q.sinks.push_back({cp::medium_type, 0.3, 0.05});
    cp::diffusion_solver<3> s3(lat.geo(), q);
    REQUIRE(s3.substeps() == 3);
    auto all = medium_lattice({5, 5, 5}, {boundary::periodic, boundary::periodic, boundary::periodic});
    cp::scalar_field<3> g(all.geo());
    g.fill(100.0);  // uniform: diffusion does nothing, every substep removes min(0.1, 0.05/3 F) = 0.1
    s3.step(all, g);
    CHECK(g.at({0, 0, 0}) == Approx(100.0 - 0.3).epsilon(1e-14));
    g.fill(1.0);  // geometric: three factors (1 - 0.05/3)
    s3.invalidate();
    s3.step(all, g);
    CHECK(g.at({3, 2, 1}) == Approx(std::pow(1.0 - 0.05 / 3, 3)).epsilon(1e-14));
  }
}

TEST_CASE("with diffusion, the mass lost is exactly the uptake read at the substep's start", "[pde][uptake]") {
  // Periodic, no decay: Σ F changes only by the secretion added and the uptake removed; the
  // uptake is recomputed here from the field before the step (one substep: D <= 0.14).
  auto lat = medium_lattice({10, 8, 6}, {boundary::periodic, boundary::periodic, boundary::periodic});
  const auto a = lat.add_type("a");
  const auto b = lat.add_type("b");
  const auto ca = lat.add_compartment(lat.new_cell(), a);
  const auto cb = lat.add_compartment(lat.new_cell(), b);
  cp::rng g(7);
  lat.for_each_site([&](cp::site_index s) {
    const double u = cp::uniform01(g);
    if (u < 0.3) lat.set_label(s, ca);
    else if (u < 0.5) lat.set_label(s, cb);
  });
  cp::diffusion_parameters p{0.12, 0.0, {{b, 0.2, std::nullopt}}};
  p.sinks.push_back({a, 0.4, 0.25});
  p.sinks.push_back({b, 0.05, 1.0});  // a site may take up and secrete
  cp::diffusion_solver<3> solver(lat.geo(), p);
  cp::scalar_field<3> f(lat.geo());
  lat.for_each_site([&](cp::site_index s) { f[s] = 3.0 * cp::uniform01(g); });
  for (int t = 0; t < 5; ++t) {
    double before = 0, expected_change = 0;
    lat.for_each_site([&](cp::site_index s) {
      before += f[s];
      const auto type = lat.type_of(lat[s]);
      if (type == a) expected_change -= std::min(0.4, 0.25 * f[s]);
      if (type == b) expected_change += 0.2 - std::min(0.05, 1.0 * f[s]);
    });
    solver.step(lat, f);
    double after = 0;
    lat.for_each_site([&](cp::site_index s) { after += f[s]; });
    CHECK(after - before == Approx(expected_change).margin(1e-10));
  }
}

TEST_CASE("uptake's parameters are checked, and the restricted region refuses it", "[pde][uptake][errors]") {
  auto lat = medium_lattice({5, 5, 5}, {boundary::periodic, boundary::periodic, boundary::periodic});
  const auto t = lat.add_type("t");
  auto with = [&](double max_uptake, double relative, cp::solve_region region = cp::solve_region::full) {
    cp::diffusion_parameters p{0.1, 0.0, {}};
    p.sinks.push_back({t, max_uptake, relative});
    return cp::diffusion_solver<3>(lat.geo(), p, region);
  };
  CHECK_THROWS_WITH(with(-1.0, 0.1), Catch::Matchers::Contains("max_uptake"));
  CHECK_THROWS_WITH(with(std::nan(""), 0.1), Catch::Matchers::Contains("max_uptake"));
  CHECK_THROWS_WITH(with(1.0, 1.5), Catch::Matchers::Contains("relative_rate"));
  CHECK_THROWS_WITH(with(1.0, 0.5, cp::solve_region::restricted), Catch::Matchers::Contains("restricted"));
  CHECK_NOTHROW(with(0.0, 1.0));
}

TEST_CASE("a field's storage starts zero without writing it, and is an ordinary vector after", "[pde]") {
  // zeroed_allocator: calloc's zeros, value-initialisation a no-op (the pages stay untouched).
  cp::field_storage big(std::size_t{1} << 21);
  std::size_t nonzero = 0;
  for (double v : big) nonzero += v != 0.0;
  CHECK(nonzero == 0);
  big.resize(big.size() + 5, 3.0);  // a value is written where one is given
  CHECK(big.back() == 3.0);
  CHECK(big[big.size() - 6] == 0.0);
  const cp::geometry<3> g({12, 10, 6}, {boundary::periodic, boundary::bounded, boundary::bounded});
  const cp::scalar_field<3> zero(g), filled(g, 2.5);
  CHECK(zero.total() == 0.0);
  CHECK(filled.total() == 2.5 * 12 * 10 * 6);
  std::size_t halo_nonzero = 0;
  for (std::size_t k = 0; k < filled.storage().size(); ++k) halo_nonzero += filled.storage()[k] != 0.0;
  CHECK(halo_nonzero == 12u * 10u * 6u);  // the halo stays 0: only real sites are filled
}

namespace {
using pass = cp::source_pass;
/// Random labels of two secreting/uptaking types on a share `acting` of the sites and a random
/// field; then `mcs` steps of the full region on `team` (none: the caller's thread), with the
/// sources found by `how`; the field's storage after.
template <std::size_t Dim>
std::vector<double> solved_on(cp::worker_team* team, const cp::geometry<Dim>& geo, double acting, pass how, int mcs = 6) {
  cp::lattice<Dim> lat(geo);
  lat.track_members();
  const auto a = lat.add_type("a");
  const auto b = lat.add_type("b");
  const auto la = lat.add_compartment(lat.new_cell(), a);
  const auto lb = lat.add_compartment(lat.new_cell(), b);
  cp::rng g(11);
  cp::scalar_field<Dim> f(lat.geo());
  lat.for_each_site([&](cp::site_index s) {
    const double u = cp::uniform01(g);
    if (u < 0.6 * acting) lat.set_label(s, la);
    else if (u < acting) lat.set_label(s, lb);
    f[s] = cp::uniform01(g) < 0.5 ? 0.0 : 3.0 * cp::uniform01(g);
  });
  // D 0.5: several substeps; two secretions on one type (added in order) and uptake by two.
  cp::diffusion_parameters p{0.5, 0.01, {{a, 0.7, std::nullopt}, {a, 0.3, b}, {b, 0.2, std::nullopt}}};
  p.sinks.push_back({b, 0.05, 0.2});
  p.sinks.push_back({a, 0.01, 0.02});
  cp::diffusion_solver<Dim> solver(lat.geo(), p);
  solver.use_source_pass(how);
  for (int t = 0; t < mcs; ++t) solver.step(lat, f, team);
  const auto v = f.storage();
  return {v.begin(), v.end()};
}
bool same_bits(const std::vector<double>& x, const std::vector<double>& y) {
  return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0;
}
}  // namespace

TEST_CASE("the full region on a team of threads, its sources listed or found by rows, gives one field bit for bit", "[pde][threads]") {
  using cp::boundary;
  const cp::geometry<3> g3({13, 9, 7}, {boundary::periodic, boundary::bounded, boundary::periodic});
  const cp::geometry<2> g2({17, 11}, {boundary::bounded, boundary::periodic});
  for (double acting : {0.04, 0.5}) {  // below and above the automatic choice's 1/8
    INFO("sources and sinks on a share " << acting << " of the sites");
    const auto alone3 = solved_on<3>(nullptr, g3, acting, pass::listed);
    const auto alone2 = solved_on<2>(nullptr, g2, acting, pass::listed);
    // The fields move, and the sources act: a test of equal zeros, or of a field without its
    // secretion, would not be one.
    REQUIRE(std::count(alone3.begin(), alone3.end(), 0.0) < static_cast<std::ptrdiff_t>(alone3.size() / 2));
    REQUIRE_FALSE(same_bits(alone3, solved_on<3>(nullptr, g3, acting / 2, pass::listed)));
    for (int threads : {1, 2, 3, 4}) {
      INFO(threads << " threads (63 and 11 rows: uneven shares)");
      cp::worker_team team(threads);
      for (pass how : {pass::listed, pass::by_row, pass::automatic}) {
        INFO("source pass " << static_cast<int>(how));
        CHECK(same_bits(solved_on<3>(&team, g3, acting, how), alone3));
        CHECK(same_bits(solved_on<2>(&team, g2, acting, how), alone2));
      }
    }
  }
}
