// The parallel sweep (mc/parallel_sweep.hpp) against its own promises and against the serial
// sweep:
//   - the decomposition tiles the lattice, and blocks of one colour are a separation apart;
//   - the output depends on the subdomains and the seed only: 1, 2 or 4 threads give the same
//     lattice, bit for bit, for a model with every local term (contact, volume, surface,
//     connectivity, Act, a diffusing field with chemotaxis, growth and division);
//   - the incremental bookkeeping (volumes, centres, members, the surface term's surfaces)
//     equals a recount after every MCS, the held-back rule included;
//   - a cell in two blocks' zones is held back, and nothing else is;
//   - statistics of independent replicas (like-contact share, bonds, volumes, accepted copies,
//     cell counts of a dividing tissue) equal the serial sweep's: Welch's t-test per statistic
//     at a false-alarm rate of 1e-4 (the seeds are fixed, so the test is deterministic).
#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <memory>
#include <array>
#include <cmath>
#include <set>
#include <thread>
#include <string>
#include <vector>

#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/interface_energy.hpp"
#include "cellpotts/hamiltonian/volume_constraint.hpp"
#include "cellpotts/io/checkpoint.hpp"
#include "cellpotts/lattice/contacts.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/mc/parallel_sweep.hpp"
#include "cellpotts/model/model_file.hpp"
#include "cellpotts/model/tissue.hpp"
#include "support/catch.hpp"
#include "support/invariants.hpp"
#include "support/in_process_peers.hpp"

namespace cp = cellpotts;
using cp::boundary;
using cp::testing::in_process_peers;
using cp::testing::shared_exchange;

namespace {

// Every local term of the toolkit at once, on a lattice periodic along x and bounded along y.
constexpr const char* rich_model = R"(
[model]
name = "rich"
[potts]
dimensions = [64, 48]
boundaries = ["periodic", "bounded"]
temperature = 8
copy_order = 2
seed = 5
[[cell_types]]
name = "A"
volume = { target = 30, lambda = 2 }
surface = { target = 22, lambda = 0.5 }
connected = true
[[cell_types]]
name = "B"
volume = { target = 30, lambda = 2 }
act = { lambda = 30, max = 20 }
[contact]
order = 2
energies = [["Medium", "A", 12], ["Medium", "B", 12], ["A", "A", 4], ["B", "B", 10], ["A", "B", 9]]
[field]
name = "signal"
diffusion = 0.2
decay = 0.01
secretion = [{ type = "A", rate = 0.5 }]
chemotaxis = [{ type = "B", lambda = 20 }]
[[initializers]]
kind = "uniform"
box_min = [2, 4]
box_max = [62, 44]
width = 5
gap = 1
types = ["A", "B"]
[[rules]]
kind = "growth"
types = ["A"]
rate = 0.4
every = 5
[[rules]]
kind = "division"
types = ["A"]
volume = 45
every = 5
)";

cp::model::tissue_spec rich_spec(int subdomains, int threads, std::uint64_t seed = 5) {
  auto m = cp::model::parse_model_toml(rich_model, "rich", ".",
                                        {"potts.subdomains=" + std::to_string(subdomains), "potts.threads=" + std::to_string(threads),
                                         "potts.seed=" + std::to_string(seed)});
  return m.spec;
}

template <class Lattice>
std::vector<typename Lattice::label_type> labels_of(const Lattice& lat) {
  std::vector<typename Lattice::label_type> out;
  lat.for_each_site([&](cp::site_index s) { out.push_back(lat[s]); });
  return out;
}

/// Surfaces by a full recount over the surface order's stencil (order 1 here), per label.
template <class Lattice>
std::vector<std::int64_t> recounted_surfaces(const Lattice& lat) {
  std::vector<std::int64_t> s(lat.label_count(), 0);
  const auto offsets = lat.geo().linear_offsets(cp::stencil<Lattice::dimension, 1>);
  lat.for_each_site([&](cp::site_index x) {
    for (auto d : offsets) {
      const auto y = lat[static_cast<cp::site_index>(static_cast<std::int64_t>(x) + d)];
      if (y != lat[x] && y != Lattice::outside) ++s[lat[x]];
    }
  });
  return s;
}

