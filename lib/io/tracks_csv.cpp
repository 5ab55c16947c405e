#include "cellpotts/io/tracks_csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>

#include "cellpotts/io/files.hpp"
#include "cellpotts/io/tracks_trackmate.hpp"

namespace cellpotts::io {

bool parse_double(std::string_view s, double& v) noexcept {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') field += '"', ++i;
      else if (c == '"') quoted = false;
      else field += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(std::move(field));
      field.clear();
    } else if (c != '\r') {
      field += c;
    }
  }
  out.push_back(std::move(field));
  return out;
}

analysis::track_set read_tracks_csv(const std::string& path, const csv_track_columns& cols, csv_read_report* report) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw config_error(path + ": cannot open the track file");
  return read_tracks_csv(in, path, cols, report);
}

analysis::track_set read_tracks_csv(std::istream& in, const std::string& path, const csv_track_columns& given,
                                    csv_read_report* report) {
  csv_track_columns cols = given;
  if (cols.position.size() < 2 || cols.position.size() > 3)
    throw config_error(path + ": give 2 or 3 position columns (got " + std::to_string(cols.position.size()) + ")");
  if (!cols.polarization.empty() && cols.polarization.size() != cols.position.size())
    throw config_error(path + ": give as many polarization columns as position columns");
  std::string line;
  std::size_t line_no = 0;
  if (!std::getline(in, line) || line.find_first_not_of(" \t\r") == std::string::npos)
    throw config_error(path + ": empty file (expected a header line)");
  ++line_no;
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 byte-order mark (Excel's CSV export)
  // TrackMate's spots export: its own column names (unless the caller named others), three
  // more header rows (names, short names, units), and unlinked spots with an empty TRACK_ID.
  const bool trackmate = is_trackmate_csv_header(line);
  const csv_track_columns defaults;
  if (trackmate && cols.id == defaults.id && cols.time == defaults.time && cols.position == defaults.position) {
    cols.id = "TRACK_ID";
    cols.time = "POSITION_T";
    cols.position = {"POSITION_X", "POSITION_Y"};
  }
  std::size_t trackmate_header_rows = trackmate ? 3 : 0;
  const auto header = split_csv_line(line);
  auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    std::string have;
    for (const auto& h : header) have += (have.empty() ? "" : ", ") + h;
    throw config_error(path + ":1: no column '" + name + "' (columns: " + have + ")");
  };
  const std::size_t id_col = column(cols.id), t_col = column(cols.time);
  std::vector<std::size_t> pos_cols, pol_cols;
  for (const auto& p : cols.position) pos_cols.push_back(column(p));
  for (const auto& p : cols.polarization) pol_cols.push_back(column(p));

  analysis::track_set set;
  set.dims = static_cast<int>(cols.position.size());
  std::map<std::string, std::size_t> index;  // id -> track
  std::vector<std::size_t> last_line;
  csv_read_report rep;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto f = split_csv_line(line);
    const std::string where = path + ":" + std::to_string(line_no);
    if (f.size() != header.size())
      throw config_error(where + ": " + std::to_string(f.size()) + " fields, the header has " + std::to_string(header.size()));
    auto number = [&](std::size_t c) {
      const std::string& s = f[c];
      double v = 0;
      if (!parse_double(s, v)) throw config_error(where + ": column '" + header[c] + "': '" + s + "' is not a number");
      if (!std::isfinite(v)) throw config_error(where + ": column '" + header[c] + "': " + s + " (NaN or infinite)");
      return v;
    };
    if (trackmate_header_rows > 0) {  // TrackMate's extra header rows have text where numbers go
      --trackmate_header_rows;
      double probe = 0;
      if (!parse_double(f[t_col], probe)) continue;
      trackmate_header_rows = 0;
    }
    const std::string& id = f[id_col];
    if (id.empty() && trackmate) {  // a spot TrackMate linked to no track
      ++rep.unlinked_spots_dropped;
      continue;
    }
    if (id.empty()) throw config_error(where + ": column '" + header[id_col] + "': empty track id");
    const double t = number(t_col) * cols.time_scale;
    analysis::point r{}, pol{};
    for (std::size_t a = 0; a < pos_cols.size(); ++a) r[a] = number(pos_cols[a]);
    for (std::size_t a = 0; a < pol_cols.size(); ++a) pol[a] = number(pol_cols[a]);
    auto [it, fresh] = index.emplace(id, set.tracks.size());
    if (fresh) {
      set.tracks.push_back({id, {}, {}, {}});
      last_line.push_back(0);
    }
    auto& tr = set.tracks[it->second];
    if (!tr.t.empty() && t <= tr.t.back())
      throw config_error(where + ": column '" + header[t_col] + "': track '" + id + "' time " + f[t_col] +
                         (t == tr.t.back() ? " duplicates" : " is before") + " the time on line " +
                         std::to_string(last_line[it->second]));
    tr.t.push_back(t);
    tr.r.push_back(r);
    if (!pol_cols.empty()) tr.polarization.push_back(pol);
    last_line[it->second] = line_no;
    ++rep.rows;
  }
  if (set.tracks.empty()) throw config_error(path + ": no data rows after the header");
  std::vector<analysis::track> kept;
  for (auto& tr : set.tracks) {
    if (tr.size() >= 2) {
      kept.push_back(std::move(tr));
      continue;
    }
    if (!cols.drop_one_point_tracks)
      throw config_error(path + ": track '" + tr.id + "' has a single point (line " +
                         std::to_string(last_line[index[tr.id]]) + "); no displacement can be formed");
    ++rep.one_point_tracks_dropped;
  }
  if (kept.empty()) throw config_error(path + ": no track with two or more points");
  set.tracks = std::move(kept);
  rep.tracks = set.tracks.size();
  if (report) *report = rep;
  return set;
}

}  // namespace cellpotts::io
