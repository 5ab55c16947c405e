"""Writes a CSV of tracks (track_id, t, x, y) as a TrackMate XML model file and as a TrackMate
spots CSV export (with its three extra header rows and one unlinked spot), in the layout
TrackMate 7 documents (https://imagej.net/plugins/trackmate/): used by tests/cli/test_analyze.sh
and tests/python to check that TrackMate input analyses like the CSV it came from.

usage: write_trackmate.py TRACKS.csv OUT.xml OUT_spots.csv FRAME_INTERVAL
"""
import csv
import sys


def main(tracks_csv, xml_path, spots_path, frame_interval):
    with open(tracks_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    tracks = {}
    for r in rows:
        tracks.setdefault(r["track_id"], []).append(r)

    def frame(p):
        return int(float(p["t"]) / frame_interval)

    with open(xml_path, "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n<TrackMate version="7.11.1">\n'
                '<Model spatialunits="micron" timeunits="sec">\n<AllSpots>\n')
        sid = 0
        ids = {}
        for tid, pts in tracks.items():
            for p in pts:
                ids[(tid, p["t"])] = sid
                f.write(f'<SpotsInFrame frame="{frame(p)}"><Spot ID="{sid}" POSITION_X="{p["x"]}" POSITION_Y="{p["y"]}" '
                        f'POSITION_Z="0" POSITION_T="{p["t"]}" FRAME="{frame(p)}"/></SpotsInFrame>\n')
                sid += 1
        f.write("</AllSpots>\n<AllTracks>\n")
        for k, (tid, pts) in enumerate(tracks.items()):
            f.write(f'<Track name="{tid}" TRACK_ID="{k}">\n')
            for a, b in zip(pts, pts[1:]):
                f.write(f'<Edge SPOT_SOURCE_ID="{ids[(tid, a["t"])]}" SPOT_TARGET_ID="{ids[(tid, b["t"])]}"/>\n')
            f.write("</Track>\n")
        f.write(f'</AllTracks>\n</Model>\n<Settings><ImageData timeinterval="{frame_interval}"/></Settings>\n</TrackMate>\n')
    with open(spots_path, "w") as f:
        f.write("LABEL,ID,TRACK_ID,QUALITY,POSITION_X,POSITION_Y,POSITION_Z,POSITION_T,FRAME\n")
        f.write("Label,Spot ID,Track ID,Quality,X,Y,Z,T,Frame\nLabel,Spot ID,Track ID,Quality,X,Y,Z,T,Frame\n")
        f.write(",,,(quality),(micron),(micron),(micron),(sec),\n")
        n = 0
        for tid, pts in tracks.items():
            for p in pts:
                f.write(f'ID{n},{n},{tid},1,{p["x"]},{p["y"]},0,{p["t"]},{frame(p)}\n')
                n += 1
        f.write(f"ID{n},{n},,1,3.0,4.0,0,24,1\n")  # a spot linked to no track


if __name__ == "__main__":
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]))