double welch_p(const std::vector<double>& a, const std::vector<double>& b) {
  auto mean = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m += x;
    return m / static_cast<double>(v.size());
  };
  auto var = [&](const std::vector<double>& v) {
    const double m = mean(v);
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return s / static_cast<double>(v.size() - 1);
  };
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  const double va = var(a) / na, vb = var(b) / nb;
  if (va + vb == 0) return mean(a) == mean(b) ? 1.0 : 0.0;
  const double t = (mean(a) - mean(b)) / std::sqrt(va + vb);
  const double dof = (va + vb) * (va + vb) / (va * va / (na - 1) + vb * vb / (nb - 1));
  return 2 * boost::math::cdf(boost::math::complement(boost::math::students_t(dof), std::fabs(t)));
}

}  // namespace

TEST_CASE("decomposition: the blocks tile the lattice and blocks of one colour are a separation apart", "[parallel]") {
  const cp::geometry<3> geo({40, 36, 30}, {boundary::periodic, boundary::bounded, boundary::periodic});
  const int sep = cp::block_separation(1);
  for (const std::array<int, 3> counts : {std::array<int, 3>{1, 1, 2}, {2, 1, 1}, {2, 2, 1}, {1, 3, 3}, {2, 2, 3}}) {
    const cp::decomposition<3> d(geo, counts, sep);
    INFO(d.describe());
    std::vector<int> covered(geo.site_count(), 0);
    for (int s = 0; s < d.subdomains(); ++s)
      for (int c = 0; c < d.colours(); ++c) {
        const auto b = d.block(s, c);
        for (int z = b.lo[2]; z < b.lo[2] + b.extent[2]; ++z)
          for (int y = b.lo[1]; y < b.lo[1] + b.extent[1]; ++y)
            for (int x = b.lo[0]; x < b.lo[0] + b.extent[0]; ++x) ++covered[static_cast<std::size_t>((z * 36 + y) * 40 + x)];
      }
    REQUIRE(std::all_of(covered.begin(), covered.end(), [](int n) { return n == 1; }));
    // Two blocks of one colour: along some cut axis the gap between them (cyclic on a periodic
    // axis) is at least the separation.
    for (int c = 0; c < d.colours(); ++c)
      for (int s = 0; s < d.subdomains(); ++s)
        for (int t = s + 1; t < d.subdomains(); ++t) {
          const auto a = d.block(s, c), b = d.block(t, c);
          bool apart = false;
          for (std::size_t ax = 0; ax < 3; ++ax) {
            if (counts[ax] == 1) continue;
            const int L = geo.extent(ax);
            const int gap1 = b.lo[ax] - (a.lo[ax] + a.extent[ax]), gap2 = a.lo[ax] - (b.lo[ax] + b.extent[ax]);
            int gap = std::max(gap1, gap2);
            if (geo.periodic(ax)) gap = std::max({gap1 >= 0 ? std::min(gap1, L - (b.lo[ax] + b.extent[ax]) + a.lo[ax]) : -1,
                                                  gap2 >= 0 ? std::min(gap2, L - (a.lo[ax] + a.extent[ax]) + b.lo[ax]) : -1});
            apart = apart || gap >= sep;
          }
          INFO("colour " << c << ", subdomains " << s << " and " << t);
          REQUIRE(apart);
        }
  }
  // The chosen grid: the fewest cut axes, the slowest axis first.
  CHECK(cp::decomposition<3>::grid_for(geo, 2, sep) == std::array<int, 3>{2, 1, 1});  // x (40) is longest: thickest halves
  const cp::geometry<3> cube({40, 40, 40}, {});
  CHECK(cp::decomposition<3>::grid_for(cube, 2, sep) == std::array<int, 3>{1, 1, 2});
  CHECK(cp::decomposition<3>::grid_for(cube, 4, sep) == std::array<int, 3>{1, 1, 4});
  CHECK(cp::decomposition<3>::grid_for(cube, 1, sep) == std::array<int, 3>{1, 1, 1});
}

TEST_CASE("decomposition: a grid with halves thinner than the separation is refused, naming the limit", "[parallel]") {
  const cp::geometry<2> geo({40, 24}, {});
  CHECK_THROWS_WITH((cp::decomposition<2>(geo, {1, 4}, 4)), Catch::Matchers::Contains("counts[1]") && Catch::Matchers::Contains("at most 3"));
  CHECK_THROWS_WITH(cp::decomposition<2>::grid_for(geo, 64, 4), Catch::Matchers::Contains("subdomains") &&
                                                                   Catch::Matchers::Contains("halves at least 4"));
  CHECK_THROWS_WITH(cp::decomposition<2>::grid_for(geo, 0, 4), Catch::Matchers::Contains(">= 1"));
  // Through a model file: the key is named.
  CHECK_THROWS_WITH(rich_spec(64, 1), Catch::Matchers::Contains("subdomains"));
}

