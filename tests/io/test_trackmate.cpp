// TrackMate input: the XML model file (spots, edge lists, filtered tracks, units, frame
// interval; splits and merges cut into linear segments) and the CSV spots export (extra
// header rows, unlinked spots). The files are written here in TrackMate's format.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "cellpotts/analysis/pipeline.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/io/tracks_csv.hpp"
#include "cellpotts/io/tracks_trackmate.hpp"
#include "support/catch.hpp"

namespace io = cellpotts::io;

namespace {

std::string spot(int id, int frame, double x, double y) {
  return "<Spot ID=\"" + std::to_string(id) + "\" name=\"ID" + std::to_string(id) + "\" QUALITY=\"1.0\" POSITION_X=\"" +
         std::to_string(x) + "\" POSITION_Y=\"" + std::to_string(y) + "\" POSITION_Z=\"0.0\" POSITION_T=\"" +
         std::to_string(frame * 30.0) + "\" FRAME=\"" + std::to_string(frame) + "\" RADIUS=\"5.0\" VISIBILITY=\"1\" />\n";
}
std::string edge(int a, int b) {
  return "<Edge SPOT_SOURCE_ID=\"" + std::to_string(a) + "\" SPOT_TARGET_ID=\"" + std::to_string(b) + "\" LINK_COST=\"1.0\" />\n";
}

// Track 0: spots 1 -> 2 -> 3 -> 4 (frames 0..3), edges listed in any orientation.
// Track 1: 10 -> 11, 11 splits into 12 and 13, 13 -> 14: segments [10, 11], [12] (dropped), [13, 14].
// Track 2: linked but not in FilteredTracks: ignored.
std::string model_file() {
  std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<TrackMate version=\"7.11.1\">\n";
  s += "<Model spatialunits=\"µm\" timeunits=\"sec\">\n<AllSpots nspots=\"11\">\n";
  s += "<SpotsInFrame frame=\"0\">\n" + spot(1, 0, 0, 0) + spot(10, 0, 50, 50) + spot(20, 0, 90, 90) + "</SpotsInFrame>\n";
  s += "<SpotsInFrame frame=\"1\">\n" + spot(2, 1, 1, 0) + spot(11, 1, 51, 50) + spot(21, 1, 91, 90) + "</SpotsInFrame>\n";
  s += "<SpotsInFrame frame=\"2\">\n" + spot(3, 2, 1, 1) + spot(12, 2, 52, 49) + spot(13, 2, 52, 51) + "</SpotsInFrame>\n";
  s += "<SpotsInFrame frame=\"3\">\n" + spot(4, 3, 2, 1) + spot(14, 3, 53, 52) + "</SpotsInFrame>\n";
  s += "</AllSpots>\n<AllTracks>\n";
  s += "<Track name=\"Track_0\" TRACK_ID=\"0\" NUMBER_SPOTS=\"4\">\n" + edge(1, 2) + edge(3, 2) + edge(3, 4) + "</Track>\n";
  s += "<Track name=\"Track_1\" TRACK_ID=\"1\" NUMBER_SPOTS=\"5\">\n" + edge(10, 11) + edge(11, 12) + edge(11, 13) + edge(13, 14) + "</Track>\n";
  s += "<Track name=\"Track_2\" TRACK_ID=\"2\" NUMBER_SPOTS=\"2\">\n" + edge(20, 21) + "</Track>\n";
  s += "</AllTracks>\n<FilteredTracks>\n<TrackID TRACK_ID=\"0\" />\n<TrackID TRACK_ID=\"1\" />\n</FilteredTracks>\n</Model>\n";
  s += "<Settings>\n<ImageData filename=\"cells.tif\" folder=\"\" width=\"512\" height=\"512\" nslices=\"1\" nframes=\"4\" "
       "pixelwidth=\"0.65\" pixelheight=\"0.65\" voxeldepth=\"1.0\" timeinterval=\"30.0\" />\n</Settings>\n";
  return s + "</TrackMate>\n";
}

}  // namespace

