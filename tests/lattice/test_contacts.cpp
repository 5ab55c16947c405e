// Contacts between labels (lattice/contacts.hpp, CompuCell3D's NeighborTracker semantics)
// against a brute-force count by coordinates: every ordered pair (site, site + offset) of the
// full stencil, wrapped on periodic axes and dropped beyond bounded ones.
#include <map>
#include <utility>

#include "cellpotts/lattice/contacts.hpp"
#include "support/catch.hpp"
#include "support/random_system.hpp"

namespace cp = cellpotts;

namespace {

template <std::size_t Dim>
void check_contacts(const cp::coord<Dim>& extent, const std::array<cp::boundary, Dim>& bc, int order, std::uint64_t seed) {
  cp::rng g(seed);
  auto sys = cp::testing::make_random_system<Dim>(extent, bc, g, 0.05, 2);
  const auto& lat = sys.lat;
  const auto& geo = lat.geo();
  // Ordered pairs (label at s, label at its neighbour): each bond once from each end.
  std::map<std::pair<std::size_t, std::size_t>, std::int64_t> ordered;
  lat.for_each_site([&](cp::site_index s) {
    const auto c = geo.coordinate(s);
    for (const auto& o : cp::stencil_of_order<Dim>(order)) {
      cp::coord<Dim> n{};
      for (std::size_t a = 0; a < Dim; ++a) n[a] = c[a] + o[a];
      n = geo.wrap(n);
      if (!geo.inside(n)) continue;
      const std::size_t la = lat[s], lb = lat.at(n);
      if (la != lb) ++ordered[{la, lb}];
    }
  });
  const auto table = cp::neighbour_table(lat, order);
  REQUIRE(table.size() == lat.label_count());
  std::int64_t listed = 0;
  for (std::size_t a = 0; a < table.size(); ++a)
    for (const auto& [b, area] : table[a]) {
      CHECK(area == ordered[{a, b}]);
      ++listed;
    }
  std::int64_t expected_pairs = 0;
  for (const auto& [k, v] : ordered) expected_pairs += v > 0;
  CHECK(listed == expected_pairs);  // and no pair is missing
  const std::size_t n = lat.type_count();
  std::vector<std::int64_t> by_type(n * n, 0);
  for (const auto& [k, v] : ordered) by_type[cp::index_of(lat.type_of(static_cast<std::uint16_t>(k.first))) * n + cp::index_of(lat.type_of(static_cast<std::uint16_t>(k.second)))] += v;
  for (std::size_t t = 0; t < n; ++t) by_type[t * n + t] /= 2;  // a same-type bond was seen from both ends in one entry
  CHECK(cp::contact_bonds_by_type(lat, order) == by_type);
}

}  // namespace

TEST_CASE("contacts: neighbour table and bonds by type pair equal a brute-force count", "[lattice][contacts]") {
  using cp::boundary;
  for (int order : {1, 2}) {
    check_contacts<2>({13, 11}, {boundary::periodic, boundary::bounded}, order, 11);
    check_contacts<2>({9, 12}, {boundary::bounded, boundary::bounded}, order, 12);
    check_contacts<3>({7, 6, 8}, {boundary::periodic, boundary::periodic, boundary::bounded}, order, 13);
  }
  check_contacts<3>({6, 6, 6}, {boundary::periodic, boundary::periodic, boundary::periodic}, 3, 14);
}
