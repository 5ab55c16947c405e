#include <algorithm>
#include <set>

#include "cellpotts/lattice/stencil.hpp"
#include "support/catch.hpp"

namespace cp = cellpotts;

// Compile-time conformance: sizes of every order in 2D and 3D.
static_assert(cp::stencil<3, 1>.size() == 6 && cp::stencil<3, 2>.size() == 18);
static_assert(cp::stencil<3, 3>.size() == 26 && cp::stencil<3, 4>.size() == 32);
static_assert(cp::stencil<2, 1>.size() == 4 && cp::stencil<2, 2>.size() == 8);
static_assert(cp::stencil<2, 3>.size() == 12 && cp::stencil<2, 4>.size() == 20);

namespace {
template <std::size_t Dim, int Order>
void check_stencil() {
  const auto& st = cp::stencil<Dim, Order>;
  std::set<cp::offset<Dim>> seen(st.begin(), st.end());
  REQUIRE(seen.size() == st.size());  // no duplicates
  int max_len = 0;
  for (const auto& o : st) {
    cp::offset<Dim> neg{};
    for (std::size_t a = 0; a < Dim; ++a) neg[a] = -o[a];
    CHECK(seen.count(neg) == 1);  // symmetric: every bond is seen from both ends
    int l = 0;
    for (int c : o) l += c * c;
    CHECK(l > 0);
    max_len = std::max(max_len, l);
  }
  // Order n contains every offset of squared length <= its largest one (brute force).
  int count = 0;
  if constexpr (Dim == 3) {
    for (int x = -3; x <= 3; ++x)
      for (int y = -3; y <= 3; ++y)
        for (int z = -3; z <= 3; ++z) {
          const int l = x * x + y * y + z * z;
          count += l > 0 && l <= max_len;
        }
  } else {
    for (int x = -3; x <= 3; ++x)
      for (int y = -3; y <= 3; ++y) {
        const int l = x * x + y * y;
        count += l > 0 && l <= max_len;
      }
  }
  CHECK(count == static_cast<int>(st.size()));
}
}  // namespace

TEST_CASE("stencils are complete shells, symmetric and duplicate-free", "[stencil]") {
  check_stencil<3, 1>();
  check_stencil<3, 2>();
  check_stencil<3, 3>();
  check_stencil<3, 4>();
  check_stencil<2, 1>();
  check_stencil<2, 2>();
  check_stencil<2, 3>();
  check_stencil<2, 4>();
  CHECK(cp::stencil_of_order<3>(4).size() == 32);
  CHECK(cp::stencil_of_order<2>(4).size() == 20);
  CHECK(cp::stencil_of_order<3>(5).empty());
}

TEST_CASE("3D order 4 has the squared lengths 1, 2, 3, 4 and 2D order 4 has 1, 2, 4, 5", "[stencil]") {
  std::set<int> l3, l2;
  for (const auto& o : cp::stencil<3, 4>) l3.insert(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
  for (const auto& o : cp::stencil<2, 4>) l2.insert(o[0] * o[0] + o[1] * o[1]);
  CHECK(l3 == std::set<int>{1, 2, 3, 4});
  CHECK(l2 == std::set<int>{1, 2, 4, 5});
}
