#!/usr/bin/env python3
"""Writes the corpus of broken caretaker facts files in this folder: each
NN_name.pl with its NN_name.expected (one `LINE SEVERITY CODE` per line, in
the order `hestia check` prints them). Deterministic: the files it writes are
committed, and tests/controller/facts_corpus_test.cpp reads only those.
Expected lines are written by hand below, not copied from the tool's output.

    python3 tests/data/facts/broken/make_corpus.py [OUT_DIR]
"""
import os, sys

OUT = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))

BASE = """room(kitchen).
room(bedroom).
door(kitchen_door).
interior(hall).

connection(kitchen, kitchen_door, east, 100).
connection(kitchen_door, hall, east, 100).
connection(hall, bedroom, east, 100).

waypoint(kitchen, 0.0, 0.0, 0.0).
waypoint(kitchen_door, 1.0, 0.0, 0.0).
waypoint(hall, 2.0, 0.0, 0.0).
waypoint(bedroom, 3.0, 0.0, 0.0).
"""
# With the one-line header, BASE occupies lines 2-14; extras start at 15.

def house(extra="", replace=None):
    text = BASE
    for old, new in (replace or []):
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    return text + extra

cases = []
def case(name, header, body, expected, raw=None):
    cases.append((name, header, body, expected, raw))

case("missing_full_stop",
     "waypoint of hall has no full stop, so it swallows the next line too",
     house(replace=[("waypoint(hall, 2.0, 0.0, 0.0).", "waypoint(hall, 2.0, 0.0, 0.0)")]),
     ["13 error syntax"])
case("missing_full_stop_at_end",
     "the last fact of the file has no full stop",
     house(replace=[("waypoint(bedroom, 3.0, 0.0, 0.0).", "waypoint(bedroom, 3.0, 0.0, 0.0)")]),
     ["14 error syntax"])
case("comma_instead_of_full_stop",
     "the first room ends with a comma instead of a full stop, joining two facts",
     house(replace=[("room(kitchen).", "room(kitchen),")]),
     ["2 error syntax"])
case("full_stop_without_space",
     "two facts on one line with no space after the full stop",
     house(replace=[("waypoint(bedroom, 3.0, 0.0, 0.0).",
                     "waypoint(bedroom, 3.0, 0.0, 0.0).door_width(kitchen_door, 0.9).")]),
     ["3 warning no_waypoint", "14 error unknown_predicate"])
case("typo_in_predicate",
     "door_width misspelt as door_widht",
     house("door_widht(kitchen_door, 0.9).\n"),
     ["15 error unknown_predicate"])
case("wrong_arity",
     "waypoint of hall without its yaw (three arguments instead of four)",
     house(replace=[("waypoint(hall, 2.0, 0.0, 0.0).", "waypoint(hall, 2.0, 0.0).")]),
     ["5 warning no_waypoint", "13 error unknown_predicate"])
case("decimal_comma",
     "a decimal comma (2,5) turns waypoint/4 into waypoint/5",
     house(replace=[("waypoint(hall, 2.0, 0.0, 0.0).", "waypoint(hall, 2,5, 0.0, 0.0).")]),
     ["5 warning no_waypoint", "13 error unknown_predicate"])
case("rule_instead_of_fact",
     "a rule copied from a tutorial to make connections go both ways",
     house("connection(B, A, D, C) :- connection(A, B, D, C).\n"),
     ["15 error rule"])
case("shell_directive",
     "a directive that would run a shell command if the file were consulted",
     house(":- shell('touch /tmp/hestia_corpus_pwned').\n"),
     ["15 error directive"])
case("initialization_directive",
     "an initialization directive that would run a shell command at load time",
     house(":- initialization(shell('touch /tmp/hestia_corpus_pwned')).\n"),
     ["15 error directive"])
case("query_in_file",
     "a query pasted from the Prolog top level",
     house("?- route(kitchen, bedroom, Route).\n"),
     ["15 error directive"])
