// 020 — writing your own Hamiltonian term.
//
// A term is any type with delta(lattice, attempt). Give it total(lattice) as well and it is
// conservative: hamiltonian<>::total() includes it and you can check ΔE against totals, as
// this program does. Here: a height potential, E = g Σ_{sites of constrained labels} z,
// that presses the cell onto the substrate (a crude gravity), composed statically with the
// built-in contact and volume terms.
#include <cellpotts/core/random.hpp>
#include <cellpotts/mc/metropolis.hpp>
#include <cellpotts/model/crawling_cell/cell.hpp>
#include <cellpotts/testing/conformance.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

namespace cp = cellpotts;

class height_potential {
 public:
  height_potential(std::size_t label_count, double g) : weight_(label_count, 0.0), g_(g) {}
  void apply_to(std::size_t label) { weight_.at(label) = g_; }

  template <class Lattice>
  double delta(const Lattice& lat, const cp::attempt_of<Lattice>& a) const {
    const double z = lat.coordinate(a.target)[Lattice::dimension - 1];
    return z * (weight_[a.new_label] - weight_[a.old_label]);
  }

  template <class Lattice>
  double total(const Lattice& lat) const {
    double e = 0.0;
    lat.for_each_site([&](cp::site_index s) { e += weight_[lat[s]] * lat.coordinate(s)[Lattice::dimension - 1]; });
    return e;
  }

 private:
  std::vector<double> weight_;
  double g_;
};

int main() {
  cp::model::crawling_cell_params p;
  p.radius = 8;
  auto cell = cp::model::make_crawling_cell(p);
  auto& lat = cell.lat;
  height_potential gravity(lat.label_count(), 2.0);
  for (auto l : {cell.labels.cytoplasm, cell.labels.nucleus}) gravity.apply_to(l);

  cp::hamiltonian<cp::model::contact32, cp::volume_constraint, height_potential> h(
      std::move(cell.contact), std::move(cell.volume), gravity);
  cp::metropolis<cp::model::lattice3, decltype(h)> mc(lat, h, 100.0);

  cp::rng g(7);
  const double z0 = lat.center_of_mass(cell.labels.cytoplasm)[2];
  for (int t = 0; t < 300; ++t) mc.sweep(g);
  const double z1 = lat.center_of_mass(cell.labels.cytoplasm)[2];
  std::printf("cytoplasm height: %.2f -> %.2f after 300 MCS with gravity\n", z0, z1);

  // Check the new term the way the test suite checks the built-in ones (the installed kit:
  // ΔE against the change of the totals over random copies).
  const auto check = cp::testing::check_energy_differences(h, lat, g, 2000, 1);
  const double worst = check.copies == 2000 ? check.worst : 1.0;
  std::printf("largest |dE - (E_after - E_before)| / (1 + |E|) over %zu copies: %.3g\n", check.copies, worst);
  return worst < 1e-12 ? 0 : 1;
}
