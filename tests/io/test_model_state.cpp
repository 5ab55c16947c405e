// Checkpoints of a model of one's own (io/model_state.hpp): a 2D tissue with every stateful
// term (volume, surface, persistence, activity), the adaptive sampler, divisions and deaths
// (labels added, released and reused), checkpointed mid-run, restored into a model built
// afresh and continued: the continuation is the uninterrupted run's, byte for byte.
#include <string>
#include <tuple>

#include "cellpotts/hamiltonian/activity_constraint.hpp"
#include "cellpotts/hamiltonian/hamiltonian.hpp"
#include "cellpotts/hamiltonian/persistence_constraint.hpp"
#include "cellpotts/hamiltonian/surface_constraint.hpp"
#include "cellpotts/io/model_state.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/model/cell_sorting.hpp"
#include "cellpotts/model/life_cycle.hpp"
#include "support/catch.hpp"
#include "support/invariants.hpp"

namespace cp = cellpotts;
namespace io = cellpotts::io;

namespace {

using sorting = cp::model::cell_sorting<2>;
using energy = cp::hamiltonian<sorting::contact_type, cp::volume_constraint, cp::surface_constraint<2, 2>,
                               cp::persistence_constraint<2>, cp::activity_constraint<2>>;

/// The model as its configuration builds it (what a resumed run does before loading).
struct tissue {
  cp::rng g;
  sorting s;
  energy h;
  cp::metropolis<sorting::lattice_type, energy> mc;
  std::uint64_t mcs = 0;
  cp::sweep_counts counts{};
  int divisions = 0, deaths = 0;

  explicit tissue(std::uint64_t seed)
      : g(seed), s(make(g)), h(s.contact, s.volume, surface(s.lat), persistence(s), activity(s)), mc(s.lat, h, 10.0, 2) {
    s.lat.track_members();
  }
  static sorting make(cp::rng& g) {
    cp::model::cell_sorting_params p;
    p.extent = 30, p.radius = 11;
    return cp::model::make_cell_sorting<2>(p, g);
  }
  static cp::surface_constraint<2, 2> surface(const sorting::lattice_type& lat) {
    cp::surface_constraint<2, 2> t(lat);
    for (std::size_t l = 2; l < lat.label_count(); ++l) t.set(l, 0.2, 76);
    t.recount(lat);
    return t;
  }
  static cp::persistence_constraint<2> persistence(const sorting& s) {
    cp::persistence_constraint<2> t(s.lat, 99);
    t.set(s.condensing, {3.0, 0.8, 5});
    return t;
  }
  static cp::activity_constraint<2> activity(const sorting& s) {
    cp::activity_constraint<2> t(s.lat);
    t.set(s.noncondensing, 20, 10);
    return t;
  }

  void step() {
    counts += mc.sweep(g);
    ++mcs;
    // Events that change the label table: a division every 7 MCS, a death every 11.
    if (mcs % 7 == 0) {
      const cp::cell_id c{static_cast<std::uint32_t>(1 + mcs % 13)};
      if (!cp::model::labels_of(s.lat, c).empty())
        if (const auto d = cp::model::divide_cell(s.lat, c, cp::model::division_axis::random, g); d && ++divisions)
          for (const auto& [mother, daughter] : d->compartments) {
            h.term<cp::volume_constraint>().set(daughter, 2, 25);
            h.term<cp::surface_constraint<2, 2>>().set(daughter, 0.2, 76);
            h.term<cp::surface_constraint<2, 2>>().recount(s.lat);  // a newly constrained label: count it
          }
    }
    if (mcs % 11 == 0) {
      const cp::cell_id c{static_cast<std::uint32_t>(2 + mcs % 17)};
      if (!cp::model::labels_of(s.lat, c).empty()) {
        cp::model::remove_cell(s.lat, c);
        ++deaths;
      }
    }
  }

  io::checkpoint_archive save() const {
    io::checkpoint_archive a("test-tissue");
    io::save_sweep(a, mc);
    io::save_lattice(a, s.lat);
    io::save_terms(a, h);  // as the header documents it
    io::save_generator(a, "rng", g);
    io::save_counters(a, mcs, counts);
    return a;
  }
  void load(const io::checkpoint_archive& a) {
    io::load_sweep(a, mc);
    io::load_lattice(a, s.lat);
    io::load_terms(a, h, s.lat);
    io::load_generator(a, "rng", g);
    std::tie(mcs, counts) = io::load_counters<cp::sweep_counts>(a);
  }
};

}  // namespace

TEST_CASE("model state: a tissue with divisions and deaths resumes bit-identically", "[io][checkpoint]") {
  tissue a(5);
  for (int t = 0; t < 60; ++t) a.step();
  REQUIRE(a.divisions > 0);  // labels were added ...
  REQUIRE(a.deaths > 0);     // ... and released (and some reused)
  const std::string bytes = a.save().encode();

  tissue b(1234);  // another seed: everything must come from the checkpoint
  b.load(io::checkpoint_archive::decode(bytes, "in memory", "test-tissue"));
  cp::testing::require_invariants(b.s.lat);
  CHECK(b.save().encode() == bytes);  // what was loaded is what was saved
  for (int t = 0; t < 60; ++t) a.step(), b.step();
  CHECK(b.save().encode() == a.save().encode());
  CHECK(b.h.total(b.s.lat) == a.h.total(a.s.lat));
}

TEST_CASE("model state: a checkpoint of another model or layout is refused naming the section", "[io][checkpoint]") {
  tissue a(5);
  for (int t = 0; t < 10; ++t) a.step();
  const auto saved = a.save();
  // Without the persistence term's state (a model whose terms differ).
  io::checkpoint_archive partial("test-tissue", "c.bin");
  for (const auto& n : saved.section_names())
    if (n != "term.3") partial.add(n).put_bytes(saved.raw(n));
  tissue b(1);
  std::string message;
  try {
    b.load(io::checkpoint_archive::decode(partial.encode(), "c.bin"));
  } catch (const io::io_error& e) {
    message = e.what();
  }
  CHECK(message.find("c.bin") != std::string::npos);
  CHECK(message.find("term.3") != std::string::npos);
}