case("dynamic_declaration",
     "a harmless dynamic declaration copied from a Prolog program (warning only)",
     ":- dynamic room/1, door/1.\n" + house(),
     ["2 warning declaration"])
case("unknown_predicate",
     "a predicate the schema does not know (window/1), with no close name",
     house("window(kitchen_window).\n"),
     ["15 error unknown_predicate"])
case("bare_atom",
     "a node name on its own line, without room(...) around it",
     house("kitchen.\n"),
     ["15 error unknown_predicate"])
case("numbered_list",
     "facts written as a numbered list (1. room(pantry).)",
     house("1. room(pantry).\nwaypoint(pantry, 2.0, 1.0, 0.0).\nconnection(hall, pantry, north, 100).\n"),
     ["15 error not_a_fact"])
case("variable_in_fact",
     "a room name written with a capital letter, which makes it a variable",
     house("room(Bathroom).\n"),
     ["15 error variable"])
case("anonymous_variable",
     "a connection with _ left as a placeholder for the node to fill in later",
     house("connection(hall, _, north, 100).\n"),
     ["15 error variable"])
case("capitalised_direction",
     "direction written North, which makes it a variable",
     house("room(attic).\nwaypoint(attic, 2.0, 1.0, 0.0).\nconnection(hall, attic, North, 100).\n"),
     ["15 warning unreachable", "17 error variable"])
case("direction_up",
     "a staircase written as direction up; only north, south, east and west exist",
     house("room(attic).\nwaypoint(attic, 2.0, 1.0, 0.0).\nconnection(hall, attic, up, 100).\n"),
     ["15 warning unreachable", "17 error type"])
case("zero_cost",
     "a connection with cost 0",
     house("room(attic).\nwaypoint(attic, 2.0, 1.0, 0.0).\nconnection(hall, attic, north, 0).\n"),
     ["15 warning unreachable", "17 error type"])
case("negative_cost",
     "a connection with a negative cost",
     house("room(attic).\nwaypoint(attic, 2.0, 1.0, 0.0).\nconnection(hall, attic, north, -100).\n"),
     ["15 warning unreachable", "17 error type"])
case("cost_quoted",
     "a cost written in quotes ('100'), which makes it an atom, not a number",
     house("room(attic).\nwaypoint(attic, 2.0, 1.0, 0.0).\nconnection(hall, attic, north, '100').\n"),
     ["15 warning unreachable", "17 error type"])
case("number_with_unit",
     "a door width written with its unit (90cm)",
     house("door_width(kitchen_door, 90cm).\n"),
     ["15 error syntax"])
case("unknown_node_near_miss",
     "bedroom misspelt bedrom in a connection",
     house(replace=[("connection(hall, bedroom, east, 100).", "connection(hall, bedrom, east, 100).")]),
     ["3 warning unreachable", "9 error unknown_node"])
case("string_node_name",
     "a new room named with double quotes, which makes it a string, not a name",
     house('room("pantry").\nwaypoint(pantry, 2.0, 1.0, 0.0).\nconnection(hall, pantry, north, 100).\n'),
     ["15 error type", "16 error unknown_node", "17 error unknown_node"])
case("name_with_space",
     "a room name with a space in it, unquoted",
     house("room(living room).\n"),
     ["15 error syntax"])
case("name_with_hyphen",
     "a room name with a hyphen, which reads as living minus room",
     house("room(living-room).\n"),
     ["15 error type"])
case("capitalised_predicate",
     "the predicate written with a capital letter (Room)",
     house("Room(pantry).\n"),
     ["15 error syntax"])
case("two_types",
     "hall is declared interior and, later, also room",
     house("room(hall).\n"),
     ["15 error two_types"])
case("duplicate_fact",
     "room(kitchen) pasted twice (warning only)",
     house("room(kitchen).\n"),
     ["15 warning duplicate"])
