#!/usr/bin/env python3
"""Writes the generated seed inputs of tests/fuzz/seeds (PCD, map, image,
goal, perception JSON, HTTP requests). Run it again after changing it; the files are committed so that a
fuzz run needs nothing but the tree. Facts files, task scripts and house
tests need no generated seeds: their targets start from the project's own
test data (tests/fuzz/CMakeLists.txt names the folders)."""
import os
import struct
import zlib

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "seeds")


def put(rel, data):
    path = os.path.join(HERE, rel)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


POINTS = [(0.0, 0.0, 0.0), (1.0, 0.5, 0.25), (-0.5, 2.0, 1.0), (0.25, -1.0, 0.5)]


def header(kind, fields="x y z", size="4 4 4", typ="F F F", count="1 1 1", width=4, height=1):
    return (f"# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS {fields}\nSIZE {size}\n"
            f"TYPE {typ}\nCOUNT {count}\nWIDTH {width}\nHEIGHT {height}\nVIEWPOINT 0 0 0 1 0 0 0\n"
            f"POINTS {width * height}\nDATA {kind}\n")


def lzf_literal(data):
    """LZF with literal runs only (a control byte < 32: copy ctrl + 1 bytes)."""
    out = bytearray()
    for i in range(0, len(data), 32):
        chunk = data[i:i + 32]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)


def pcd_seeds():
    put("pcd/ascii.pcd", header("ascii") + "".join(f"{x} {y} {z}\n" for x, y, z in POINTS))
    put("pcd/binary.pcd", header("binary").encode() + b"".join(struct.pack("<fff", *p) for p in POINTS))
    # binary_compressed stores the fields one after another (all x, all y, all z).
    soa = b"".join(struct.pack("<" + "f" * len(POINTS), *[p[i] for p in POINTS]) for i in range(3))
    comp = lzf_literal(soa)
    put("pcd/binary_compressed.pcd", header("binary_compressed").encode() + struct.pack("<II", len(comp), len(soa)) + comp)
    rgb = header("ascii", "x y z rgb", "4 4 4 4", "F F F F", "1 1 1 1", 2, 2)
    put("pcd/organized_rgb.pcd", rgb + "".join(f"{x} {y} {z} 4.2108e+06\n" for x, y, z in POINTS))
    put("pcd/nan.pcd", header("ascii", width=2) + "nan nan nan\n1 2 3\n")


def png(width, height, rows, color_type=0):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + bytes(r) for r in rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, color_type, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def map_seeds():
    # First byte: even, the rest is the YAML; odd, the image (3: as PNG).
    put("map/yaml_full.bin", b"\x00" + b"image: map.pgm\nresolution: 0.05\norigin: [-12.5, -12.5, 0.0]\n"
        b"negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\nnorth: 1.5708\n")
    put("map/yaml_minimal.bin", b"\x00image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n")
    put("map/yaml_scale.bin", b"\x00image: map.pgm\nresolution: 0.05\norigin: [1, 2, 0.5]\nmode: scale\nnegate: 1\n")
    pgm = b"P5\n8 4\n255\n" + bytes([254, 254, 0, 205] * 8)
    put("map/pgm_binary.bin", b"\x01" + pgm)
    put("map/pgm_ascii.bin", b"\x01P2\n3 2\n255\n254 0 205\n0 254 254\n")
    put("map/png_gray.bin", b"\x03" + png(4, 4, [[254, 0, 205, 254]] * 4))


def image_seeds():
    w, h = 46, 56
    rows = [[(x * 5 + y * 3) % 256 for x in range(w)] for y in range(h)]
    put("image/gradient.pgm", f"P5\n{w} {h}\n255\n".encode() + b"".join(bytes(r) for r in rows))
    put("image/gradient.png", png(w, h, rows))
    put("image/rgb.png", png(8, 8, [[(x * 30) % 256 for x in range(24)]] * 8, color_type=2))
    put("image/tiny.pgm", b"P2\n2 2\n255\n0 255\n255 0\n")


def goal_seeds():
    goals = [
        "route(kitchen, bedroom, R)",
        "reachable(kitchen, Nodes)",
        "door(D), door_state(D, S, Src, T)",
        "findall(X-Y, connection(X, Y, _, _), L), length(L, N)",
        "between(1, inf, X), X > 10 ** 9",
        "atom_length(abc, N), N > 2 ; true",
        "shell('ls')",
        "assertz(door(evil))",
        "open('/etc/passwd', read, S)",
        "catch(throw(x), E, true)",
        "X = f(X)",
        "length(L, 1000000)",
        "format(\"~w~n\", [hello])",
        "'\\u0000'",
        "route(kitchen, bedroom, R, [closed([door_one])])",
    ]
    for i, g in enumerate(goals):
        put(f"goal/{i:02d}.txt", g)


def perception_json_seeds():
    # First byte: even, a detections file; odd, frame lines (3: optical).
    put("perception_json/detections.bin", b"\x00" + b'[{"label": "knife", "score": 0.9, "box": [10, 20, 30.5, 40]},'
        b' {"label": "socket", "box": [0, 0, 5, 5]}]')
    put("perception_json/detections_object.bin", b'\x00{"detections": [{"label": "oven", "score": 1, "box": [1, 2, 3, 4]}]}')
    put("perception_json/frames.bin", b"\x01" + b'{"frame": 1, "cloud": "f1.pcd", "pose": [0, 0, 1.1, 0, 0, 0],'
        b' "labels": {"chair": 0.8, "table": 0.1}}\n\n{"frame": 2, "cloud": "f2.pcd", "pose": [1, 0, 1.1, 0, 0, 1.57],'
        b' "labels": {}}\n')
    put("perception_json/frames_optical.bin", b'\x03{"cloud": "a.pcd", "pose": [0, 0, 0, -1.5708, 0, -1.5708], "labels": {"cup": 1}}')


