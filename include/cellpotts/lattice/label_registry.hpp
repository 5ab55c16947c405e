// The registry of a lattice's names: compartment types (what the J tables are indexed by), cells,
// and labels (one compartment of one cell, or a piece of the environment), with the reuse of
// released labels. It knows nothing of sites: the lattice owns one and keeps its per-label
// arrays (volumes, centres, members) the same length as the label table.
#pragma once

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cellpotts/core/checks.hpp"

namespace cellpotts {

/// A cell. `environment` owns medium, outside and frozen walls; it never forms a cluster.
enum class cell_id : std::uint32_t {};
inline constexpr cell_id environment{0};

/// A compartment type (medium, substrate, cytoplasm, …): what the J tables are indexed by.
enum class type_id : std::uint8_t {};
inline constexpr type_id medium_type{0};
/// Reserved type of the halo beyond a bounded axis: frozen, zero interface energy.
inline constexpr type_id outside_type{1};

[[nodiscard]] constexpr std::size_t index_of(type_id t) noexcept { return static_cast<std::size_t>(t); }
[[nodiscard]] constexpr std::uint32_t index_of(cell_id c) noexcept { return static_cast<std::uint32_t>(c); }

struct label_info {
  cell_id cell;
  type_id type;
  bool frozen;
};

template <std::unsigned_integral Label>
class label_registry {
 public:
  static constexpr Label medium = 0;
  static constexpr Label outside = 1;

  label_registry() {
    types_.push_back({"medium", false});
    types_.push_back({"outside", true});
    info_.push_back({environment, medium_type, false});
    info_.push_back({environment, outside_type, true});
  }

  // ----- types and cells -----------------------------------------------------------------
  type_id add_type(std::string name, bool frozen = false) {
    if (types_.size() >= 255) throw std::length_error("too many cell types");
    types_.push_back({std::move(name), frozen});
    return type_id(static_cast<std::uint8_t>(types_.size() - 1));
  }
  [[nodiscard]] std::size_t type_count() const noexcept { return types_.size(); }
  [[nodiscard]] const std::string& type_name(type_id t) const { return types_.at(index_of(t)).name; }
  [[nodiscard]] bool type_frozen(type_id t) const { return types_.at(index_of(t)).frozen; }

  cell_id new_cell() noexcept { return cell_id(++last_cell_); }
  /// The highest cell number handed out by new_cell().
  [[nodiscard]] std::uint32_t last_cell() const noexcept { return last_cell_; }

  // ----- labels --------------------------------------------------------------------------
  /// A label for compartment `type` of `cell`: the most recently released one if any, else a
  /// new one at the end of the table (size() grows by one). Frozen-ness follows the type.
  Label add(cell_id cell, type_id type) {
    if (index_of(type) >= types_.size() || type == outside_type)
      throw std::invalid_argument("add_compartment: unknown or reserved type");
    const label_info i{cell, type, types_[index_of(type)].frozen};
    if (!free_.empty()) {
      const Label l = free_.back();
      free_.pop_back();
      info_[l] = i;
      link(l);
      ++version_;
      return l;
    }
    if (info_.size() > std::numeric_limits<Label>::max())
      throw std::length_error("add_compartment: label type too small for this many compartments");
    info_.push_back(i);
    ++version_;
    link(static_cast<Label>(info_.size() - 1));
    return static_cast<Label>(info_.size() - 1);
  }
  /// How many more labels add() can hand out: the released ones and those the width has left.
  [[nodiscard]] std::size_t room() const noexcept {
    return free_.size() + (std::size_t{std::numeric_limits<Label>::max()} + 1 - info_.size());
  }
  /// The labels of cell `c` (its compartments), in label order; none for the environment.
  /// O(compartments of the cell): each cell's labels are kept in a list of their own.
  [[nodiscard]] std::vector<Label> labels_of(cell_id c) const {
    std::vector<Label> out;
    if (c == environment || index_of(c) >= first_.size()) return out;
    for (Label l = first_[index_of(c)]; l != no_label; l = next_[l]) out.push_back(l);
    std::sort(out.begin(), out.end());
    return out;
  }
  /// Gives label `l` (a compartment in use, not a reserved one) the type `t`, of the same
  /// frozen-ness (the lattice's boundary set depends on it).
  void set_type(Label l, type_id t) {
    if (l <= outside || l >= info_.size() || (info_[l].cell == environment && info_[l].type == medium_type))
      throw std::invalid_argument("set_type: label " + std::to_string(l) + " is not a compartment in use");
    if (index_of(t) >= types_.size() || t == outside_type || t == medium_type)
      throw std::invalid_argument("set_type: type " + std::to_string(index_of(t)) + " is unknown or reserved");
    if (types_[index_of(t)].frozen != info_[l].frozen)
      throw std::invalid_argument("set_type: " + types_[index_of(t)].name + " is " + (info_[l].frozen ? "not " : "") +
                                  "frozen, label " + std::to_string(l) + " is" + (info_[l].frozen ? "" : " not") +
                                  " (a change of frozen-ness is not supported)");
    info_[l].type = t;
    ++version_;
  }
  /// Refuses what release() cannot take: a reserved, unknown or already released label.
  void require_releasable(Label l) const {
    if (l <= outside || l >= info_.size()) throw std::invalid_argument("release_compartment: bad label");
    if (info_[l].cell == environment && info_[l].type == medium_type) throw std::logic_error("release_compartment: already free");
  }
  /// Marks `l` free for add() to reuse (require_releasable first).
  void release(Label l) {
    require_releasable(l);
    unlink(l);
    info_[l] = {environment, medium_type, false};
    free_.push_back(l);
    ++version_;
  }