case("reversed_duplicate_connection",
     "a connection written again the other way round, same cost (warning only)",
     house("connection(bedroom, hall, west, 100).\n"),
     ["15 warning duplicate"])
case("contradicting_connection",
     "a connection written again the other way round with the wrong direction",
     house("connection(bedroom, hall, north, 100).\n"),
     ["15 error contradiction"])
case("self_loop",
     "a connection from hall to hall",
     house("connection(hall, hall, north, 50).\n"),
     ["15 error self_loop"])
case("room_cross_step",
     "a room joined directly to a cross node, a step Table 4.1 does not define",
     house("cross(garden_path).\nwaypoint(garden_path, 0.0, 2.0, 0.0).\n"
           "connection(kitchen, garden_path, north, 100).\n"),
     ["17 error nd_step"])
case("cross_interior_step",
     "a cross node joined directly to an interior node, a step Table 4.1 does not define",
     house("cross(porch).\nwaypoint(porch, 2.0, -2.0, 0.0).\nconnection(hall, porch, south, 100).\n"),
     ["17 error nd_step"])
case("dangling_door",
     "a back door connected on the kitchen side only",
     house("door(back_door).\nwaypoint(back_door, 0.0, 1.0, 0.0).\n"
           "connection(kitchen, back_door, north, 100).\n"),
     ["15 error dangling_door"])
case("unreachable_room",
     "a garage declared but never connected (warning only)",
     house("room(garage).\nwaypoint(garage, -3.0, 0.0, 0.0).\n"),
     ["15 warning unreachable"])
case("missing_waypoint",
     "bedroom has no waypoint (warning only)",
     house(replace=[("waypoint(bedroom, 3.0, 0.0, 0.0).\n", "")]),
     ["3 warning no_waypoint"])
case("waypoint_unknown_node",
     "a waypoint for a bathroom that was never declared",
     house("waypoint(bathroom, 5.0, 0.0, 0.0).\n"),
     ["15 error unknown_node"])
case("second_waypoint",
     "hall got a second, different waypoint after the robot was re-mapped",
     house("waypoint(hall, 2.5, 0.0, 0.0).\n"),
     ["15 error contradiction"])
case("waypoint_arguments_swapped",
     "the kitchen waypoint written with the coordinates first and the node last",
     house(replace=[("waypoint(kitchen, 0.0, 0.0, 0.0).", "waypoint(0.0, 0.0, 0.0, kitchen).")]),
     ["2 warning no_waypoint", "11 error type"])
case("region_on_door",
     "a region given to a door instead of a room",
     house("region(kitchen_door, [point(0.5, -0.5), point(1.5, -0.5), point(1.5, 0.5)]).\n"),
     ["15 error wrong_type"])
case("region_two_points",
     "a region polygon with only two points",
     house("region(kitchen, [point(-1.0, -1.0), point(0.5, -1.0)]).\n"),
     ["15 error type"])
case("waypoint_outside_region",
     "the kitchen region pasted from another room, so its waypoint lies outside (warning only)",
     house("region(kitchen, [point(5.0, 5.0), point(6.0, 5.0), point(6.0, 6.0), point(5.0, 6.0)]).\n"),
     ["11 warning waypoint_outside_region"])
case("door_width_on_room",
     "a door width given to a room",
     house("door_width(kitchen, 0.9).\n"),
     ["15 error wrong_type"])
case("door_width_zero",
     "a door width of 0",
     house("door_width(kitchen_door, 0).\n"),
     ["15 error type"])
case("closed_on_room",
     "closed/1 given a room instead of a door",
     house("closed(kitchen).\n"),
     ["15 error wrong_type"])
case("hazard_bad_shape",
     "a hazard circle without its radius",
     house("hazard(stove, stove, kitchen, circle(0.2, 0.0)).\n"),
     ["15 error type"])
