# Shared by the host cut-off tests: reads a run's summary, prints when host right (robots 3 and
# 4) was cut off and healed and when its robots were lost and back, and asserts that exactly
# those robots were lost, between the cut and the heal, and came back with the heal. Usage:
#   cut_report.py SUMMARY [--window CUT_FROM CUT_TO HEAL_FROM HEAL_TO] [--event TEXT]...
# (--window: bounds of the cut's and the heal's times; --event: one more event the summary must
# have, word for word). Exits 1 with the reason when an assertion fails.
import argparse
import json

parser = argparse.ArgumentParser()
parser.add_argument("summary")
parser.add_argument("--window", type=float, nargs=4)
parser.add_argument("--event", action="append", default=[])
args = parser.parse_args()
s = json.load(open(args.summary))
events = {}
for e in s["faults"]:
    events.setdefault(e["what"], e["t_s"])  # the first of each (a host may be healed twice)
cut = events["live: cut off host right (robots 3, 4)"]
heal = events["live: healed host right (robots 3, 4)"]
lost = {l["robot"]: l for l in s["losses"]}
print(f"cut off at t = {cut:.2f} s, healed at t = {heal:.2f} s; lost: " +
      ", ".join(f"robot {r} at {l['t_s']:.2f} s" + (f", back at {l['rejoined_t_s']:.2f} s" if l["rejoined"] else "")
                for r, l in sorted(lost.items())))
if args.window:
    cut_from, cut_to, heal_from, heal_to = args.window
    assert cut_from <= cut < cut_to, f"cut off at {cut}, expected in [{cut_from}, {cut_to})"
    assert heal_from <= heal < heal_to, f"healed at {heal}, expected in [{heal_from}, {heal_to})"
assert sorted(lost) == [3, 4], f"robots lost: {sorted(lost)}, expected 3 and 4"
for r, l in lost.items():
    assert cut < l["t_s"] < heal, f"robot {r} lost at {l['t_s']}, not between the cut ({cut}) and the heal ({heal})"
    assert l["rejoined"] and l["rejoined_t_s"] >= heal, f"robot {r} did not come back with the heal"
for what in args.event:
    assert what in events, f"no event {what!r}"
