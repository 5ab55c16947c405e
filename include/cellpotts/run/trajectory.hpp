// Trajectories of any named groups of labels (a compartment, a cell, a union of a cell's
// compartments): the volume and unwrapped centre of mass of each group, one CSV row per
// sample, optionally each group's surface — the observer any model can use (`cellpotts run`
// writes its rows in this format). Header-only, standard library only.
//
//   run::trajectory_recorder rec(lat, run::each_cell(lat));
//   run::run_until(stepper, 10000, run::on(run::every{10}, std::ref(rec)));
//   std::ofstream("trajectory.csv") << rec.csv();
//
// Columns: mcs, then per group V_<name>, x_<name>, y_<name>[, z_<name>][, S_<name>]; positions
// with six decimals, "nan" for an empty group.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/lattice/stencil.hpp"

namespace cellpotts::run {

template <std::size_t Dim>
struct group_sample {
  std::int64_t volume = 0;
  std::array<double, Dim> com{};  ///< NaN when the group is empty
  std::int64_t surface = -1;      ///< face bonds to sites outside the group; -1: not sampled
};

/// The header of a trajectory of groups `names` in `Dim` dimensions (with S_<name> columns
/// when `surfaces`).
template <std::size_t Dim>
std::string trajectory_header(const std::vector<std::string>& names, bool surfaces = false) {
  static const char* axis[] = {"x_", "y_", "z_"};
  std::string h = "mcs";
  for (const auto& n : names) {
    h += ",V_" + n;
    for (std::size_t a = 0; a < Dim; ++a) h += std::string(",") + axis[a] + n;
    if (surfaces) h += ",S_" + n;
  }
  return h + "\n";
}

/// One row: the MCS, then volume and centre of every group.
template <std::size_t Dim>
std::string trajectory_row(std::uint64_t mcs, std::span<const group_sample<Dim>> groups) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%llu", static_cast<unsigned long long>(mcs));
  std::string row = buf;
  for (const auto& g : groups) {
    std::snprintf(buf, sizeof buf, ",%lld", static_cast<long long>(g.volume));
    row += buf;
    for (double x : g.com) {
      if (std::isnan(x)) std::snprintf(buf, sizeof buf, ",nan");
      else std::snprintf(buf, sizeof buf, ",%.6f", x);
      row += buf;
    }
    if (g.surface >= 0) {
      std::snprintf(buf, sizeof buf, ",%lld", static_cast<long long>(g.surface));
      row += buf;
    }
  }
  return row + '\n';
}

/// Volume and unwrapped centre of mass of a union of labels.
template <class Lattice>
group_sample<Lattice::dimension> sample(const Lattice& lat, std::span<const typename Lattice::label_type> labels) {
  group_sample<Lattice::dimension> s;
  for (auto l : labels) s.volume += lat.volume(l);
  if (s.volume == 0) s.com.fill(std::nan(""));
  else s.com = lat.center_of_mass(labels);
  return s;
}

/// The surface of a union of labels: face bonds from its sites to sites outside it (the
/// lattice's outside beyond a bounded border excluded), over its members when the lattice
/// tracks them, else over every site.
template <class Lattice>
std::int64_t surface_of(const Lattice& lat, std::span<const typename Lattice::label_type> labels) {
  const auto faces = lat.geo().linear_offsets(stencil<Lattice::dimension, 1>);
  const auto in = [&](typename Lattice::label_type l) { return std::find(labels.begin(), labels.end(), l) != labels.end(); };
  std::int64_t n = 0;
  const auto count = [&](site_index s) {
    for (const auto d : faces) {
      const auto u = lat[static_cast<site_index>(static_cast<std::int64_t>(s) + d)];
      n += u != Lattice::outside && !in(u);
    }
  };
  if (lat.tracks_members()) {
    for (const auto l : labels)
      for (const site_index s : lat.members(l)) count(s);
  } else {
    lat.for_each_site([&](site_index s) {
      if (in(lat[s])) count(s);
    });
  }
  return n;
}

template <class Lattice>
using label_groups = std::vector<std::pair<std::string, std::vector<typename Lattice::label_type>>>;

/// One group per cell (all its compartments), named cell<number>.
template <class Lattice>
label_groups<Lattice> each_cell(const Lattice& lat) {
  label_groups<Lattice> out;
  std::vector<std::size_t> slot;
  for (std::size_t l = 2; l < lat.label_count(); ++l) {
    const auto label = static_cast<typename Lattice::label_type>(l);
    const auto c = index_of(lat.cell_of(label));
    if (lat.cell_of(label) == environment) continue;
    if (c >= slot.size()) slot.resize(c + 1, static_cast<std::size_t>(-1));
    if (slot[c] == static_cast<std::size_t>(-1)) slot[c] = out.size(), out.push_back({"cell" + std::to_string(c), {}});
    out[slot[c]].second.push_back(label);
  }
  return out;
}

/// An observer action that samples the groups: run::on(trigger, std::ref(recorder)).
template <class Lattice>
class trajectory_recorder {
 public:
  /// `surfaces`: an S_<name> column per group too (surface_of: a walk over the group's sites).
  trajectory_recorder(const Lattice& lat, label_groups<Lattice> groups, bool surfaces = false)
      : lat_(lat), groups_(std::move(groups)), surfaces_(surfaces) {
    std::vector<std::string> names;
    for (const auto& g : groups_) names.push_back(g.first);
    header_ = trajectory_header<Lattice::dimension>(names, surfaces_);
  }
  template <class Stepper>
  void operator()(const Stepper&, std::uint64_t t) {
    record(t);
  }
  void record(std::uint64_t t) {
    std::vector<group_sample<Lattice::dimension>> samples;
    for (const auto& g : groups_) {
      const std::span<const typename Lattice::label_type> labels(g.second);
      samples.push_back(sample(lat_, labels));
      if (surfaces_) samples.back().surface = surface_of(lat_, labels);
    }
    rows_ += trajectory_row<Lattice::dimension>(t, samples);
  }
  [[nodiscard]] const std::string& header() const noexcept { return header_; }
  [[nodiscard]] std::string csv() const { return header_ + rows_; }
  /// The rows recorded since the last take (for writing them out as a run goes).
  [[nodiscard]] std::string take_rows() { return std::exchange(rows_, {}); }

 private:
  const Lattice& lat_;
  label_groups<Lattice> groups_;
  bool surfaces_ = false;
  std::string header_, rows_;
};

}  // namespace cellpotts::run
