// MSD and displacement statistics against celltrackR 1.2.2 and trackpy on real tracks
// (tests/data), and the FFT engine against the direct sum.
#include <cmath>

#include "cellpotts/analysis/msd.hpp"
#include "cellpotts/core/random.hpp"
#include "support/catch.hpp"
#include "support/reference_data.hpp"

namespace a = cellpotts::analysis;
namespace t = cellpotts::testing;

namespace {
/// Every row of `ref` (lag column `lag_col`) matches `ours` in value (1e-12 relative) and count.
void require_match(const std::vector<a::msd_row>& ours, const t::table& ref, const std::string& lag_col,
                   const std::string& value_col, const std::string& count_col, double tolerance = 1e-12) {
  std::map<std::int64_t, const a::msd_row*> by_lag;
  for (const auto& r : ours) by_lag[r.lag] = &r;
  REQUIRE(ref.rows() > 5);
  double worst = 0;
  for (std::size_t i = 0; i < ref.rows(); ++i) {
    const auto k = static_cast<std::int64_t>(ref[lag_col][i]);
    INFO("lag " << k);
    REQUIRE(by_lag.count(k) == 1);
    worst = std::fmax(worst, t::relative_difference(by_lag[k]->value, ref[value_col][i]));
    if (!count_col.empty()) REQUIRE(by_lag[k]->windows == static_cast<std::uint64_t>(ref[count_col][i]));
  }
  CHECK(worst < tolerance);
}
}  // namespace

TEST_CASE("pooled MSD equals celltrackR's aggregate(squareDisplacement)", "[analysis][msd]") {
  for (const std::string name : {"TCells", "Neutrophils"}) {
    INFO(name);
    const auto s = t::read_tracks(name + ".csv");
    const auto ref = t::read_table(t::test_data("reference/celltrackR/" + name + "_msd_overlapping_mean_se.csv"));
    require_match(a::msd(s), ref, "i", "mean", "ntracks");
  }
}

TEST_CASE("non-overlapping and prefix MSD equal celltrackR's", "[analysis][msd]") {
  for (const std::string name : {"TCells", "Neutrophils"}) {
    INFO(name);
    const auto s = t::read_tracks(name + ".csv");
    const auto non = t::read_table(t::test_data("reference/celltrackR/" + name + "_msd_nonoverlapping.csv"));
    const auto pre = t::read_table(t::test_data("reference/celltrackR/" + name + "_msd_prefixes.csv"));
    require_match(a::msd_nonoverlapping(s, 200), non, "i", "value", "ntracks");
    require_match(a::msd_prefix(s, 200), pre, "i", "value", "ntracks");
  }
}

TEST_CASE("time-lag MSD on gapped raw tracks equals the pooled time-lag reference; split equals repairGaps",
          "[analysis][msd][gaps]") {
  for (const std::string name : {"TCellsRaw", "NeutrophilsRaw"}) {
    INFO(name);
    const auto s = t::read_tracks(name + "_3d.csv", true);
    a::gap_report rep;
    (void)a::apply_gap_policy(s, a::gap_policy::time_lags, 1e-3, &rep);
    CHECK(rep.gaps > 0);
    const auto ref = t::read_table(t::test_data("reference/celltrackR-gaps/" + name + "_xy_msd_timelag_trackpy_vs_celltrackR.csv"));
    require_match(a::msd(s), ref, "i", "pooled_timelag_numpy", "");
    const auto split = a::apply_gap_policy(s, a::gap_policy::split, 1e-3);
    const auto ref_split = t::read_table(t::test_data("reference/celltrackR-gaps/" + name + "_xy_msd_repairGaps_split_celltrackR.csv"));
    require_match(a::msd(split), ref_split, "i", "value", "ntracks");
    // celltrackR's index lags differ from both across gaps: we never produce them.
    const auto index_lag = t::read_table(t::test_data("reference/celltrackR-gaps/" + name + "_xy_msd_indexlag_celltrackR.csv"));
    CHECK(t::relative_difference(a::msd(s).front().value, index_lag["value"][0]) > 1e-4);
  }
}

TEST_CASE("weighted and per-track conventions reproduce trackpy's emsd and imsd mean", "[analysis][msd][trackpy]") {
  for (const std::string name : {"TCells", "Neutrophils"}) {
    INFO(name);
    const auto s = t::read_tracks(name + ".csv");
    const auto ref = t::read_table(t::test_data("reference/trackpy/" + name + "_trackpy_emsd_vs_celltrackR.csv"));
    const auto weighted = a::msd(s, {a::msd_convention::weighted});
    const auto per_track = a::msd(s, {a::msd_convention::per_track});
    require_match(weighted, ref, "i", "emsd_trackpy", "", 1e-10);
    require_match(per_track, ref, "i", "imsd_unweighted_mean_over_tracks", "", 1e-10);
    for (std::size_t i = 0; i < ref.rows(); ++i) {
      const auto k = static_cast<std::size_t>(ref["i"][i]);
      REQUIRE(weighted[k - 1].lag == static_cast<std::int64_t>(k));
      CHECK(t::relative_difference(weighted[k - 1].effective_n, ref["N_eff_trackpy"][i]) < 1e-10);
    }
  }
}

TEST_CASE("mean displacement and direction autocorrelation equal celltrackR's", "[analysis][msd]") {
  for (const std::string name : {"TCells", "Neutrophils"}) {
    INFO(name);
    const auto s = t::read_tracks(name + ".csv");
    const auto md = t::read_table(t::test_data("reference/celltrackR/" + name + "_mean_displacement.csv"));
    const auto dac = t::read_table(t::test_data("reference/celltrackR/" + name + "_direction_autocorr.csv"));
    require_match(a::mean_displacement(s, 200), md, "i", "value", "ntracks");
    require_match(a::direction_autocorrelation(s, 200), dac, "i", "value", "ntracks");
  }
}

TEST_CASE("the FFT engine equals the direct sum, gaps included", "[analysis][msd][fft]") {
  cellpotts::rng g(17);
  a::track tr;
  tr.id = "long";
  double x = 0, y = 0, tt = 0;
  for (int i = 0; i < 6000; ++i) {
    tt += (cellpotts::uniform01(g) < 0.05) ? 3.0 : 1.0;  // 5 % gaps of two missing frames
    x += cellpotts::standard_normal(g) + 0.1;
    y += cellpotts::standard_normal(g);
    tr.t.push_back(tt);
    tr.r.push_back({1000 + x, -500 + y, 0});
  }
  for (int dims : {2, 3}) {
    const auto direct = a::square_displacement_sums(tr, dims, 1.0, 0, 1e-3, a::msd_method::direct);
    const auto fft = a::square_displacement_sums(tr, dims, 1.0, 0, 1e-3, a::msd_method::fft);
    REQUIRE(direct.count == fft.count);
    double worst = 0;
    for (std::size_t k = 1; k < direct.sum.size(); ++k)
      if (direct.count[k]) worst = std::fmax(worst, t::relative_difference(fft.sum[k], direct.sum[k]));
    CHECK(worst < 1e-9);
  }
}