case("hazard_unknown_room",
     "a hazard in kitchn, a misspelt kitchen",
     house("hazard(stove, stove, kitchn, circle(0.2, 0.0, 0.4)).\n"),
     ["15 error unknown_node"])
case("default_room_unknown_person",
     "default_room for anna, but the person is declared as ana",
     house('person(ana, "Ana").\ndefault_room(anna, bedroom).\n'),
     ["16 error unknown_person"])
case("default_room_arguments_swapped",
     "default_room written room first, person second",
     house('person(ana, "Ana").\ndefault_room(bedroom, ana).\n'),
     ["16 error unknown_person", "16 error unknown_node"])
case("person_twice",
     "the same person declared twice with different names",
     house('person(ana, "Ana").\nperson(ana, "Ana Garcia").\n'),
     ["16 error contradiction"])
case("person_name_number",
     "a person whose name is a number",
     house("person(ana, 42).\n"),
     ["15 error type"])
case("unclosed_double_quote",
     "a person's name whose closing double quote is missing; the rest of the file is swallowed",
     house('person(ana, "Ana).\ndefault_room(ana, bedroom).\n'),
     ["15 error syntax"])
case("unclosed_single_quote",
     "a quoted room name whose closing quote is missing, at the top of the file",
     house(replace=[("room(kitchen).", "room('kitchen).")]) + "person(ana, 'Ana').\n",
     ["2 error syntax"])
case("unbalanced_brackets",
     "a region whose list is closed with ) instead of ]",
     house("region(kitchen, [point(-1.0, -1.0), point(0.5, -1.0), point(0.5, 1.0), point(-1.0, 1.0)).\n"),
     ["15 error syntax"])
case("extra_closing_paren",
     "a fact with one closing parenthesis too many",
     house("room(pantry)).\n"),
     ["15 error syntax"])
case("unclosed_block_comment",
     "a block comment opened to keep an old layout and never closed",
     house("/* old layout, kept for reference\nroom(garage).\nwaypoint(garage, -3.0, 0.0, 0.0).\n"),
     ["15 error syntax"])

long_name = "Ana " * 1250  # 5000 characters, pasted from a document
case("long_name",
     "a person's name of 5000 characters (a document pasted by mistake)",
     house("person(ana, '" + long_name + "').\n"),
     ["15 error name_too_long"])
case("long_number",
     "a cost of 100 digits (a key held down)",
     house("room(attic).\nwaypoint(attic, 2.0, 1.0, 0.0).\nconnection(hall, attic, north, 1" + "0" * 99 + ").\n"),
     ["17 error number_too_long"])
