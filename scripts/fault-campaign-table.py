#!/usr/bin/env python3
"""Faults injected against recovered over a `conchrc run --runs N` folder (docs/reliability.md).

Usage: scripts/fault-campaign-table.py RUN_FOLDER [RUN_FOLDER ...]
(a batch folder, or while a batch runs its finished seed-<N>/ folders, each a run folder)

Reads each folder's summary.json (one record per seed) and events-<seed>.jsonl (events.jsonl for
a single run). A fault event counts as recovered when the run completed and the object it names
ended sorted (`object_final` in a box with an empty `why`); a fault of the whole run (object -1)
when the run completed. Prints markdown: the runs (completed / stalled / interrupted / missing),
every object's end, and one row per fault kind and agent. Exit 1 when a run did not complete or an object
is not sorted, so a script can gate on it.
"""
import collections
import json
import os
import sys


def events_of(folder, seed, single):
    path = os.path.join(folder, "events.jsonl" if single else "events-%d.jsonl" % seed)
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def main(folders):
    statuses = collections.Counter()
    ends = collections.Counter()
    injected = collections.Counter()
    recovered = collections.Counter()
    runs_with = collections.Counter()
    bad = []
    total = 0
    for folder in folders:
        with open(os.path.join(folder, "summary.json")) as f:
            records = json.load(f)["runs"]
        for record in records:
            total += 1
            seed = record["seed"]
            statuses[record["status"]] += 1
            events = events_of(folder, seed, len(records) == 1)
            completed = record["status"] == "completed"
            sorted_ok = {}
            for e in events:
                if e["type"] == "object_final":
                    ends[e["where"] + ("" if not e["why"] else " (" + e["why"].split(" (")[0] + ")")] += 1
                    sorted_ok[e["object"]] = e["where"].endswith("_box") and not e["why"]
            if not completed or not all(sorted_ok.values()):
                bad.append("seed %d: %s %s" % (seed, record["status"], record.get("reason", "")))
            kinds = set()
            for e in events:
                if e["type"] != "fault":
                    continue
                kind = "%s (%s)" % (e["kind"], e.get("agent", "?"))
                kinds.add(kind)
                injected[kind] += 1
                obj = e.get("object", -1)
                if completed and (sorted_ok.get(obj, True) if obj >= 0 else True):
                    recovered[kind] += 1
            for kind in kinds:
                runs_with[kind] += 1
            scene = next((e for e in events if e["type"] == "scene_perception"), None)
            if scene:
                injected["scene sample dropped"] += scene["dropped"]
                recovered["scene sample dropped"] += scene["dropped"] if completed else 0
                if scene["dropped"]:
                    runs_with["scene sample dropped"] += 1
    print("runs: %d (%s)" % (total, ", ".join("%s %d" % kv for kv in sorted(statuses.items()))))
    print()
    print("| object ended | count |")
    print("|---|---|")
    for where, n in sorted(ends.items()):
        print("| %s | %d |" % (where, n))
    print()
    print("| fault (event kind) | events | runs with it | recovered (run completed, object sorted) |")
    print("|---|---|---|---|")
    for kind in sorted(k for k in injected if injected[k]):
        print("| %s | %d | %d | %d (%.1f %%) |" % (kind, injected[kind], runs_with[kind],
                                                 recovered[kind],
                                                 100.0 * recovered[kind] / max(1, injected[kind])))
    if bad:
        print()
        print("not completed or not sorted:")
        for line in bad:
            print("- " + line)
    return 1 if bad else 0


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1:]))
