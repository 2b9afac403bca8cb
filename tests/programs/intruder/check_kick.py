#!/usr/bin/env python3
"""Checks that a kicked run (--kick-seed K >= 1) left the settled bed's run: the same bed, flags
and sampling, its summary naming the kick, its trajectory different. Standard library only.

Usage: check_kick.py PLAIN_OUT KICKED_OUT K
"""
import csv
import json
import os
import sys


def fail(message):
    print("check_kick: " + message, file=sys.stderr)
    sys.exit(1)


def load(out):
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(out, "trajectory.csv"), newline="") as f:
        rows = list(csv.reader(f))
    return summary, rows


plain_out, kicked_out, seed = sys.argv[1], sys.argv[2], int(sys.argv[3])
plain, plain_rows = load(plain_out)
kicked, kicked_rows = load(kicked_out)
if plain["parameters"]["kick_seed"] != 0:
    fail("%s: kick_seed %r, expected 0" % (plain_out, plain["parameters"]["kick_seed"]))
if kicked["parameters"]["kick_seed"] != seed:
    fail("%s: kick_seed %r, expected %d" % (kicked_out, kicked["parameters"]["kick_seed"], seed))
if plain["bed"]["intruder_y"] != kicked["bed"]["intruder_y"]:
    fail("the two runs start from different beds")
if len(plain_rows) != len(kicked_rows) or plain_rows[:2] != kicked_rows[:2]:
    fail("the runs differ in their sampling or their first sample (the kick moves the bed discs, not the intruder)")
if plain_rows == kicked_rows:
    fail("the kicked run's trajectory is the plain run's: the kick did nothing")
print("check_kick: %d samples, first equal, trajectories differ" % (len(plain_rows) - 1))