TEST_CASE("parallel sweep: the output depends on the subdomains, never on the threads", "[parallel]") {
  using tissue = cp::model::tissue<2>;
  for (const int subdomains : {2, 4}) {
    INFO(subdomains << " subdomains");
    tissue one(rich_spec(subdomains, 1));
    REQUIRE_FALSE(one.sweep_layout().empty());
    for (int t = 0; t < 60; ++t) one.step();
    for (const int threads : {2, 4}) {
      if (threads > subdomains) continue;
      INFO(threads << " threads");
      tissue many(rich_spec(subdomains, threads));
      for (int t = 0; t < 60; ++t) many.step();
      REQUIRE(labels_of(many.lattice()) == labels_of(one.lattice()));
      REQUIRE(many.lattice().member_order() == one.lattice().member_order());  // the environment's too (saved in checkpoints)
      REQUIRE(many.cell_count() == one.cell_count());
      REQUIRE(many.counts().accepted == one.counts().accepted);
      REQUIRE(many.counts().evaluated == one.counts().evaluated);
      const auto f1 = one.field_storage(0), f2 = many.field_storage(0);
      REQUIRE(std::equal(f1.begin(), f1.end(), f2.begin(), f2.end()));
    }
    // Threads changed mid-run (a resume with another --threads): the same run.
    tissue switched(rich_spec(subdomains, 1));
    for (int t = 0; t < 30; ++t) switched.step();
    switched.set_threads(subdomains);
    for (int t = 30; t < 60; ++t) switched.step();
    REQUIRE(labels_of(switched.lattice()) == labels_of(one.lattice()));
  }
  // And the decomposition does matter (another chain per decomposition), as does the seed.
  tissue two(rich_spec(2, 1)), four(rich_spec(4, 1));
  for (int t = 0; t < 20; ++t) two.step(), four.step();
  CHECK(labels_of(two.lattice()) != labels_of(four.lattice()));
}

TEST_CASE("parallel sweep: spread over processes, every replica is the one-process sweep, bit for bit", "[parallel]") {
  using tissue = cp::model::tissue<2>;
  tissue one(rich_spec(4, 1));
  for (int t = 0; t < 50; ++t) one.step();
  for (const int size : {2, 3, 4}) {
    INFO(size << " processes");
    shared_exchange x(size);
    std::vector<std::unique_ptr<tissue>> replicas;
    std::vector<in_process_peers> peers;
    for (int r = 0; r < size; ++r) replicas.push_back(std::make_unique<tissue>(rich_spec(4, r == 0 ? 2 : 1))), peers.emplace_back(x, r, size);
    std::vector<std::thread> processes;
    for (int r = 0; r < size; ++r)
      processes.emplace_back([&, r] {
        replicas[static_cast<std::size_t>(r)]->spread_over(&peers[static_cast<std::size_t>(r)]);
        for (int t = 0; t < 50; ++t) replicas[static_cast<std::size_t>(r)]->step();
      });
    for (auto& p : processes) p.join();
    for (const auto& m : replicas) {
      REQUIRE(labels_of(m->lattice()) == labels_of(one.lattice()));
      REQUIRE(m->lattice().member_order() == one.lattice().member_order());
      REQUIRE(m->cell_count() == one.cell_count());
      REQUIRE(m->counts().accepted == one.counts().accepted);
      REQUIRE(m->counts().evaluated == one.counts().evaluated);
      const auto f1 = one.field_storage(0), f2 = m->field_storage(0);
      REQUIRE(std::equal(f1.begin(), f1.end(), f2.begin(), f2.end()));
      REQUIRE(m->surfaces() == one.surfaces());
      cp::testing::require_invariants(m->lattice());
    }
  }
  // More processes than subdomains, or a serial model, cannot be spread.
  shared_exchange x(8);
  in_process_peers eight(x, 0, 8);
  tissue four(rich_spec(4, 1)), serial(rich_spec(1, 1));
  CHECK_THROWS_WITH(four.spread_over(&eight), Catch::Matchers::Contains("at most the number of subdomains (4)"));
  CHECK_THROWS_WITH(serial.spread_over(&eight), Catch::Matchers::Contains("one subdomain"));
}

