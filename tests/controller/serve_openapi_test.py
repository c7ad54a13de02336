#!/usr/bin/env python3
"""GET /api/v1/openapi.json against the real server (issue #15).

1. Every route `hestia serve --routes` lists is described, with the same
   methods, and every described path is a route (both ways).
2. Every described operation is called on the real server (a copy of the
   thesis house with a blank map, a temp state file) and each answer validates against the
   schema the description gives for its status (python3-jsonschema).
3. Every operation describes the refusals the server makes before any
   endpoint sees a request (414 uri_too_long, 431 headers_too_large) and,
   behind authentication, 429 rate_limited; a real 431 and a real 429
   (the server runs with a small rate limit) match what is described.

Usage: serve_openapi_test.py HESTIA_BINARY FACTS_FOLDER
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

import jsonschema

HESTIA, FACTS = sys.argv[1], sys.argv[2]
failures = []


def fail(msg):
    failures.append(msg)
    print("FAIL: " + msg)


def resolve(doc, response):
    """A response object, or the shared one its $ref names (#/components/responses/...)."""
    ref = response.get("$ref")
    if ref is None:
        return response
    prefix = "#/components/responses/"
    if not ref.startswith(prefix) or ref[len(prefix):] not in doc["components"].get("responses", {}):
        fail("a response refers to %s, which openapi.json does not have" % ref)
        return {"content": {"application/json": {"schema": {}}}}
    return doc["components"]["responses"][ref[len(prefix):]]


def template_regex(path):
    """/api/v1/doors/{door} -> /api/v1/doors/[^/]+ (the routes' syntax)."""
    return re.sub(r"\{[^}]+\}", "[^/]+", path)


def main():
    tmp = tempfile.mkdtemp(prefix="hestia-openapi-")
    env = dict(os.environ, XDG_DATA_HOME=os.path.join(tmp, "xdg"))
    house = os.path.join(tmp, "house")
    os.makedirs(house)
    for f in ("thesis_house.pl", "thesis_house.plt"):
        shutil.copy(os.path.join(FACTS, f), house)
    # GET /api/v1/plan plans over the house's map/1: a blank occupancy map
    # under the thesis house (which has none of its own).
    with open(os.path.join(house, "map.pgm"), "wb") as f:
        f.write(b"P5\n400 400\n255\n" + bytes([254]) * 160000)
    with open(os.path.join(house, "map.yaml"), "w") as f:
        f.write("image: map.pgm\nresolution: 0.05\norigin: [-5.0, -6.0, 0.0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    with open(os.path.join(house, "thesis_house.pl"), "a") as f:
        f.write("\nmap('map.yaml').\n")
    # POST /api/v1/observations/cloud: a floor, 2 m x 2 m of points at z = 0
    # in front of door_one (an ASCII PCD).
    points = ["%.2f %.2f 0" % (-1.5 + 0.05 * i, -1 + 0.05 * j) for i in range(40) for j in range(40)]
    floor_pcd = ("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH %d\n"
                 "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA ascii\n%s\n"
                 % (len(points), len(points), "\n".join(points))).encode()
    state = os.path.join(tmp, "state.db")

    def hestia(*args):
        return subprocess.run([HESTIA, *args], env=env, capture_output=True, text=True, check=True).stdout.strip()

    routes = json.loads(hestia("serve", "--routes"))
    tokens = {r: hestia("token", "create", "t_" + r, "--role", r, "--facts", house, "--state", state)
              for r in ("viewer", "caretaker", "robot")}
    err = open(os.path.join(tmp, "serve.err"), "w+")
    # A small rate limit, so that a real 429 is quick to get (the robot's
    # token below); the other tokens' calls stay well within its burst.
    server = subprocess.Popen([HESTIA, "serve", "--listen", "127.0.0.1:0", "--facts", house, "--state", state,
                               "--rate-limit", "20/s", "--rate-burst", "60"],
                              env=env, stdout=subprocess.DEVNULL, stderr=err)
    try:
        port = None
        for _ in range(6000):
            err.seek(0)
            m = re.search(r"on http://127\.0\.0\.1:(\d+) ", err.read())
            if m:
                port = int(m.group(1))
                break
            if server.poll() is not None:
                break
            time.sleep(0.01)
        if not port:
            err.seek(0)
            fail("the server did not start: " + err.read())
            return

        def call(method, path, body=None, token="caretaker", ctype="application/json", headers=None, full=False):
            data = None if body is None else (body if isinstance(body, bytes) else json.dumps(body).encode())
            req = urllib.request.Request("http://127.0.0.1:%d%s" % (port, path), data=data, method=method)
            if token:
                req.add_header("Authorization", "Bearer " + tokens[token])
            if data is not None:
                req.add_header("Content-Type", ctype)
            for k, v in (headers or {}).items():
                req.add_header(k, v)
            try:
                with urllib.request.urlopen(req, timeout=60) as r:
                    answer = (r.status, r.headers.get("Content-Type"), json.loads(r.read()))
                    return answer + (r.headers,) if full else answer
            except urllib.error.HTTPError as e:
                answer = (e.code, e.headers.get("Content-Type"), json.loads(e.read()))
                return answer + (e.headers,) if full else answer

        status, _, doc = call("GET", "/api/v1/openapi.json", token=None)
        if status != 200:
            fail("GET /api/v1/openapi.json: %d" % status)
            return
        jsonschema.Draft202012Validator.check_schema({"components": doc["components"]})

        # 1. The routes and the description, both ways.
        served = {(r["path"], m) for r in routes for m in r["methods"]}
        described = {(template_regex(p), m.upper()) for p, ops in doc["paths"].items() for m in ops}
        for r in sorted(served - described):
            fail("route %s %s is served but not described in openapi.json" % (r[1], r[0]))
        for r in sorted(described - served):
            fail("openapi.json describes %s %s, which the server does not route" % (r[1], r[0]))

        # 3a. The refusals before any endpoint, described everywhere.
        for p, ops in doc["paths"].items():
            for m, op in ops.items():
                want = ["414", "431"] + ([] if op.get("x-hestia-role") == "none" else ["429"])
                for code in want:
                    if code not in op["responses"]:
                        fail("%s %s does not describe its %s answer" % (m.upper(), p, code))

        # 2. Each operation, called for real, against its schema.
        text = open(os.path.join(house, "thesis_house.pl")).read()
        calls = [
            ("GET", "/api/v1/health", None, None, 200),
            ("GET", "/api/v1/openapi.json", None, None, 200),
            ("GET", "/api/v1/route?from=kitchen&to=bedroom", None, "viewer", 200),
            ("GET", "/api/v1/route?from=kitchen&to=bedroom&closed=door_one", None, "viewer", 422),
            ("GET", "/api/v1/route?from=kitchn&to=bedroom", None, "viewer", 400),
            ("GET", "/api/v1/plan?from=kitchen&to=bedroom", None, "viewer", 200),
            ("GET", "/api/v1/plan?from=kitchn&to=bedroom", None, "viewer", 400),
            ("GET", "/api/v1/plan?from=kitchen&to=bedroom&attempts=0", None, "viewer", 400),
            ("POST", "/api/v1/observations/cloud?pose=0,0,1,0,0,0&dry_run=true", floor_pcd, "robot", 200),
            ("POST", "/api/v1/observations/cloud?door=door_one&pose=-1.5,0,1.2,0,0,0&dry_run=true", floor_pcd,
             "robot", 200),
            ("POST", "/api/v1/observations/cloud?door=door_uno", floor_pcd, "robot", 404),
            ("POST", "/api/v1/observations/cloud", b"not a PCD", "robot", 400),
            ("POST", "/api/v1/observations/cloud", floor_pcd, "viewer", 403),
            ("GET", "/api/v1/waypoints?from=kitchen&to=bedroom", None, "viewer", 200),
            ("GET", "/api/v1/waypoints?from=kitchen", None, "viewer", 400),
            ("GET", "/api/v1/doors", None, "viewer", 200),
            ("PUT", "/api/v1/doors/door_one", {"state": "closed", "source": "test"}, "caretaker", 200),
            ("PUT", "/api/v1/doors/door_one", {"state": "ajar"}, "caretaker", 400),
            ("PUT", "/api/v1/doors/door_one", {"state": "open"}, "viewer", 403),
            ("GET", "/api/v1/plan?from=kitchen&to=bedroom", None, "viewer", 422),  # door_one closed above
            ("GET", "/api/v1/state", None, "viewer", 200),
            ("POST", "/api/v1/hazards", {"id": "bag_1", "kind": "obstacle", "room": "corridor", "shape": "circle",
                                         "center": [3.0, 0.2], "radius": 0.3}, "caretaker", 201),
            ("POST", "/api/v1/hazards", {"id": "bag_2", "kind": "obstacle", "room": "corridor"}, "caretaker", 400),
            ("GET", "/api/v1/hazards", None, "viewer", 200),
            ("DELETE", "/api/v1/hazards/bag_1", None, "caretaker", 200),
            ("DELETE", "/api/v1/hazards/bag_1", None, "caretaker", 404),
            ("DELETE", "/api/v1/hazards/stove", None, "caretaker", 409),
            ("GET", "/api/v1/people", None, "viewer", 200),
            ("GET", "/api/v1/people", None, "caretaker", 200),
            ("GET", "/api/v1/tasks", None, "viewer", 200),
            ("GET", "/api/v1/tasks?now=2026-12-13T09:02:00Z", None, "viewer", 200),
            ("GET", "/api/v1/tasks?now=soon", None, "viewer", 400),
            ("GET", "/api/v1/log?limit=5", None, "viewer", 200),
            ("GET", "/api/v1/log?limit=5000", None, "viewer", 400),
            ("POST", "/api/v1/query", {"goal": "door(D)"}, "viewer", 200),
            ("POST", "/api/v1/query", {"goal": "door(D"}, "viewer", 400),
            ("POST", "/api/v1/query", {"goal": "shell(ls)"}, "viewer", 403),
            ("POST", "/api/v1/facts/check", b"room(kitchen).\ndoor(x", "viewer", 200),
            ("POST", "/api/v1/facts/check?file=../x.pl", b"room(a).", "viewer", 400),
            ("PUT", "/api/v1/facts/thesis_house.pl", b"room(x", "caretaker", 422),
            ("PUT", "/api/v1/facts/thesis_house.pl", text.encode(), "caretaker", 200),
            ("PUT", "/api/v1/facts/other.pl", b"room(x).", "caretaker", 404),
            ("POST", "/api/v1/tests", b"", "viewer", 200),
            ("GET", "/api/v1/doors", None, None, 401),
            ("GET", "/api/v1/events?since=soon", None, "viewer", 400),
        ]
        called = set()
        for method, path, body, token, want in calls:
            ctype = "text/plain" if isinstance(body, bytes) else "application/json"
            status, ctype_got, answer = call(method, path, body, token, ctype)
            what = "%s %s" % (method, path)
            if status != want:
                fail("%s: status %d, expected %d: %s" % (what, status, want, json.dumps(answer)[:300]))
            if ctype_got != "application/json":
                fail("%s: Content-Type %s" % (what, ctype_got))
            bare = path.split("?")[0]
            template = next((p for p in doc["paths"] if re.fullmatch(template_regex(p), bare)), None)
            if template is None or method.lower() not in doc["paths"][template]:
                fail("%s: not described" % what)
                continue
            called.add((template, method.lower()))
            responses = doc["paths"][template][method.lower()]["responses"]
            described_resp = responses.get(str(status), responses.get("default"))
            if described_resp is None:
                fail("%s: status %d is not described" % (what, status))
                continue
            schema = resolve(doc, described_resp)["content"]["application/json"]["schema"]
            try:
                jsonschema.validate(answer, dict(schema, components=doc["components"]),
                                    cls=jsonschema.Draft202012Validator)
            except jsonschema.ValidationError as e:
                fail("%s (%d): the answer does not match its schema: %s at %s" %
                     (what, status, e.message, list(e.absolute_path)))
        # 3b. A real 431 (more than 100 headers) and a real 429 (the robot's
        # token over the small rate limit), against what is described.
        def check_refusal(what, status, ctype_got, answer, code, error):
            if status != code or ctype_got != "application/json" or answer.get("error") != error:
                fail("%s: %d %s %s, expected %d %s" % (what, status, ctype_got, json.dumps(answer)[:300], code, error))
                return
            described_resp = doc["paths"]["/api/v1/doors"]["get"]["responses"].get(str(code))
            if described_resp is None:
                return  # reported above
            schema = resolve(doc, described_resp)["content"]["application/json"]["schema"]
            try:
                jsonschema.validate(answer, dict(schema, components=doc["components"]),
                                    cls=jsonschema.Draft202012Validator)
            except jsonschema.ValidationError as e:
                fail("%s (%d): the answer does not match its schema: %s" % (what, code, e.message))

        many = {"X-Pad-%d" % i: "x" for i in range(120)}
        status, ctype_got, answer = call("GET", "/api/v1/doors", token="viewer", headers=many)
        check_refusal("GET /api/v1/doors with 120 headers", status, ctype_got, answer, 431, "headers_too_large")
        for _ in range(5000):
            status, ctype_got, answer, headers = call("GET", "/api/v1/doors", token="robot", full=True)
            if status != 200:
                break
        check_refusal("GET /api/v1/doors over the rate limit", status, ctype_got, answer, 429, "rate_limited")
        if status == 429:
            retry = headers.get("Retry-After", "")
            if not retry.isdigit():
                fail("429 without a Retry-After of whole seconds: %r" % retry)
            if "Retry-After" not in resolve(doc, doc["paths"]["/api/v1/doors"]["get"]["responses"]["429"]).get(
                    "headers", {}):
                fail("the 429 response does not describe its Retry-After header")

        # The event stream: its first event (the door change above, from the
        # log) has the form the description gives, and its data is an Event.
        req = urllib.request.Request("http://127.0.0.1:%d/api/v1/events" % port)
        req.add_header("Authorization", "Bearer " + tokens["viewer"])
        req.add_header("Last-Event-ID", "0")
        with urllib.request.urlopen(req, timeout=60) as r:
            described = doc["paths"]["/api/v1/events"]["get"]["responses"]["200"]["content"]
            if r.status != 200 or not r.headers.get("Content-Type", "").startswith("text/event-stream") \
                    or "text/event-stream" not in described:
                fail("GET /api/v1/events: status %d, Content-Type %s" % (r.status, r.headers.get("Content-Type")))
            fields = {}
            while "data" not in fields:
                line = r.readline().decode().rstrip("\n")
                if line and not line.startswith(":"):
                    key, _, value = line.partition(": ")
                    fields[key] = value
            event = json.loads(fields["data"])
            try:
                jsonschema.validate(event, dict(described["text/event-stream"]["x-hestia-data"],
                                                components=doc["components"]), cls=jsonschema.Draft202012Validator)
            except jsonschema.ValidationError as e:
                fail("GET /api/v1/events: an event's data does not match Event: %s" % e.message)
            if fields.get("id") != str(event.get("seq")) or fields.get("event") != event.get("kind"):
                fail("GET /api/v1/events: id/event lines %s do not match the data %s" % (fields, event))
            called.add(("/api/v1/events", "get"))
        for p, ops in doc["paths"].items():
            for m in ops:
                if (p, m) not in called:
                    fail("%s %s is described but this test never calls it" % (m.upper(), p))
    finally:
        server.terminate()
        server.wait(10)
        shutil.rmtree(tmp, ignore_errors=True)


main()
if failures:
    print("%d failures" % len(failures))
    sys.exit(1)
print("ok: every route described, every answer matches its schema")
