#include <cmath>

#include "cellpotts/model/crawling_cell/cell.hpp"
#include "support/catch.hpp"
#include "support/invariants.hpp"

namespace cp = cellpotts;
namespace m = cellpotts::model;

TEST_CASE("crawling cell: lattice sizes from R and phi (docs/model.md 1)", "[model]") {
  CHECK(m::paper_extent(15, 0.1) == cp::coord<3>{120, 120, 31});
  CHECK(m::paper_extent(10, 0.3) == cp::coord<3>{80, 80, 21});
  CHECK(m::paper_extent(20, 0.1) == cp::coord<3>{160, 160, 42});
  CHECK(m::paper_extent(20, 0.2) == cp::coord<3>{200, 200, 42});
}

TEST_CASE("crawling cell: initial condition and targets (docs/model.md 3.2, 7)", "[model]") {
  m::crawling_cell_params p;
  p.radius = 15;
  auto c = m::make_crawling_cell(p);
  const auto& lat = c.lat;
  const auto& l = c.labels;
  CHECK(c.total_target == Approx(4.19 * 3375));
  CHECK(c.volume.target(l.nucleus) == 2121.5);
  CHECK(c.volume.target(l.cytoplasm) == 12020.5);
  CHECK(lat.volume(l.nucleus) == 216);
  CHECK(lat.volume(l.substrate) == 120 * 120);
  CHECK(lat.volume(l.lid) == 120 * 120);
  CHECK(lat.volume(l.lamellipodium) == 0);
  CHECK(lat.frozen(l.substrate));
  CHECK(lat.frozen(l.lid));
  CHECK_FALSE(lat.frozen(l.cytoplasm));
  CHECK(lat.same_cluster(l.cytoplasm, l.nucleus));
  CHECK_FALSE(lat.same_cluster(l.substrate, l.lid));
  // Ball {|r - c| < 15} around (60, 60, 15): count it by brute force.
  std::int64_t ball = 0;
  for (int z = 1; z < 30; ++z)
    for (int y = 0; y < 120; ++y)
      for (int x = 0; x < 120; ++x) ball += (x - 60) * (x - 60) + (y - 60) * (y - 60) + (z - 15) * (z - 15) < 225;
  CHECK(lat.volume(l.cytoplasm) + lat.volume(l.nucleus) == ball);
  // It touches the substrate: some cytoplasm at z = 1.
  CHECK(lat.at({60, 60, 1}) == l.cytoplasm);
  const auto nc = lat.center_of_mass(l.nucleus);
  CHECK(nc[0] == Approx(59.5));
  CHECK(nc[2] == Approx(14.5));
  CHECK(c.contact.internal(c.types.cytoplasm, c.types.lamellipodium) == 10.0);
  CHECK(c.contact.external(cp::medium_type, c.types.lid) == -20.0);
  cp::testing::require_invariants(lat);
}

TEST_CASE("crawling cell: the paper's set-up switches", "[model]") {
  m::crawling_cell_params p;
  p.radius = 10;
  p.variant = {true, true, true, true};
  auto c = m::make_crawling_cell(p);
  CHECK(c.contact.internal(c.types.cytoplasm, c.types.lamellipodium) == 20.0);
  CHECK(c.total_target == Approx(4.0 * M_PI / 3.0 * 1000));
  CHECK(c.lat.volume(c.labels.lid) == 0);
  const double vn = static_cast<double>(c.lat.volume(c.labels.nucleus));
  CHECK(std::fabs(vn - c.volume.target(c.labels.nucleus)) < 0.1 * vn);  // a sphere of about the target
}
