// Reading tracks from Fiji's TrackMate (docs/analysis.md §11): the XML model file it saves
// (spots with POSITION_X/Y/Z, POSITION_T and FRAME; tracks as lists of edges between spot
// IDs; the spatial and time units and the frame interval), and its CSV spots export (one
// header row of feature keys followed by three rows of names, short names and units).
//
// Merges and splits: a TrackMate track is a graph. It is cut into linear segments — maximal
// chains of spots in which every spot has at most one predecessor and one successor — and
// every segment becomes a track of its own, named "<track name>#<k>" (k in the order of the
// segments' first spot time, then spot ID). Branch points end a segment and start new ones,
// so no displacement ever spans two branches; the counts are reported. Only the tracks
// TrackMate lists as filtered (FilteredTracks) are read when the file has that list.
//
// Every problem is an io::config_error naming the file (and the element or line).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "cellpotts/analysis/tracks.hpp"

namespace cellpotts::io {

struct trackmate_report {
  std::string spatial_units, time_units;  ///< from the file (Model@spatialunits, @timeunits)
  double frame_interval = 0.0;            ///< Settings/ImageData@timeinterval, as TrackMate writes it (0: absent)
  std::size_t spots = 0;                  ///< spots in the file
  std::size_t tracks = 0;                 ///< tracks read (filtered ones if listed)
  std::size_t segments = 0;               ///< linear segments made from them
  std::size_t splits = 0, merges = 0;     ///< branch points cut
  std::size_t one_point_segments_dropped = 0;
};

/// TrackMate's XML model file (`.xml`).
[[nodiscard]] analysis::track_set read_trackmate_xml(const std::string& path, trackmate_report* report = nullptr);
/// The same from the file's text; `source` names it in errors (the fuzz harness).
[[nodiscard]] analysis::track_set parse_trackmate_xml(std::string_view text, const std::string& source,
                                                      trackmate_report* report = nullptr);

/// True when a CSV header line is TrackMate's spots export (TRACK_ID, POSITION_X, POSITION_T).
[[nodiscard]] bool is_trackmate_csv_header(const std::string& header_line);

}  // namespace cellpotts::io
