#!/usr/bin/env python3
"""Writes the hand-made TAF-BW-layout fixture into the folder given as the first argument.

The build runs it (tests/CMakeLists.txt) into <build>/tests/fixtures/taf_signals; nothing it writes
is committed, since the files have the names and layout of a TAF-BW recording.

Two eastbound lanes (row 1: y 0..3 m, row 2: y 3..6 m), each split into an ingress lanelet
(x -50..0), a junction lanelet (x 0..20) and an egress lanelet (x 20..60); origin 49.0 N 8.4 E.
MAP lanes (rec.kml): 1 and 2 are the ingress lanes (stop line at x = 0), 11 and 12 the egress
lanes; 1 -> 11 is signal group 1, 2 -> 12 group 2; 30 -> 31 is a 1 m pedestrian-crossing stub
(group 3), 40 -> 11 starts 30 m off the road (group 4) and 50 -> 51 (group 2) starts and ends
in the junction lanelet of row 1. Tracks: a car (the ego), a Bike, a
Pedestrian, a Tram (unknown type), a parked Truck and two INTERACTION pedestrian/bicycle tracks.
"""
import math, os, sys

LAT0, LON0, R = 49.0, 8.4, 6378137.0
S = math.cos(math.radians(LAT0))


def latlon(x, y):
    lon = LON0 + math.degrees(x / (S * R))
    m0 = math.log(math.tan(math.pi / 4 + math.radians(LAT0) / 2))
    lat = math.degrees(2 * math.atan(math.exp(y / (S * R) + m0)) - math.pi / 2)
    return lat, lon


def write_osm(path):
    nodes, ways, rels = [], [], []
    def node(x, y):
        nodes.append((len(nodes) + 1,) + latlon(x, y))
        return len(nodes)
    def way(points):
        ways.append((100 + len(ways), [node(x, y) for x, y in points]))
        return ways[-1][0]
    xs = [(-50, 0), (0, 20), (20, 60)]
    lines = {y: [way([(a, y), (b, y)]) for a, b in xs] for y in (0.0, 3.0, 6.0)}
    for left_y, right_y in ((3.0, 0.0), (6.0, 3.0)):
        for i in range(3):
            rels.append((200 + len(rels), lines[left_y][i], lines[right_y][i]))
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<osm version="0.6" generator="g2dp fixture">\n')
        for i, lat, lon in nodes:
            f.write(f'  <node id="{i}" lat="{lat:.11f}" lon="{lon:.11f}"/>\n')
        for i, refs in ways:
            f.write(f'  <way id="{i}">\n')
            f.writelines(f'    <nd ref="{r}"/>\n' for r in refs)
            f.write('    <tag k="type" v="line_thin"/>\n  </way>\n')
        for i, left, right in rels:
            f.write(f'  <relation id="{i}">\n    <member type="way" ref="{left}" role="left"/>\n'
                    f'    <member type="way" ref="{right}" role="right"/>\n'
                    '    <tag k="type" v="lanelet"/>\n    <tag k="subtype" v="road"/>\n'
                    '  </relation>\n')
        f.write('</osm>\n')


def write_kml(path):
    lanes = [(1, [(0, 1.5), (-40, 1.5)], "11", "1"), (2, [(0, 4.5), (-40, 4.5)], "12", "2"),
             (11, [(20, 1.5), (55, 1.5)], "", ""), (12, [(20, 4.5), (55, 4.5)], "", ""),
             (30, [(5, -3), (5, -4)], "31", "3"), (31, [(5, 9), (5, 10)], "", ""),
             (40, [(0, -30), (-40, -30)], "11", "4"),
             (50, [(8, 1.5), (2, 1.5)], "51", "2"), (51, [(12, 1.5), (18, 1.5)], "", "")]
    with open(path, "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n'
                '<kml xmlns="http://www.opengis.net/kml/2.2">\n<Document>\n  <Folder>\n'
                '    <Placemark>\n      <name>RefPoint</name>\n'
                f'      <Point><coordinates>{LON0},{LAT0},0</coordinates></Point>\n'
                '    </Placemark>\n')
        for lane, points, sinks, groups in lanes:
            coords = " ".join("%.11f,%.11f,6.0" % latlon(x, y)[::-1] for x, y in points)
            f.write(f'    <Placemark>\n      <name>Lane {lane}</name>\n'
                    f'      <LineString><coordinates>{coords}</coordinates></LineString>\n'
                    '      <ExtendedData>\n'
                    f'        <Data name="Source"><value>{lane}</value></Data>\n'
                    f'        <Data name="Sink"><value>{sinks}</value></Data>\n'
                    f'        <Data name="SignalGroup"><value>{groups}</value></Data>\n'
                    '      </ExtendedData>\n    </Placemark>\n')
        f.write('  </Folder>\n</Document>\n</kml>\n')


def write_tracks(path):
    # (id, type, x0, y, speed m/s, length, width)
    tracks = [(1, "Car", -45, 1.5, 10, 4.6, 2.1), (2, "Bike", -40, 4.5, 5, 2.0, 0.8),
              (3, "Pedestrian", -20, -2.0, 1.2, 1.0, 1.0), (4, "Tram", -48, 8.0, 8, 30, 2.6),
              (5, "Truck", 40, 4.5, 0, 10, 2.5), (6, "pedestrian/bicycle", -30, -4.0, 5, 1.0, 1.0),
              (7, "pedestrian/bicycle", -10, -4.0, 1.2, 1.0, 1.0)]
    with open(path, "w") as f:
        f.write("track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n")
        for i, kind, x0, y, v, length, width in tracks:
            for k in range(40):
                f.write(f"{i},{k + 1},{100 * k},{kind},{x0 + 0.1 * v * k:.2f},{y},{v},0,0,"
                        f"{length},{width}\n")


def write_phases(path):
    rows = []
    for k in range(26):  # group 1: red 0-0.9 s, red-amber 1.0-1.4 s, green 1.5-2.5 s
        rows.append((1, k, "STOP_AND_REMAIN" if k < 10 else
                     "pre-Movement" if k < 15 else "permissive-Movement-Allowed"))
    for k in range(13):  # group 2: green 0-0.9 s, amber 1.0-1.2 s, then no rows
        rows.append((2, k, "PERMISSIVE_MOVEMENT_ALLOWED" if k < 10 else "PERMISSIVE_CLEARANCE"))
    with open(path, "w") as f:
        f.write("signal_group_id,timestamp_ms,movement_state\n")
        f.writelines(f"{g},{100 * k},{state}\n" for g, k, state in rows)


os.makedirs(sys.argv[1] if len(sys.argv) > 1 else ".", exist_ok=True)
os.chdir(sys.argv[1] if len(sys.argv) > 1 else ".")
os.makedirs("maps", exist_ok=True)
os.makedirs("recorded_trackfiles/rec", exist_ok=True)
write_osm("maps/rec.osm")
write_kml("recorded_trackfiles/rec/rec.kml")
write_tracks("recorded_trackfiles/rec/vehicle_tracks_000.csv")
write_phases("recorded_trackfiles/rec/signal_phases_000.csv")
with open("recorded_trackfiles/rec/meta_data.csv", "w") as f:
    f.write("id,frameRate_hz,locationId,speedLimit_kmh,originLat,originLon,spatAvailable\n"
            f"000,10,REC,50,{LAT0},{LON0},yes\n")