def http_request(method, path, token=None, body=None, extra=""):
    head = f"{method} {path} HTTP/1.1\r\nHost: 127.0.0.1\r\n"
    if token:
        head += f"Authorization: Bearer TOKEN_{token.upper()}\r\n"
    head += extra
    if body is not None:
        head += f"Content-Type: application/json\r\nContent-Length: {len(body.encode())}\r\n"
    return head + "\r\n" + (body or "")


def http_seeds():
    """The requests of tests/controller/serve_e2e_test.cpp, good and bad, for
    target_http.cpp (which replaces TOKEN_VIEWER, TOKEN_ROBOT and
    TOKEN_CARETAKER with its real tokens)."""
    hazard = '{"id":"box_1","kind":"obstacle","room":"corridor","shape":"circle","center":[3,0],"radius":0.2}'
    box = ('{"id":"bag_1","kind":"obstacle","room":"corridor","shape":"box","center":[3.0,0.2,0.3],'
           '"size":[0.5,0.4,0.6],"yaw":0.5,"confidence":0.8,"source":"camera"}')
    requests = [
        ("GET", "/api/v1/health", None, None),
        ("GET", "/api/v1/openapi.json", None, None),
        ("GET", "/api/v1/route?from=kitchen&to=bedroom", "viewer", None),
        ("GET", "/api/v1/route?from=kitchn&to=bedroom", "viewer", None),
        ("GET", "/api/v1/route?from=kitchen&to=bedroom&closed=door_one&unknown_doors=forbid&avoid=corridor", "viewer", None),
        ("GET", "/api/v1/route?from=kitchen", "viewer", None),
        ("GET", "/api/v1/waypoints?from=kitchen&to=bedroom", "viewer", None),
        ("GET", "/api/v1/doors", "viewer", None),
        ("GET", "/api/v1/doors", None, None),
        ("GET", "/api/v1/state", "viewer", None),
        ("GET", "/api/v1/hazards", "robot", None),
        ("GET", "/api/v1/people", "caretaker", None),
        ("GET", "/api/v1/people", "viewer", None),
        ("GET", "/api/v1/tasks?now=2026-12-13T09:00:00Z", "viewer", None),
        ("GET", "/api/v1/log?since=2h&limit=5", "viewer", None),
        ("GET", "/api/v1/log?since=yesterday", "viewer", None),
        ("GET", "/api/v1/events", "viewer", None),
        ("GET", "/api/v1/nowhere", "viewer", None),
        ("DELETE", "/api/v1/doors", "caretaker", None),
        ("PUT", "/api/v1/doors/door_four", "robot", '{"state": "closed", "source": "camera"}'),
        ("PUT", "/api/v1/doors/door_one", "viewer", '{"state":"unknown"}'),
        ("PUT", "/api/v1/doors/door_one", "robot", '{"state": 1e400}'),
        ("PUT", "/api/v1/doors/door_one", "robot", '{"state": "ajar"}'),
        ("PUT", "/api/v1/doors/no_such_door", "robot", '{"state": "open"}'),
        ("PUT", "/api/v1/doors/door_one", "robot", '{"state":'),
        ("POST", "/api/v1/hazards", "robot", hazard),
        ("POST", "/api/v1/hazards", "robot", box),
        ("POST", "/api/v1/hazards", "robot", '{"id":"a","confidence":1.5,"kind":"obstacle","room":"corridor","shape":"circle","center":[3,0],"radius":0.2}'),
        ("POST", "/api/v1/hazards", "robot", "[1,2]"),
        ("DELETE", "/api/v1/hazards/box_1", "caretaker", None),
        ("DELETE", "/api/v1/hazards/nothing", "caretaker", None),
        ("POST", "/api/v1/query", "viewer", '{"goal":"door(D)"}'),
        ("POST", "/api/v1/query", "viewer", '{"goal":"door(D"}'),
        ("POST", "/api/v1/query", "viewer", '{"goal":"shell(ls)"}'),
        ("POST", "/api/v1/query", "viewer", '{"goal":"door(D)","limit":3}'),
        ("POST", "/api/v1/facts/check", "viewer", "room(attic)."),
        ("POST", "/api/v1/facts/check", "viewer", "room(x"),
        ("PUT", "/api/v1/facts/thesis_house.pl", "caretaker", "room(x"),
        ("PUT", "/api/v1/facts/../x.pl", "caretaker", "room(attic)."),
    ]
    for i, (method, path, token, body) in enumerate(requests):
        put(f"http/{i:02d}.txt", http_request(method, path, token, body))
    # Two requests on one connection; a head cut short; a body longer than it says.
    put("http/pipelined.txt", http_request("GET", "/api/v1/doors", "viewer") + http_request("GET", "/api/v1/health"))
    put("http/cut_short.txt", "GET /api/v1/doors HTTP/1.1\r\nAuthorization: Bearer TOK")
    put("http/body_longer.txt", http_request("POST", "/api/v1/query", "viewer", '{"goal":"true"}').replace(
        "Content-Length: 15", "Content-Length: 99999"))


if __name__ == "__main__":
    http_seeds()
    perception_json_seeds()
    pcd_seeds()
    map_seeds()
    image_seeds()
    goal_seeds()
