// The crawling cell's model rules, each alone on a freshly built cell (no sweep): what each
// changes, that it tells the terms about every site it changes, and its state.
#include <cmath>
#include <cstdint>
#include <set>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/model/crawling_cell/rules.hpp"
#include "support/catch.hpp"
#include "support/invariants.hpp"

namespace cp = cellpotts;
namespace m = cellpotts::model;

namespace {

/// A term with no energy that records every change made outside the copy.
struct change_log {
  std::vector<std::pair<cp::site_index, m::lattice3::label_type>> changes;
  template <class Lattice>
  double delta(const Lattice&, const cp::copy_attempt<typename Lattice::label_type>&) const noexcept {
    return 0.0;
  }
  template <class Lattice>
  void after_change(const Lattice&, cp::site_index s, typename Lattice::label_type old) {
    changes.emplace_back(s, old);
  }
};

using energy_type = cp::hamiltonian<cp::volume_constraint, change_log>;

struct fresh_cell {
  m::crawling_cell cell;
  energy_type energy;
  cp::rng g{3};
  explicit fresh_cell(double phi = 0.10)
      : cell(m::make_crawling_cell([&] {
          m::crawling_cell_params p;
          p.radius = 8.0;
          p.phi = phi;
          return p;
        }())),
        energy(cell.volume, change_log{}) {
    cell.lat.track_members();
    energy.attach(cell.lat);  // what a sweep does: the rules' conversions reach the terms
  }
  m::rule_context<energy_type> context(std::uint64_t mcs = 0) { return {cell.lat, energy, g, mcs}; }
  double target(m::lattice3::label_type l) { return energy.term<cp::volume_constraint>().target(l); }
};

}  // namespace

static_assert(m::ModelRule<m::lamellipodium_creation, m::rule_context<energy_type>>);
static_assert(m::ModelRule<m::detachment_check, m::rule_context<energy_type>>);
static_assert(m::ModelRule<m::factin_update, m::rule_context<energy_type>>);

TEST_CASE("lamellipodium creation (cc3d): floor cytoplasm sites convert, targets move, the terms are told",
          "[model][rules]") {
  fresh_cell c(0.02);  // a small share: the floor (no sweep refills it) holds enough sites
  const auto& l = c.cell.labels;
  const double total = c.target(l.cytoplasm) + c.target(l.nucleus) + c.target(l.lamellipodium);
  m::lamellipodium_creation creation(l, 0.02, 0.1, false);
  auto ctx = c.context();
  creation.apply(ctx);
  const auto converted = c.cell.lat.volume(l.lamellipodium);
  REQUIRE(converted > 0);
  const auto& log = c.energy.term<change_log>().changes;
  CHECK(log.size() == static_cast<std::size_t>(converted));  // one notification per converted site
  std::set<cp::site_index> seen;
  for (const auto& [s, old] : log) {
    CHECK(old == l.cytoplasm);
    CHECK(c.cell.lat[s] == l.lamellipodium);
    CHECK(c.cell.lat.coordinate(s)[2] == 1);  // on the substrate
    seen.insert(s);
  }
  CHECK(seen.size() == log.size());
  // First creation moves 1.5, every further site 1.0; the total target is conserved.
  CHECK(c.target(l.lamellipodium) == Approx(1.5 + static_cast<double>(converted - 1)));
  CHECK(c.target(l.cytoplasm) + c.target(l.nucleus) + c.target(l.lamellipodium) == Approx(total));
  cp::testing::require_invariants(c.cell.lat);
  // Run it until p reaches 0: then it is finished for good and converts nothing more.
  for (int t = 0; t < 400 && !creation.finished(); ++t) creation.apply(ctx);
  REQUIRE(creation.finished());
  CHECK(c.target(l.lamellipodium) >= 0.02 * total - 1.0);
  const auto before = c.cell.lat.volume(l.lamellipodium);
  creation.apply(ctx);
  CHECK(c.cell.lat.volume(l.lamellipodium) == before);
}

TEST_CASE("lamellipodium creation (paper): targets stay fixed, conversions stop at the target volume", "[model][rules]") {
  fresh_cell c(0.05);
  const auto& l = c.cell.labels;
  auto& vol = c.energy.term<cp::volume_constraint>();
  vol.set_target(l.lamellipodium, 20.5);
  const double cyto = c.target(l.cytoplasm);
  m::lamellipodium_creation creation(l, 0.05, 0.1, true);
  auto ctx = c.context();
  for (int t = 0; t < 300; ++t) creation.apply(ctx);
  CHECK(c.target(l.cytoplasm) == cyto);
  CHECK(c.target(l.lamellipodium) == 20.5);
  CHECK(c.cell.lat.volume(l.lamellipodium) >= 19);
  CHECK(c.cell.lat.volume(l.lamellipodium) <= 21);  // p = 0.1 (1 − V_L/20.5) ≤ 0 from 21 on
  CHECK(c.energy.term<change_log>().changes.size() == static_cast<std::size_t>(c.cell.lat.volume(l.lamellipodium)));
}

TEST_CASE("detachment check: only after its delay, and the first MCS is remembered", "[model][rules]") {
  fresh_cell c;
  const auto& l = c.cell.labels;
  m::detachment_check check(c.cell.lat, l, 10);
  auto ctx = c.context(5);
  check.apply(ctx);  // no lamellipodium, but before the delay
  CHECK_FALSE(check.detached_now());
  ctx.mcs = 11;
  check.apply(ctx);
  CHECK(check.detached_now());
  CHECK(check.first_detachment() == 11);
  // A lamellipodium site next to the cytoplasm: attached again, the first detachment kept.
  cp::site_index floor_site = 0;
  for (auto s : c.cell.lat.members(l.cytoplasm))
    if (c.cell.lat.coordinate(s)[2] == 1) floor_site = s;
  c.cell.lat.convert(floor_site, l.lamellipodium);
  ctx.mcs = 12;
  check.apply(ctx);
  CHECK_FALSE(check.detached_now());
  CHECK(check.contact_cl(c.cell.lat) > 0);
  CHECK(check.first_detachment() == 11);
}

TEST_CASE("F-actin update: a source site on the substrate gets the secretion, the rest stays 0", "[model][rules]") {
  fresh_cell c;
  const auto& l = c.cell.labels;
  cp::site_index floor_site = 0;
  for (auto s : c.cell.lat.members(l.cytoplasm))
    if (c.cell.lat.coordinate(s)[2] == 1) floor_site = s;
  c.cell.lat.convert(floor_site, l.lamellipodium);
  cp::scalar_field<3> f(c.cell.lat.geo());
  cp::diffusion_parameters d{1e-4, 0.9, {{c.cell.types.lamellipodium, 0.9, c.cell.types.substrate}}};
  m::factin_update update(cp::diffusion_solver<3>(c.cell.lat.geo(), d, cp::solve_region::restricted), f);
  auto ctx = c.context();
  update.apply(ctx);
  CHECK(f[floor_site] == 0.9);  // 0 + D·0 − k·0 + secretion
  double elsewhere = 0;
  c.cell.lat.for_each_site([&](cp::site_index s) {
    if (s != floor_site) elsewhere += std::fabs(f[s]);
  });
  CHECK(elsewhere == 0.0);
  update.apply(ctx);  // the source's neighbours now receive D·0.9
  CHECK(f[floor_site] == Approx(0.9 + 0.9 * (1.0 - 0.9) - 1e-4 * 6 * 0.9 + 1e-4 * 0.0).epsilon(1e-3));
}