TEST_CASE("parallel sweep: a checkpoint continues to the uninterrupted run's bytes, on any number of threads", "[parallel]") {
  using tissue = cp::model::tissue<2>;
  tissue whole(rich_spec(4, 2));
  for (int t = 0; t < 60; ++t) whole.step();
  tissue first(rich_spec(4, 2));
  for (int t = 0; t < 25; ++t) first.step();
  cp::io::checkpoint_archive a(tissue::checkpoint_model());
  first.save(a);
  const auto bytes = a.encode();
  for (const int threads : {1, 4}) {
    tissue resumed(rich_spec(4, threads));
    resumed.load(cp::io::checkpoint_archive::decode(bytes, "memory", tissue::checkpoint_model()));
    REQUIRE(resumed.mcs() == 25);
    for (int t = 25; t < 60; ++t) resumed.step();
    REQUIRE(labels_of(resumed.lattice()) == labels_of(whole.lattice()));
    REQUIRE(resumed.counts().accepted == whole.counts().accepted);
  }
}

TEST_CASE("parallel sweep: the default subdomains, and what a parallel model refuses", "[parallel]") {
  const int sep = cp::block_separation(1);
  // Up to four per thread while halves stay >= 16 sites; else fewer; 1 thread: the serial sweep.
  CHECK(cp::decomposition<3>::default_count(cp::geometry<3>({200, 200, 200}, {}), 2, sep) == 6);   // 8: halves of 12
  CHECK(cp::decomposition<3>::default_count(cp::geometry<3>({256, 256, 256}, {}), 2, sep) == 8);   // halves of 16
  CHECK(cp::decomposition<2>::default_count(cp::geometry<2>({100, 100}, {}), 2, sep) == 2);
  CHECK(cp::decomposition<2>::default_count(cp::geometry<2>({100, 100}, {}), 1, sep) == 1);
  CHECK(cp::model::resolved_subdomains(rich_spec(0, 2)) == 2);  // 64 x 48: no finer cut keeps halves of 16
  CHECK(cp::model::resolved_subdomains(rich_spec(0, 1)) == 1);
  auto pairs = rich_spec(2, 1);
  pairs.sampler = cp::chosen_sampler::kind::pairs;
  CHECK_THROWS_WITH(cp::model::check(pairs), Catch::Matchers::Contains("sampler") && Catch::Matchers::Contains("uniformly"));
  pairs.subdomains = 1;
  CHECK_NOTHROW(cp::model::check(pairs));
  // More threads than subdomains: refused, in the spec and between steps.
  CHECK_THROWS_WITH(cp::model::check(rich_spec(2, 4)), Catch::Matchers::Contains("threads") && Catch::Matchers::Contains("at most 2"));
  CHECK_THROWS_WITH(cp::model::check(rich_spec(1, 2)), Catch::Matchers::Contains("at most 1"));
  cp::model::tissue<2> t(rich_spec(2, 1));
  CHECK_THROWS_WITH(t.set_threads(3), Catch::Matchers::Contains("at most 2"));
  CHECK_THROWS_WITH(t.set_threads(0), Catch::Matchers::Contains("threads"));
  t.set_threads(2);
  CHECK(t.spec().threads == 2);
  cp::model::tissue<2> serial(rich_spec(0, 1));
  CHECK_THROWS_WITH(serial.set_threads(2), Catch::Matchers::Contains("at most 1"));
}

TEST_CASE("parallel sweep: volumes, centres, members and surfaces equal a recount after every MCS", "[parallel]") {
  cp::model::tissue<2> t(rich_spec(4, 2));
  REQUIRE(t.lattice().tracks_members());  // the field's sources are read from the members
  std::size_t divided = t.cell_count();
  for (int mcs = 0; mcs < 80; ++mcs) {
    t.step();
    INFO("MCS " << t.mcs());
    cp::testing::require_invariants(t.lattice());
    const auto kept = t.surfaces(), recount = recounted_surfaces(t.lattice());
    for (std::size_t l = 2; l < kept.size(); ++l) REQUIRE(kept[l] == recount[l]);
  }
  CHECK(t.cell_count() > divided);  // the division rule ran between parallel sweeps
  CHECK(t.counts().attempts == 80 * t.lattice().site_count());
  // The positions behind the lists (the environment's kept apart by the parallel sweep): later
  // changes through them leave consistent lists — a stale position would take out another site.
  auto lat = t.lattice();
  cp::rng g(4);
  std::vector<cp::lattice<2>::label_type> labels;
  for (std::size_t l = 0; l < lat.label_count(); ++l)
    if (l != cp::lattice<2>::outside && lat.volume(static_cast<cp::lattice<2>::label_type>(l)) > 0) labels.push_back(static_cast<cp::lattice<2>::label_type>(l));
  for (int k = 0; k < 2000; ++k)
    lat.set_label(lat.geo().real_site(cp::uniform_below(g, lat.site_count())), labels[cp::uniform_below(g, labels.size())]);
  cp::testing::require_invariants(lat);
}