TEST_CASE("TrackMate XML: spots, edges, filtered tracks, units; a split is cut into segments", "[io][trackmate]") {
  io::trackmate_report rep;
  const auto set = io::parse_trackmate_xml(model_file(), "model.xml", &rep);
  CHECK(rep.spatial_units == "µm");
  CHECK(rep.time_units == "sec");
  CHECK(rep.frame_interval == 30.0);
  CHECK(rep.spots == 11);
  CHECK(rep.tracks == 2);  // Track_2 is not filtered
  CHECK(rep.splits == 1);
  CHECK(rep.merges == 0);
  CHECK(rep.one_point_segments_dropped == 1);
  REQUIRE(set.tracks.size() == 3);
  CHECK(set.tracks[0].id == "Track_0#1");
  REQUIRE(set.tracks[0].size() == 4);
  CHECK(set.tracks[0].t == std::vector<double>{0, 30, 60, 90});
  CHECK(set.tracks[0].r[3][0] == 2.0);
  CHECK(set.tracks[0].r[2][1] == 1.0);
  CHECK(set.tracks[1].id == "Track_1#1");
  CHECK(set.tracks[1].t == std::vector<double>{0, 30});
  CHECK(set.tracks[2].id == "Track_1#3");
  CHECK(set.tracks[2].t == std::vector<double>{60, 90});
  CHECK(set.tracks[2].r[1][1] == 52.0);
}

// tests/data/tracks/trackmate7_two_cells.xml: every element TrackMate 7's TmXmlWriter writes
// (Log, FeatureDeclarations, the Spot features, Edge features, Settings with its ImageData,
// detector, tracker and analyzers, GUIState, DisplaySettings), the interval as it writes it:
// ImageData@timeinterval (TmXmlKeys.IMAGE_TIME_INTERVAL_ATTRIBUTE_NAME), no frameinterval.
TEST_CASE("TrackMate XML as TrackMate 7 writes it: the frame interval from ImageData@timeinterval", "[io][trackmate]") {
  io::trackmate_report rep;
  const auto set = io::read_trackmate_xml(std::string(CELLPOTTS_TEST_DATA) + "/tracks/trackmate7_two_cells.xml", &rep);
  CHECK(rep.frame_interval == 30.0);
  CHECK(rep.spatial_units == "micron");
  CHECK(rep.time_units == "sec");
  CHECK(rep.spots == 8);
  CHECK(rep.tracks == 2);
  REQUIRE(set.tracks.size() == 2);
  CHECK(set.tracks[0].t == std::vector<double>{0, 30, 60, 90});
  CHECK(set.tracks[1].r[2][0] == 58.0);
  CHECK(set.tracks[1].r[2][1] == 43.5);
}

TEST_CASE("TrackMate XML: a merge is cut too; without FilteredTracks every track is read", "[io][trackmate]") {
  // 1 -> 2 and 5 -> 6 both continue into 3 -> 4: segments [1, 2], [5, 6], [3, 4].
  std::string s = "<TrackMate><Model spatialunits=\"pixel\" timeunits=\"frame\"><AllSpots><SpotsInFrame>";
  s += spot(1, 0, 0, 0) + spot(5, 0, 10, 0) + spot(2, 1, 1, 0) + spot(6, 1, 9, 0) + spot(3, 2, 5, 0) + spot(4, 3, 6, 0);
  s += "</SpotsInFrame></AllSpots><AllTracks><Track name=\"T\" TRACK_ID=\"7\">" + edge(1, 2) + edge(2, 3) + edge(5, 6) +
       edge(6, 3) + edge(4, 3) + "</Track></AllTracks></Model></TrackMate>";
  io::trackmate_report rep;
  const auto set = io::parse_trackmate_xml(s, "merge.xml", &rep);
  CHECK(rep.merges == 1);
  CHECK(rep.splits == 0);
  CHECK(rep.frame_interval == 0.0);
  REQUIRE(set.tracks.size() == 3);
  CHECK(set.tracks[0].r[0][0] == 0.0);
  CHECK(set.tracks[1].r[0][0] == 10.0);
  CHECK(set.tracks[2].t == std::vector<double>{60, 90});
  for (const auto& tr : set.tracks) CHECK(tr.size() == 2);  // no segment spans the branch point
}

