// Reading cell tracks from CSV (celltrackR's read.tracks.csv shape: one row per point,
// an id column, a time column, two or three position columns, optional polarization
// columns). Every problem is an io::config_error naming the file, the line and the column.
// TrackMate's spots export is recognised by its header (TRACK_ID, POSITION_X/Y/T): its
// columns become the defaults, its three extra header rows are skipped, and spots linked to
// no track are dropped and counted.
#pragma once

#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "cellpotts/analysis/tracks.hpp"

namespace cellpotts::io {

struct csv_track_columns {
  std::string id = "track_id";
  std::string time = "t";
  std::vector<std::string> position = {"x", "y"};
  std::vector<std::string> polarization;  ///< empty, or 2–3 columns
  double time_scale = 1.0;                ///< times are multiplied by this
  bool drop_one_point_tracks = true;      ///< else a one-point track is an error
};

struct csv_read_report {
  std::size_t rows = 0, tracks = 0, one_point_tracks_dropped = 0;
  std::size_t unlinked_spots_dropped = 0;  ///< TrackMate exports: spots in no track
};

[[nodiscard]] analysis::track_set read_tracks_csv(const std::string& path, const csv_track_columns& columns,
                                                  csv_read_report* report = nullptr);
/// The same from a stream; `source` names it in errors (the fuzz harness reads memory).
[[nodiscard]] analysis::track_set read_tracks_csv(std::istream& in, const std::string& source, const csv_track_columns& columns,
                                                  csv_read_report* report = nullptr);

/// Reads all of `text` as one number (std::from_chars: no spaces, no trailing characters);
/// false when it is not one. The value may be infinite or NaN: the caller decides.
[[nodiscard]] bool parse_double(std::string_view text, double& value) noexcept;

/// Splits one CSV line into fields (RFC 4180 quotes; "" inside quotes is a quote).
[[nodiscard]] std::vector<std::string> split_csv_line(const std::string& line);

}  // namespace cellpotts::io