TEST_CASE("parallel sweep: a cell in several blocks' zones changes in one block only; small cells are never held back", "[parallel]") {
  // A bar spanning the cut axis (y) sits in every block's zone: each phase one block owns it and
  // the others' attempts on it are held back. Without the bar, the small cells (5 x 5, halves of
  // 10 rows) never are. Both keep the bookkeeping exact.
  using lattice_type = cp::lattice<2>;
  for (const bool with_bar : {true, false}) {
    INFO((with_bar ? "with" : "without") << " the bar");
    lattice_type lat(cp::geometry<2>({40, 40}, {}));
    const auto type = lat.add_type("cell");
    if (with_bar) {
      const auto bar = lat.add_compartment(lat.new_cell(), type);
      for (int y = 0; y < 40; ++y)
        for (int x = 10; x < 14; ++x) lat.set_label(lat.index({x, y}), bar);
    }
    for (int k = 0; k < 4; ++k) {
      const auto l = lat.add_compartment(lat.new_cell(), type);
      for (int y = 2 + 10 * k; y < 7 + 10 * k; ++y)
        for (int x = 24; x < 29; ++x) lat.set_label(lat.index({x, y}), l);
    }
    const auto before = labels_of(lat);
    cp::interface_energy<2, 2> contact(lat.geo(), lat.type_count());
    contact.set_external(cp::medium_type, type, 6);
    contact.set_external(type, type, 6);
    cp::volume_constraint volume;
    for (std::size_t l = 2; l < lat.label_count(); ++l) volume.set(l, 2, static_cast<double>(lat.volume(static_cast<std::uint16_t>(l))));
    cp::hamiltonian<cp::interface_energy<2, 2>, cp::volume_constraint> h{contact, volume};
    cp::metropolis<lattice_type, decltype(h), cp::uniform_sampler> mc(lat, h, 3.0, 2);
    cp::parallel_sweep<decltype(mc)> sweep(mc, 2, 2);
    REQUIRE(sweep.layout().counts() == std::array<int, 2>{1, 2});
    for (std::uint64_t t = 0; t < 40; ++t) {
      sweep.sweep(11, t);
      cp::testing::require_invariants(lat);
    }
    CHECK((sweep.held_back() > 0) == with_bar);
    CHECK(labels_of(lat) != before);
  }
}

TEST_CASE("parallel sweep: a volume constraint on the medium is refused", "[parallel]") {
  using lattice_type = cp::lattice<2>;
  lattice_type lat(cp::geometry<2>({40, 40}, {}));
  cp::interface_energy<2, 1> contact(lat.geo(), lat.type_count());
  cp::volume_constraint volume;
  volume.set(0, 1.0, 100);
  cp::hamiltonian<cp::interface_energy<2, 1>, cp::volume_constraint> h{contact, volume};
  cp::metropolis<lattice_type, decltype(h), cp::uniform_sampler> mc(lat, h, 6.0, 1);
  using sweep_type = cp::parallel_sweep<decltype(mc)>;
  CHECK_THROWS_WITH(sweep_type(mc, 2, 1), Catch::Matchers::Contains("lambda of label 0") &&
                                              Catch::Matchers::Contains("environment label"));
}