TEST_CASE("TrackMate XML: bad files are config errors naming the file and what is wrong", "[io][trackmate]") {
  auto message = [](const std::string& text) -> std::string {
    try {
      (void)io::parse_trackmate_xml(text, "bad.xml");
    } catch (const io::config_error& e) {
      return e.what();
    }
    return "(accepted)";
  };
  CHECK_THAT(message("<TrackMate><Model>"), Catch::Contains("bad.xml: not well-formed XML"));
  CHECK_THAT(message("<Other/>"), Catch::Contains("not a TrackMate file"));
  std::string s = model_file();
  s.replace(s.find("POSITION_X=\"1.000000\""), 21, "POSITION_X=\"abc\"");
  CHECK_THAT(message(s), Catch::Contains("spot 2: <Spot> POSITION_X = 'abc' is not a finite number"));
  s = model_file();
  s.replace(s.find(edge(3, 4)), edge(3, 4).size(), edge(3, 99));
  CHECK_THAT(message(s), Catch::Contains("track 'Track_0': an edge names spot 99, which is not in AllSpots"));
}

TEST_CASE("TrackMate CSV spots export: its columns, three extra header rows, unlinked spots", "[io][trackmate]") {
  const std::string csv =
      "LABEL,ID,TRACK_ID,QUALITY,POSITION_X,POSITION_Y,POSITION_Z,POSITION_T,FRAME\n"
      "Label,Spot ID,Track ID,Quality,X,Y,Z,T,Frame\n"
      "Label,Spot ID,Track ID,Quality,X,Y,Z,T,Frame\n"
      ",,,(quality),(micron),(micron),(micron),(sec),\n"
      "ID1,1,0,1,0.0,0.0,0,0,0\n"
      "ID2,2,0,1,1.0,0.0,0,30,1\n"
      "ID9,9,,1,7.0,7.0,0,30,1\n"
      "ID3,3,0,1,1.0,1.0,0,60,2\n";
  std::istringstream in(csv);
  io::csv_read_report rep;
  const auto set = io::read_tracks_csv(in, "spots.csv", io::csv_track_columns{}, &rep);
  CHECK(rep.unlinked_spots_dropped == 1);
  REQUIRE(set.tracks.size() == 1);
  CHECK(set.tracks[0].id == "0");
  CHECK(set.tracks[0].t == std::vector<double>{0, 30, 60});
  CHECK(set.tracks[0].r[2][1] == 1.0);
}