points = "".join("    point(%d, %d),\n" % (i % 50, i // 50) for i in range(599))
case("too_many_tokens",
     "a region of 600 points exported from a CAD tool, more than 4096 tokens in one fact",
     house("region(kitchen, [\n" + points + "    point(0, 0)]).\n"),
     ["600 error clause_too_long"])
typos = "".join("waypiont(spot_%d, %d.0, 0.0, 0.0).\n" % (i, i) for i in range(210))
case("too_many_errors",
     "210 waypoints pasted with a misspelt predicate; checking stops after 200 errors",
     house(typos),
     ["0 error too_many_errors"] + ["%d error unknown_predicate" % (15 + i) for i in range(200)])
LATIN1 = ("a person's name saved in Latin-1 (Jos\\xe9) instead of UTF-8: refused at that byte, with "
          "\"save the file as UTF-8\" (SWI-Prolog 9.0.4's reader misreads damaged UTF-8)")
case("latin1_bytes",
     LATIN1,
     None, ["15 error not_utf8"],
     raw=(("%% %s\n" % LATIN1).encode()
          + house().encode() + b"person(jose, 'Jos\xe9').\n"))
case("windows_notepad",
     "saved by Windows Notepad: UTF-8 byte order mark and CRLF line ends; kitchen pasted twice (warning only)",
     None, ["15 warning duplicate"],
     raw=(b"\xef\xbb\xbf" + ("% saved by Windows Notepad: UTF-8 byte order mark and CRLF line ends; "
                              "kitchen pasted twice (warning only)\n" + house("room(kitchen).\n"))
          .replace("\n", "\r\n").encode()))
case("empty", None, None, [], raw=b"")
case("only_comments",
     "only comments: a caretaker's notes with no facts yet",
     "% TODO: write the rooms after the visit on Monday\n/* kitchen, bedroom, hall;\n   the back door sticks */\n",
     [])
case("hash_comment",
     "a comment written with # as in a shell script, before the hall's waypoint",
     house(replace=[("waypoint(hall, 2.0, 0.0, 0.0).",
                     "# the hall: measured on Monday\nwaypoint(hall, 2.0, 0.0, 0.0).")]),
     ["13 error syntax"])
case("cost_with_unit",
     "a connection's cost written with a unit (300cm)",
     house(replace=[("connection(hall, bedroom, east, 100).", "connection(hall, bedroom, east, 300cm).")]),
     ["3 warning unreachable", "9 error syntax"])
case("two_missing_full_stops",
     "two facts in a row without their full stop, and a comment between",
     house(replace=[("room(bedroom).", "room(bedroom)"),
                    ("door(kitchen_door).", "door(kitchen_door) % the only door")]),
     ["3 error syntax", "4 error syntax"])
case("direction_against_waypoints",
     "hall to bedroom written west, but the waypoints put the bedroom east of the hall (warning only)",
     house(replace=[("connection(hall, bedroom, east, 100).", "connection(hall, bedroom, west, 100).")]),
     ["9 warning direction_geometry"])
case("yaw_in_degrees",
     "the bedroom's yaw written in degrees (90) instead of radians",
     house(replace=[("waypoint(bedroom, 3.0, 0.0, 0.0).", "waypoint(bedroom, 3.0, 0.0, 90).")]),
     ["14 error yaw_range"])
case("not_unicode",
     "a UTF-16 surrogate and a code above U+10FFFF in names (damaged UTF-8; found by the fuzz target facts)",
     None, ["15 error not_utf8"],
     raw=("% a UTF-16 surrogate and a code above U+10FFFF in names (damaged UTF-8; found by the fuzz target facts)\n"
          .encode() + house().encode() + b"person(jose, 'Jos\xed\xa0\x80').\nroom(b\xf4\x90\x80\x80d).\n"))
case("empty_brackets",
     "a fact written with empty brackets, room(), and a name() inside a fact (found by the fuzz target script)",
     house() + "room().\nconnection(hall, kitchen_door(), west, 100).\n",
     ["15 error empty_arguments", "16 error empty_arguments"])
case("char_code",
     "a person's initial written as a character code, 0'k (refused: write 107 or 'k')",
     house() + "person(kim, 0'k).\n",
     ["15 error char_code"])
case("radix_number",
     "a cost written as a radix number, 16'64 (refused: write 100)",
     house(replace=[("connection(hall, bedroom, east, 100).", "connection(hall, bedroom, east, 16'64).")]),
     ["9 error radix_number"])
# A task script among the files is skipped with a note: tested through
# `hestia check` in facts_corpus_test.cpp (CheckFiles), since the corpus
# holds house facts only.

os.makedirs(OUT, exist_ok=True)
for n, (name, header, body, expected, raw) in enumerate(cases, 1):
    stem = "%02d_%s" % (n, name)
    if raw is None:
        data = ("% " + header + "\n" + body).encode()
    else:
        data = raw
    assert len(data) < 200_000, stem
    with open(os.path.join(OUT, stem + ".pl"), "wb") as f:
        f.write(data)
    with open(os.path.join(OUT, stem + ".expected"), "w") as f:
        f.write("".join(e + "\n" for e in expected))
print(len(cases), "cases")