namespace {

/// Replica statistics of a tissue run: like-contact share, cell-cell and cell-medium bonds, mean
/// volume, accepted copies per MCS over the last half, and the cell count.
using replica = std::array<double, 6>;
constexpr const char* statistic_names[] = {"like-contact share", "cell-cell bonds", "cell-medium bonds", "mean volume", "accepted per MCS", "cells"};

template <std::size_t Dim>
replica run_replica(cp::model::tissue_spec spec, std::uint64_t mcs) {
  cp::model::tissue<Dim> t(std::move(spec));
  for (std::uint64_t k = 0; k < mcs / 2; ++k) t.step();
  const auto accepted_before = t.counts().accepted;
  for (std::uint64_t k = mcs / 2; k < mcs; ++k) t.step();
  const auto& lat = t.lattice();
  const auto m = cp::contact_bonds_by_type(lat);
  const std::size_t n = lat.type_count();
  double like = 0, unlike = 0, medium = 0;
  for (std::size_t a = 2; a < n; ++a) {
    medium += static_cast<double>(m[a]);
    for (std::size_t b = a; b < n; ++b) (a == b ? like : unlike) += static_cast<double>(m[a * n + b]);
  }
  double volume = 0;
  std::size_t cells = 0;
  for (std::size_t l = 2; l < lat.label_count(); ++l)
    if (const auto v = lat.volume(static_cast<std::uint16_t>(l)); v > 0) volume += static_cast<double>(v), ++cells;
  return {like / (like + unlike), like + unlike, medium, volume / static_cast<double>(cells),
          static_cast<double>(t.counts().accepted - accepted_before) / static_cast<double>(mcs - mcs / 2), static_cast<double>(cells)};
}

template <std::size_t Dim>
void require_same_statistics(const std::string& toml, std::uint64_t mcs, int subdomains, int replicas) {
  std::vector<replica> serial, parallel;
  for (int r = 0; r < replicas; ++r) {
    const std::string seed = "potts.seed=" + std::to_string(101 + r);
    serial.push_back(run_replica<Dim>(cp::model::parse_model_toml(toml, "model", ".", {seed}).spec, mcs));
    parallel.push_back(run_replica<Dim>(
        cp::model::parse_model_toml(toml, "model", ".", {seed, "potts.subdomains=" + std::to_string(subdomains), "potts.threads=2"}).spec, mcs));
  }
  for (std::size_t k = 0; k < 6; ++k) {
    std::vector<double> a, b;
    for (const auto& x : serial) a.push_back(x[k]);
    for (const auto& x : parallel) b.push_back(x[k]);
    INFO(statistic_names[k]);
    UNSCOPED_INFO("serial " << Catch::Detail::stringify(a) << "\nparallel " << Catch::Detail::stringify(b));
    if (a == b) continue;  // e.g. a cell count that no rule changes
    CHECK(welch_p(a, b) > 1e-4);
  }
}

}  // namespace

TEST_CASE("parallel sweep: the statistics of cellsort_2D, cellsort_3D and a dividing tissue equal the serial sweep's", "[parallel][statistics]") {
  // CompuCell3D's cellsort demos at a small size (model/cell_sorting.hpp's numbers), 10 seeds a side.
  const std::string cellsort = R"(
[model]
name = "cellsort"
[potts]
dimensions = [DIMS]
temperature = 10
copy_order = 2
[[cell_types]]
name = "Condensing"
volume = { target = VOLUME, lambda = 2 }
[[cell_types]]
name = "NonCondensing"
volume = { target = VOLUME, lambda = 2 }
[contact]
order = 2
energies = [["Medium", "Condensing", 16], ["Medium", "NonCondensing", 16], ["Condensing", "Condensing", 2],
            ["NonCondensing", "NonCondensing", 16], ["Condensing", "NonCondensing", 11]]
[[initializers]]
kind = "blob"
radius = RADIUS
width = 5
types = ["Condensing", "NonCondensing"]
)";
  auto with = [&](std::string s, const std::string& dims, const std::string& volume, const std::string& radius) {
    s.replace(s.find("DIMS"), 4, dims);
    for (std::size_t p; (p = s.find("VOLUME")) != std::string::npos;) s.replace(p, 6, volume);
    s.replace(s.find("RADIUS"), 6, radius);
    return s;
  };
  // Halves several cell diameters thick (a thinner cut slows the cells that span the gaps:
  // parallel_sweep.hpp): the demo's own 100 x 100 in 4 subdomains (halves of 12 rows).
  SECTION("cellsort_2D, 100 x 100, 4 subdomains") { require_same_statistics<2>(with(cellsort, "100, 100", "25", "40"), 200, 4, 10); }
  SECTION("cellsort_3D, 32 x 32 x 32, 2 subdomains") { require_same_statistics<3>(with(cellsort, "32, 32, 32", "125", "13"), 60, 2, 10); }
  SECTION("a dividing tissue, 64 x 48, 2 subdomains") { require_same_statistics<2>(rich_model, 150, 2, 10); }
}