  /// Changes whenever a label is added, released or reused: the key of terms' per-label caches.
  [[nodiscard]] std::uint64_t version() const noexcept { return version_; }
  /// Labels waiting to be reused, in reuse order (the last is taken first).
  [[nodiscard]] const std::vector<Label>& free_labels() const noexcept { return free_; }
  [[nodiscard]] std::size_t size() const noexcept { return info_.size(); }
  [[nodiscard]] bool contains(Label l) const noexcept { return l < info_.size(); }
  /// Unchecked (CELLPOTTS_ASSERT only): for hot loops.
  [[nodiscard]] const label_info& operator[](Label l) const noexcept {
    CELLPOTTS_ASSERT(l < info_.size(), "a label of this lattice");
    return info_[l];
  }
  [[nodiscard]] const label_info* data() const noexcept { return info_.data(); }

  // ----- a saved state -------------------------------------------------------------------
  /// Checks a saved label table against the registered types: the reserved labels unchanged,
  /// every type known and frozen as registered, cell numbers up to `last_cell`, the free list
  /// made of distinct free labels. Returns per label whether it is free; std::invalid_argument
  /// names what does not fit.
  [[nodiscard]] std::vector<std::uint8_t> check_saved(const std::vector<label_info>& info, const std::vector<Label>& free,
                                                      std::uint32_t last_cell) const {
    auto invalid = [](const std::string& what) { throw std::invalid_argument(what); };
    if (info.size() < 2 || info.size() - 1 > std::numeric_limits<Label>::max())
      invalid("a label table of " + std::to_string(info.size()) + " labels");
    if (info[medium].cell != environment || info[medium].type != medium_type || info[medium].frozen ||
        info[outside].cell != environment || info[outside].type != outside_type || !info[outside].frozen)
      invalid("the reserved labels medium and outside are changed");
    for (std::size_t l = 2; l < info.size(); ++l) {
      const auto& i = info[l];
      if (index_of(i.type) >= types_.size() || i.type == outside_type) invalid("label " + std::to_string(l) + " has an unknown type");
      if (i.frozen != types_[index_of(i.type)].frozen) invalid("label " + std::to_string(l) + " is frozen unlike its type");
      if (index_of(i.cell) > last_cell) invalid("label " + std::to_string(l) + " has a cell number above the last one");
    }
    std::vector<std::uint8_t> is_free(info.size(), 0);
    for (const Label l : free) {
      if (l <= outside || l >= info.size() || is_free[l] || info[l].cell != environment || info[l].type != medium_type)
        invalid("the list of labels waiting for reuse");
      is_free[l] = 1;
    }
    return is_free;
  }
  /// Replaces the label table by a saved one (check_saved first).
  void restore(std::vector<label_info> info, std::vector<Label> free, std::uint32_t last_cell) {
    info_ = std::move(info);
    free_ = std::move(free);
    last_cell_ = last_cell;
    first_.clear();
    next_.clear();
    for (std::size_t l = 2; l < info_.size(); ++l) link(static_cast<Label>(l));
    ++version_;
  }

 private:
  struct type_record {
    std::string name;
    bool frozen;
  };
  std::vector<type_record> types_;
  std::vector<label_info> info_;
  /// Each cell's labels as a list: first_[cell] its first label, next_[label] the next one
  /// (no_label ends it; label 0, the medium, is never a cell's).
  void link(Label l) {
    const cell_id c = info_[l].cell;
    if (c == environment) return;
    if (next_.size() < info_.size()) next_.resize(info_.size(), no_label);
    if (first_.size() <= index_of(c)) first_.resize(std::size_t{index_of(c)} + 1, no_label);
    next_[l] = first_[index_of(c)];
    first_[index_of(c)] = l;
  }
  void unlink(Label l) {
    const cell_id c = info_[l].cell;
    if (c == environment) return;
    Label* at = &first_[index_of(c)];
    while (*at != l) at = &next_[*at];
    *at = next_[l];
    next_[l] = no_label;
  }
  static constexpr Label no_label = 0;
  std::vector<Label> free_;
  std::vector<Label> first_;  ///< by cell number
  std::vector<Label> next_;   ///< by label
  std::uint64_t version_ = 0;
  std::uint32_t last_cell_ = 0;
};

}  // namespace cellpotts
