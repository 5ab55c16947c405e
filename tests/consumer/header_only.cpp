// Uses only the header-only engine: no outside package is needed.
#include <cellpotts/mc/metropolis.hpp>
#include <cellpotts/model/crawling_cell/cell.hpp>
#include <cstdio>

int main() {
  cellpotts::model::crawling_cell_params p;
  p.radius = 6;
  auto c = cellpotts::model::make_crawling_cell(p);
  cellpotts::hamiltonian<cellpotts::model::contact32, cellpotts::volume_constraint> h(c.contact, c.volume);
  cellpotts::metropolis<cellpotts::model::lattice3, decltype(h)> mc(c.lat, h, 100.0);
  cellpotts::rng g(1);
  std::uint64_t accepted = 0;
  for (int t = 0; t < 20; ++t) accepted += mc.sweep(g).accepted;
  std::printf("consumer: %llu copies accepted\n", static_cast<unsigned long long>(accepted));
  return accepted > 0 ? 0 : 1;
}