TEST_CASE("TrackMate XML with a gap and a split analyses exactly like the same segments as CSV", "[io][trackmate]") {
  // Track 0: frames 0..30 without frame 7 (a gap-closing link 6 -> 8). Track 1: frames 0..15,
  // then a split into two branches over frames 16..30. Positions: a deterministic wiggle.
  auto x_of = [](int id, int f) { return 0.7 * f + 3.0 * std::sin(0.37 * f + id); };
  auto y_of = [](int id, int f) { return 0.2 * f * f / 30.0 + 2.0 * std::cos(0.51 * f + 2 * id); };
  std::string spots, edges0, edges1;
  std::string csv = "track_id,t,x,y\n";
  int next_id = 0;
  std::vector<std::vector<std::string>> frames(31);
  auto add_spot = [&](int branch, int f) {
    const int id = next_id++;
    frames[static_cast<std::size_t>(f)].push_back(spot(id, f, x_of(branch, f), y_of(branch, f)));
    return id;
  };
  auto csv_row = [&](const std::string& track, int branch, int f) {
    csv += track + "," + std::to_string(f * 30.0) + "," + std::to_string(x_of(branch, f)) + "," + std::to_string(y_of(branch, f)) + "\n";
  };
  int prev = -1;
  for (int f = 0; f <= 30; ++f) {
    if (f == 7) continue;
    const int id = add_spot(0, f);
    if (prev >= 0) edges0 += edge(prev, id);
    prev = id;
    csv_row("Track_0#1", 0, f);
  }
  prev = -1;
  int split = -1;
  for (int f = 0; f <= 15; ++f) {
    const int id = add_spot(1, f);
    if (prev >= 0) edges1 += edge(prev, id);
    prev = split = id;
    csv_row("Track_1#1", 1, f);
  }
  for (int branch : {2, 3}) {
    prev = split;
    for (int f = 16; f <= 30; ++f) {
      const int id = add_spot(branch, f);
      edges1 += edge(prev, id);
      prev = id;
      csv_row("Track_1#" + std::to_string(branch), branch, f);
    }
  }
  for (std::size_t f = 0; f < frames.size(); ++f) {
    spots += "<SpotsInFrame frame=\"" + std::to_string(f) + "\">\n";
    for (const auto& s : frames[f]) spots += s;
    spots += "</SpotsInFrame>\n";
  }
  const std::string xml = "<?xml version=\"1.0\"?>\n<TrackMate version=\"7.11.1\">\n<Model spatialunits=\"micron\" timeunits=\"sec\">\n"
                          "<AllSpots>\n" + spots + "</AllSpots>\n<AllTracks>\n<Track name=\"Track_0\" TRACK_ID=\"0\">\n" + edges0 +
                          "</Track>\n<Track name=\"Track_1\" TRACK_ID=\"1\">\n" + edges1 + "</Track>\n</AllTracks>\n</Model>\n"
                          "<Settings><ImageData timeinterval=\"30.0\"/></Settings>\n</TrackMate>\n";
  io::trackmate_report rep;
  auto from_xml = io::parse_trackmate_xml(xml, "gap-split.xml", &rep);
  CHECK(rep.splits == 1);
  REQUIRE(from_xml.tracks.size() == 4);  // Track_0 whole (gap kept), Track_1 before the split and its two branches
  const std::string path = "trackmate_gap_split_test.csv";
  { std::ofstream(path) << csv; }
  auto from_csv = io::read_tracks_csv(path, {});
  std::remove(path.c_str());
  REQUIRE(from_csv.tracks.size() == 4);
  for (std::size_t k = 0; k < 4; ++k) {
    INFO(k);
    CHECK(from_xml.tracks[k].id == from_csv.tracks[k].id);
    CHECK(from_xml.tracks[k].t == from_csv.tracks[k].t);
    REQUIRE(from_xml.tracks[k].size() == from_csv.tracks[k].size());
    for (std::size_t i = 0; i < from_csv.tracks[k].size(); ++i)
      for (int c = 0; c < 2; ++c)  // both through std::to_string's 6 decimals
        CHECK(from_xml.tracks[k].r[i][static_cast<std::size_t>(c)] == from_csv.tracks[k].r[i][static_cast<std::size_t>(c)]);
  }
  // The whole analysis, gap kept as a time difference: identical numbers.
  namespace an = cellpotts::analysis;
  an::pipeline_options o;
  o.bootstrap = 20;
  from_xml.dt = from_csv.dt = 30.0;
  const auto a = an::run_pipeline(from_xml, {}, o), b = an::run_pipeline(from_csv, {}, o);
  REQUIRE(a.msd.size() == b.msd.size());
  for (std::size_t i = 0; i < a.msd.size(); ++i) {
    CHECK(a.msd[i].value == b.msd[i].value);
    CHECK(a.msd[i].windows == b.msd[i].windows);
  }
  CHECK(a.gaps.gaps == 1);
  CHECK(a.modified.D == b.modified.D);
  CHECK(a.modified.S == b.modified.S);
  CHECK(a.ci->S.low == b.ci->S.low);
}
