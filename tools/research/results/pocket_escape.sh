#!/usr/bin/env bash
# How long a robot takes to get out of a pocket (docs/results.md, Getting out of a pocket): three
# robots before a wall whose only opening (1.4 m) is below a pocket of two fins against the
# wall's face; robot 0 starts at the pocket's bottom. Pockets 0.9, 1.2 and 1.6 m wide and 1, 2
# and 3 m deep, each also mirrored (the opening above it), run in-process with the safe preset
# and with its ablation safe-no-pocket-escape. Writes docs/results/pocket-escape.md (per map: when
# robot 0 was out of the pocket, a body clear of its fins, and the run's outcome) and prints it.
# A few seconds. Usage: tools/research/results/pocket_escape.sh [--out DIR] [--table FILE]   (build first)
source "$(dirname "$0")/lib.sh"
out=$top/runs/results/pocket-escape table=$res/pocket-escape.md
while [ $# -gt 0 ]; do
  case $1 in
    --out) out=$2; shift 2 ;;
    --table) table=$2; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "pocket_escape.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
rm -rf "$out" && mkdir -p "$out"
"$py" - "$out" "$bin/erc-sim" > "$table" <<'PYEOF'
import csv, json, os, subprocess, sys
out, sim = sys.argv[1], sys.argv[2]
presets = ["safe", "safe-no-pocket-escape"]
face, lane = 8.0, 5.6  # the wall's face (x) and the pocket's centre line (y), before mirroring
def scenario(width, depth, mirrored):
    y = (lambda v: 8.0 - v) if mirrored else (lambda v: v)
    fin = 0.3
    boxes = [("wall_lower", (8.25, 1.0), (0.5, 2.0)), ("wall_upper", (8.25, 5.7), (0.5, 4.6)),
             ("fin_lower", (face - depth / 2, lane - width / 2 - fin / 2), (depth, fin)),
             ("fin_upper", (face - depth / 2, lane + width / 2 + fin / 2), (depth, fin))]
    obstacles = "\n".join("    - {name: %s, box: {center: [%.3f, %.3f, 1], size: [%.3f, %.3f, 4]}}"
                          % (n, c[0], y(c[1]), s[0], s[1]) for n, c, s in boxes)
    return """name: pocket-w%.1f-d%.0f%s
seed: 1
robots:
  radius_m: 0.3
  starts: [[%.2f, %.2f, 0], [4, %.2f, 0], [2.5, %.2f, 0]]
task: {shape: polygon, radius_m: 1}
map:
  arena: {x: [0, 20], y: [0, 8], walls: true}
  obstacles:
%s
goal: {x: 14}
time: {step_s: 0.05, limit_s: 90}
""" % (width, depth, "-mirrored" if mirrored else "", face - 0.7, y(lane), y(2.7), y(2.7), obstacles)
def out_of_pocket(steps, width, depth, mirrored):
    # The first time robot 0's centre is a body (0.6 m) clear of the fins: past their ends, or
    # beyond either of them across.
    for r in csv.DictReader(open(steps)):
        if r["robot"] != "0":
            continue
        x, y = float(r["px"]), float(r["py"])
        across = abs((8.0 - y if mirrored else y) - lane)
        if x < face - depth - 0.6 or across > width / 2 + 0.3 + 0.6:
            return float(r["t"])
    return None
rows = []
for mirrored in (False, True):
    for width in (0.9, 1.2, 1.6):
        for depth in (1.0, 2.0, 3.0):
            path = os.path.join(out, "pocket-w%.1f-d%.0f%s.yaml" % (width, depth, "-mirrored" if mirrored else ""))
            open(path, "w").write(scenario(width, depth, mirrored))
            cells = []
            for preset in presets:
                rec = path[:-5] + "-" + preset
                subprocess.run([sim, path, "--set", "preset=" + preset, "--record", rec, "--quiet"], check=False)
                s = json.load(open(rec + "/summary.json"))
                t = out_of_pocket(rec + "/steps.csv", width, depth, mirrored)
                contact = " (contact)" if s["collisions"] else ""
                cells.append("%s | %s%s" % ("%.1f" % t if t is not None else "not out",
                                            "%.1f s" % s["travel_time_s"] if s["outcome"] == "success" else s["outcome"], contact))
            rows.append("| %.1f | %.0f | %s | %s |" % (width, depth, "above" if mirrored else "below", " | ".join(cells)))
print("Robot 0 starts at the bottom of a pocket (two fins against a wall's face, the wall's only opening, 1.4 m, "
      "beyond one of them), two robots before the opening; in-process, 90 s limit "
      "(`tools/research/results/pocket_escape.sh`). Out: the first time (s) robot 0 is a body clear of the fins.\n")
print("| pocket width (m) | depth (m) | opening | out, `safe` (s) | run, `safe` | out, `safe-no-pocket-escape` (s) | run, `safe-no-pocket-escape` |")
print("|---|---|---|---|---|---|---|")
print("\n".join(rows))
PYEOF
cat "$table"
