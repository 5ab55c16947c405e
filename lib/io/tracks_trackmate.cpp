#include "cellpotts/io/tracks_trackmate.hpp"

#include <pugixml.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "cellpotts/io/files.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/io/tracks_csv.hpp"

namespace cellpotts::io {

namespace {

struct spot {
  double t = 0;
  analysis::point r{};
};

double number_attribute(const pugi::xml_node& n, const char* name, const std::string& where) {
  const pugi::xml_attribute a = n.attribute(name);
  if (!a) throw config_error(where + ": <" + n.name() + "> has no " + name);
  const std::string_view s = a.value();
  double v = 0;
  if (!parse_double(s, v) || !std::isfinite(v))
    throw config_error(where + ": <" + n.name() + "> " + name + " = '" + std::string(s) + "' is not a finite number");
  return v;
}

long long id_attribute(const pugi::xml_node& n, const char* name, const std::string& where) {
  const pugi::xml_attribute a = n.attribute(name);
  const std::string_view s = a.value();
  long long v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (!a || s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw config_error(where + ": <" + n.name() + "> " + name + " = '" + std::string(s) + "' is not an integer ID");
  return v;
}

}  // namespace

analysis::track_set read_trackmate_xml(const std::string& path, trackmate_report* report) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const io_error&) {
    throw config_error(path + ": cannot open the track file");
  }
  return parse_trackmate_xml(text, path, report);
}

analysis::track_set parse_trackmate_xml(std::string_view text, const std::string& source, trackmate_report* report) {
  pugi::xml_document doc;
  const pugi::xml_parse_result ok = doc.load_buffer(text.data(), text.size());
  if (!ok) throw config_error(source + ": not well-formed XML at byte " + std::to_string(ok.offset) + ": " + ok.description());
  const pugi::xml_node root = doc.child("TrackMate");
  const pugi::xml_node model = root.child("Model");
  if (!root || !model) throw config_error(source + ": not a TrackMate file (no <TrackMate><Model>)");
  trackmate_report rep;
  rep.spatial_units = model.attribute("spatialunits").value();
  rep.time_units = model.attribute("timeunits").value();
  // TrackMate's writer (TmXmlKeys.IMAGE_TIME_INTERVAL_ATTRIBUTE_NAME) names the frame interval
  // "timeinterval", in the Model's timeunits.
  if (const auto image = root.child("Settings").child("ImageData"); image && image.attribute("timeinterval"))
    rep.frame_interval = number_attribute(image, "timeinterval", source);

  std::map<long long, spot> spots;
  for (const auto frame : model.child("AllSpots").children("SpotsInFrame"))
    for (const auto s : frame.children("Spot")) {
      const long long id = id_attribute(s, "ID", source);
      const std::string where = source + ": spot " + std::to_string(id);
      spot p;
      p.r[0] = number_attribute(s, "POSITION_X", where);
      p.r[1] = number_attribute(s, "POSITION_Y", where);
      p.r[2] = s.attribute("POSITION_Z") ? number_attribute(s, "POSITION_Z", where) : 0.0;
      p.t = s.attribute("POSITION_T") ? number_attribute(s, "POSITION_T", where)
                                      : number_attribute(s, "FRAME", where) * (rep.frame_interval > 0 ? rep.frame_interval : 1.0);
      if (!spots.emplace(id, p).second) throw config_error(where + ": the spot ID appears twice");
    }
  rep.spots = spots.size();

  std::set<long long> filtered;
  for (const auto f : model.child("FilteredTracks").children("TrackID")) filtered.insert(id_attribute(f, "TRACK_ID", source));
  const bool has_filter = static_cast<bool>(model.child("FilteredTracks"));

  analysis::track_set set;
  set.dims = 2;
  for (const auto tr : model.child("AllTracks").children("Track")) {
    const std::string name = tr.attribute("name") ? tr.attribute("name").value() : "Track";
    const std::string where = source + ": track '" + name + "'";
    if (has_filter) {
      const long long tid = id_attribute(tr, "TRACK_ID", where);
      if (!filtered.contains(tid)) continue;
    }
    ++rep.tracks;
    // The graph of this track: successors and predecessors by spot ID, edges oriented in time.
    std::map<long long, std::vector<long long>> next, previous;
    std::vector<long long> members;
    for (const auto e : tr.children("Edge")) {
      long long a = id_attribute(e, "SPOT_SOURCE_ID", where), b = id_attribute(e, "SPOT_TARGET_ID", where);
      const auto ia = spots.find(a), ib = spots.find(b);
      if (ia == spots.end() || ib == spots.end())
        throw config_error(where + ": an edge names spot " + std::to_string(ia == spots.end() ? a : b) + ", which is not in AllSpots");
      if (ib->second.t < ia->second.t) std::swap(a, b);
      if (spots[a].t == spots[b].t) throw config_error(where + ": an edge joins spots " + std::to_string(a) + " and " +
                                                       std::to_string(b) + " at the same time");
      next[a].push_back(b);
      previous[b].push_back(a);
      members.push_back(a), members.push_back(b);
    }
    std::sort(members.begin(), members.end());
    members.erase(std::unique(members.begin(), members.end()), members.end());
    // A segment starts at every spot that is not the single successor of a single-successor spot.
    auto continues = [&](long long s) {  // s is the unique continuation of its unique predecessor
      const auto p = previous.find(s);
      return p != previous.end() && p->second.size() == 1 && next[p->second[0]].size() == 1;
    };
    for (long long s : members) {
      rep.splits += next[s].size() > 1;
      rep.merges += previous[s].size() > 1;
    }
    std::vector<long long> starts;
    for (long long s : members)
      if (!continues(s)) starts.push_back(s);
    std::sort(starts.begin(), starts.end(), [&](long long a, long long b) { return std::pair(spots[a].t, a) < std::pair(spots[b].t, b); });
    int k = 0;
    for (long long s : starts) {
      analysis::track piece;
      piece.id = name + "#" + std::to_string(++k);
      for (long long c = s;;) {
        piece.t.push_back(spots[c].t);
        piece.r.push_back(spots[c].r);
        const auto& n = next[c];
        if (n.size() != 1 || !continues(n[0])) break;
        c = n[0];
      }
      if (piece.size() < 2) {
        ++rep.one_point_segments_dropped;
        continue;
      }
      set.tracks.push_back(std::move(piece));
      ++rep.segments;
    }
  }
  if (set.tracks.empty()) throw config_error(source + ": no track with two or more linked spots");
  if (report) *report = rep;
  return set;
}

bool is_trackmate_csv_header(const std::string& header_line) {
  const auto h = split_csv_line(header_line);
  auto has = [&](const char* c) { return std::find(h.begin(), h.end(), c) != h.end(); };
  return has("TRACK_ID") && has("POSITION_X") && has("POSITION_Y") && has("POSITION_T");
}

}  // namespace cellpotts::io
