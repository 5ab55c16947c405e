// The hand-written baseline: the paper cell's Hamiltonian (32-neighbour interface energy +
// volume) as one plain, non-generic function over the raw label array, with a dense
// label-pair J matrix — what one would write by hand for exactly this model. The generic
// hamiltonian<contact32, volume_constraint> must match it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cellpotts/model/crawling_cell/cell.hpp"

namespace cellpotts::bench {

class handwritten_energy {
 public:
  explicit handwritten_energy(const model::crawling_cell& c)
      : labels_(c.lat.label_count()), j_(labels_ * labels_), lambda_(labels_), target_(labels_) {
    for (std::size_t a = 0; a < labels_; ++a)
      for (std::size_t b = 0; b < labels_; ++b)
        j_[a * labels_ + b] = c.contact.pair(c.lat, static_cast<std::uint16_t>(a), static_cast<std::uint16_t>(b));
    for (std::size_t l = 0; l < labels_; ++l) {
      lambda_[l] = c.volume.lambda(l);
      target_[l] = c.volume.target(l);
    }
    offsets_ = c.lat.geo().linear_offsets(stencil<3, 4>);
  }

  double delta(const model::lattice3& lat, site_index target, std::uint16_t n, std::uint16_t o) const {
    const std::uint16_t* p = lat.data() + target;
    const double* jn = j_.data() + n * labels_;
    const double* jo = j_.data() + o * labels_;
    double e = 0.0;
    for (int k = 0; k < 32; ++k) {
      const std::uint16_t m = p[offsets_[k]];
      e += jn[m] - jo[m];
    }
    const double vn = static_cast<double>(lat.volume(n)), vo = static_cast<double>(lat.volume(o));
    e += lambda_[n] * (1.0 + 2.0 * (vn - target_[n])) + lambda_[o] * (1.0 - 2.0 * (vo - target_[o]));
    return e;
  }

 private:
  std::size_t labels_;
  std::vector<double> j_;
  std::vector<double> lambda_, target_;
  std::array<std::int32_t, 32> offsets_{};
};

}  // namespace cellpotts::bench
