#!/usr/bin/python3
"""erc-plot: figures of recorded swarm runs and of experiment tables.

A run directory (erc-launch / erc-sim --record DIR) gives
  paths.png      the map with every robot's path coloured by its speed, and each robot's speed
  order.png      polarization and pairwise order over time, low-order stretches shaded
  modes.png      robots in formation / tailgating / none mode over time, mean kappa
  distances.png  min robot-robot distance and min obstacle clearance against 2r and r
An experiment directory (table.csv) gives
  comparison.png success rate (95 % interval), travel time, order and energy per scenario
  sweep.png      with erc-experiment --sweep over two keys: success rate and the smallest
                 robot-robot distance of any trial on the grid of the two keys

It draws what the run recorded and computes no metric of its own: order, distances, clearances
(arena walls included) and mode counts come from the world's metrics.csv, the run's minima and
means from summary.json, positions and speeds from steps.csv, the map from scenario.yaml.
Only the standard library, PyYAML, numpy and matplotlib (Agg backend) are used.
"""

import argparse
import csv
import json
import math
import os
import sys

PROG = "erc-plot"
RUN_FIGURES = ("paths", "order", "modes", "distances")
EXPERIMENT_FIGURES = ("comparison", "sweep")
MODES = ("formation", "tailgating", "none")
# steps.csv's mode column: a controller's mode, or the world's watchdog braking the robot (metrics.csv
# counts those robots under none).
STEP_MODES = MODES + ("braking",)
MODE_COLOURS = {"formation": "#4c72b0", "tailgating": "#dd8452", "none": "#9a9a9a"}


class InputError(Exception):
    """A missing or malformed input: reported as one line `erc-plot: FILE: what`, exit 2."""

    def __init__(self, where, what):
        super().__init__(f"{where}: {what}")
        self.where = where
        self.what = what


# ---------------------------------------------------------------------------------------------
# Inputs

def _read_text(path):
    try:
        with open(path, encoding="utf-8") as f:
            return f.read()
    except FileNotFoundError:
        raise InputError(path, "missing (no such file)")
    except IsADirectoryError:
        raise InputError(path, "is a directory, expected a file")
    except UnicodeDecodeError:
        raise InputError(path, "not UTF-8 text")
    except OSError as e:
        raise InputError(path, f"cannot read: {e.strerror or e}")


def _number(text, where, column):
    try:
        v = float(text)
    except ValueError:
        raise InputError(where, f"column {column}: expected a number, found {text!r}")
    if not math.isfinite(v):
        raise InputError(where, f"column {column}: expected a finite number, found {text!r}")
    return v


def _number_or_null(text, where, column):
    """A recorded number; `null` (the runtime's text for a non-finite value, e.g. the clearance
    of a map without obstacles) reads as NaN."""
    return math.nan if text == "null" else _number(text, where, column)


def _integer(text, where, column):
    try:
        return int(text)
    except ValueError:
        raise InputError(where, f"column {column}: expected an integer, found {text!r}")


def _text(text, where, column):
    return text


def read_csv(path, columns, empty_hint):
    """[(where, {column: cell})] for the data rows of a CSV file whose header holds `columns`
    (each a (name, reader) pair; the reader turns a cell into a value or raises InputError)."""
    rows = list(csv.reader(_read_text(path).splitlines()))
    if not rows or not any(rows[0]):
        raise InputError(path, "empty file, expected the header " + empty_hint)
    header = [h.strip() for h in rows[0]]
    missing = [name for name, _ in columns if name not in header]
    if missing:
        raise InputError(path, f"line 1: header lacks column(s) {', '.join(missing)}")
    col = {name: header.index(name) for name, _ in columns}
    out = []
    for lineno, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        where = f"{path}:{lineno}"
        if len(row) != len(header):
            raise InputError(where, f"{len(row)} fields, expected {len(header)}")
        out.append((where, {name: read(row[col[name]].strip(), where, name) for name, read in columns}))
    if not out:
        raise InputError(path, "no data rows after the header")
    return out


def _mode(text, where, column):
    if text not in STEP_MODES:
        raise InputError(where, f"column {column}: expected one of {', '.join(STEP_MODES)}, found {text!r}")
    return STEP_MODES.index(text)


STEP_COLUMNS = tuple((c, _integer) for c in ("robot", "step")) + \
    tuple((c, _number) for c in ("t", "px", "py", "pz", "vx", "vy", "vz", "ux", "uy", "uz")) + \
    (("mode", _mode), ("kappa", _number), ("leader", _integer))


def load_steps(path):
    import numpy as np
    per_robot = {}
    for where, row in read_csv(path, STEP_COLUMNS, ",".join(c for c, _ in STEP_COLUMNS)):
        robot = row["robot"]
        entries = per_robot.setdefault(robot, [])
        if row["step"] != len(entries):
            raise InputError(where, f"robot {robot}: step {row['step']}, expected step {len(entries)} "
                             "(rows of a robot must run 0, 1, 2, ...)")
        entries.append(row)
    ids = sorted(per_robot)
    counts = {len(per_robot[r]) for r in ids}
    if len(counts) != 1:
        detail = ", ".join(f"robot {r}: {len(per_robot[r])}" for r in ids)
        raise InputError(path, f"robots have different numbers of steps ({detail})")

    def field(*names):
        return np.array([[[e[c] for c in names] for e in per_robot[r]] for r in ids], dtype=float)

    run = {
        "ids": ids,
        "t": field("t")[0, :, 0],
        "p": field("px", "py", "pz"),
        "v": field("vx", "vy", "vz"),
        "steps": counts.pop() - 1,
    }
    if run["steps"] > 0 and np.any(np.diff(run["t"]) <= 0):
        raise InputError(path, "column t does not increase with the step")
    return run


# metrics.csv, one row per step, written by the world (common/run_record.h, StepMetrics).
METRIC_COLUMNS = (("step", _integer), ("t_s", _number),
                  ("order_polarization", _number), ("order_pairwise", _number),
                  ("min_robot_distance_m", _number_or_null),
                  ("closest_robot_a", _integer), ("closest_robot_b", _integer),
                  ("min_obstacle_clearance_m", _number_or_null),
                  ("clearance_robot", _integer), ("nearest_obstacle", _text),
                  ("formation", _integer), ("tailgating", _integer), ("none", _integer),
                  ("kappa_mean_formation", _number_or_null))


def load_metrics(path, steps):
    import numpy as np
    rows = read_csv(path, METRIC_COLUMNS, ",".join(c for c, _ in METRIC_COLUMNS))
    for k, (where, row) in enumerate(rows):
        if row["step"] != k:
            raise InputError(where, f"step {row['step']}, expected step {k} (rows must run 0, 1, 2, ...)")
    if len(rows) != steps + 1:
        raise InputError(path, f"{len(rows)} rows, expected {steps + 1} (steps 0..{steps} of steps.csv)")
    out = {c: np.array([row[c] for _, row in rows], dtype=float)
           for c, read in METRIC_COLUMNS if read is not _text}
    out["nearest_obstacle"] = [row["nearest_obstacle"] for _, row in rows]
    return out


def _load_document(path, parse, error_type, describe, expected_type, expected):
    """A whole file parsed by `parse`; a parse error becomes InputError(*describe(error)), a
    document of another type than `expected_type` InputError(path, expected)."""
    text = _read_text(path)
    try:
        doc = parse(text)
    except error_type as e:
        raise InputError(*describe(e))
    if not isinstance(doc, expected_type):
        raise InputError(path, expected)
    return doc


def load_summary(path):
    return _load_document(path, json.loads, json.JSONDecodeError,
                          lambda e: (path, f"line {e.lineno}: not valid JSON ({e.msg})"), dict, "expected a JSON object")


def load_scenario(path):
    """The resolved scenario the run recorded (every key present), as PyYAML reads it."""
    import yaml

    def describe(e):
        mark = getattr(e, "problem_mark", None)
        where = f"{path}:{mark.line + 1}" if mark is not None else path
        return where, f"not valid YAML ({getattr(e, 'problem', None) or e})"

    return _load_document(path, yaml.safe_load, yaml.YAMLError, describe, dict, "expected a YAML mapping at the top")


def _scenario_view(path, doc):
    """What the figures draw from the scenario. The runtime validated and resolved it before the
    run; a file that lacks a key is not one it wrote."""
    try:
        arena = doc["map"]["arena"]
        return {
            "name": doc.get("name"),
            "radius": float(doc["robots"]["radius_m"]),
            "arena_x": tuple(float(v) for v in arena["x"]),
            "arena_y": tuple(float(v) for v in arena["y"]),
            "arena_walls": arena.get("walls", False) is True,
            "obstacles": list(doc["map"]["obstacles"] or []),
            "goal_x": float(doc["goal"]["x"]),
        }
    except (KeyError, TypeError, ValueError) as e:
        raise InputError(path, f"not a scenario the runtime wrote ({type(e).__name__}: {e})")


def _count(text, where, column):
    v = _integer(text, where, column)
    if v < 0:
        raise InputError(where, f"column {column}: expected >= 0, found {v}")
    return v


def _metric(text, where, column):
    """A table cell: empty or nan (no successful trial) reads as NaN."""
    if text == "" or text.lower() in ("nan", "-nan", "na", "n/a"):
        return math.nan
    return _number(text, where, column)


TABLE_FRACTIONS = ("success_rate", "ci_low", "ci_high")
TABLE_COLUMNS = tuple((c, _text) for c in ("scenario", "controller", "preset")) + \
    tuple((c, _count) for c in ("trials", "successes", "collisions", "timeouts")) + \
    tuple((c, _metric) for c in TABLE_FRACTIONS + (
        "order_mean", "order_sd", "travel_time_mean", "travel_time_sd", "energy_mean", "energy_sd",
        "mean_speed_paper_mean", "mean_speed_paper_sd", "min_robot_distance_mean", "min_clearance_mean"))


def _cell(text, where, column):
    """A sweep cell, "loss=0.2, delay_ms=100": [(key, value as a number or text)]."""
    parts = []
    for item in (t.strip() for t in text.split(", ") if t.strip()):
        key, eq, value = item.partition("=")
        if not eq or not key:
            raise InputError(where, f"column {column}: expected KEY=VALUE, ..., found {text!r}")
        try:
            parts.append((key, float(value)))
        except ValueError:
            parts.append((key, value))
    return tuple(parts)


# A swept experiment's table (erc-experiment --sweep) has these too.
SWEEP_COLUMNS = (("cell", _cell), ("min_robot_distance_min", _metric))


def load_table(path):
    groups = []
    header = next(csv.reader(_read_text(path).splitlines()[:1]), [])
    swept = "cell" in [h.strip() for h in header]
    columns = TABLE_COLUMNS + (SWEEP_COLUMNS if swept else ())
    for where, g in read_csv(path, columns, ",".join(c for c, _ in TABLE_COLUMNS[:4]) + ",..."):
        g.setdefault("cell", ())
        if g["successes"] > g["trials"]:
            raise InputError(where, f"successes {g['successes']} > trials {g['trials']}")
        key = (g["scenario"], g["controller"], g["preset"], g["cell"])
        if any((h["scenario"], h["controller"], h["preset"], h["cell"]) == key for h in groups):
            raise InputError(where, f"scenario {key[0]}, controller {key[1]}, preset {key[2]}"
                             + (f", cell {', '.join(f'{k}={v:g}' if isinstance(v, float) else f'{k}={v}' for k, v in key[3])}" if key[3] else "")
                             + ": a second row for the same group")
        # success_rate and its 95 % interval are fractions in [0, 1].
        for c in TABLE_FRACTIONS:
            if math.isfinite(g[c]) and not 0.0 <= g[c] <= 1.0:
                raise InputError(where, f"column {c}: expected a fraction in [0, 1], found {g[c]:g}")
        if math.isfinite(g["ci_low"]) and math.isfinite(g["ci_high"]) and g["ci_low"] > g["ci_high"] + 1e-9:
            raise InputError(where, f"ci_low {g['ci_low']:g} > ci_high {g['ci_high']:g}")
        groups.append(g)
    return groups


def find_input(path):
    """('run', dir) or ('experiment', dir) or both, by what the path holds."""
    if not os.path.exists(path):
        raise InputError(path, "no such file or directory")
    if os.path.isfile(path):
        base = os.path.basename(path)
        d = os.path.dirname(path) or "."
        if base == "steps.csv":
            return [("run", d)]
        if base == "table.csv":
            return [("experiment", d)]
        raise InputError(path, "expected a run directory (steps.csv), an experiment directory "
                         "(table.csv) or one of those files")
    kinds = []
    if os.path.exists(os.path.join(path, "steps.csv")):
        kinds.append(("run", path))
    if os.path.exists(os.path.join(path, "table.csv")):
        kinds.append(("experiment", path))
    if not kinds:
        raise InputError(path, "neither steps.csv (a run) nor table.csv (an experiment) found")
    return kinds


def runs_of(mask):
    """[(first, last)] index ranges where mask is true."""
    import numpy as np
    m = np.concatenate(([False], np.asarray(mask, dtype=bool), [False]))
    edges = np.flatnonzero(np.diff(m.astype(int)))
    return list(zip(edges[0::2], edges[1::2] - 1))


# ---------------------------------------------------------------------------------------------
# Run figures

def _title(run):
    s = run["summary"]
    scen = s.get("scenario") or run["scenario"].get("name") or os.path.basename(os.path.abspath(run["dir"]))
    parts = [str(scen)]
    if s.get("controller"):
        parts.append(f"controller {s['controller']}")
    if s.get("outcome"):
        parts.append(str(s["outcome"]))
    if isinstance(s.get("travel_time_s"), (int, float)):
        parts.append(f"{s['travel_time_s']:.2f} s")
    return ", ".join(parts)


def _robot_colours(n):
    import matplotlib
    cmap = matplotlib.colormaps["tab10"]
    return [cmap(i % 10) for i in range(n)]


def _collision_steps(run):
    """[(step, collision)] for the summary's collisions, steps clamped to the recording."""
    return [(min(max(int(c["step"]), 0), run["steps"]), c) for c in run["summary"].get("collisions", [])]


def _collision_points(run):
    """[(x, y, step)] of every robot in each of the summary's collisions."""
    index = {rid: i for i, rid in enumerate(run["ids"])}
    points = []
    for step, c in _collision_steps(run):
        for rid in c["robots"]:
            if rid in index:
                x, y = run["p"][index[rid], step, :2]
                points.append((x, y, step))
    return points


def _obstacle_patch(o, style):
    """The xy footprint of one obstacle as scenario.yaml gives it."""
    from matplotlib.patches import Circle, Polygon, Rectangle
    if "polygon" in o:
        return Polygon(o["polygon"], closed=True, **style)
    if "box" in o:
        (cx, cy), (sx, sy) = o["box"]["center"][:2], o["box"]["size"][:2]
        return Rectangle((cx - sx / 2, cy - sy / 2), sx, sy, **style)
    shape = o.get("cylinder") or o["sphere"]
    return Circle(shape["center"][:2], shape["radius_m"], **style)


def plot_paths(run, plt):
    import numpy as np
    from matplotlib.collections import LineCollection
    from matplotlib.colors import Normalize
    from matplotlib.patches import Rectangle

    scen = run["map"]
    p, v, t = run["p"], run["v"], run["t"]
    n = p.shape[0]
    speed = np.linalg.norm(v, axis=2)
    colours = _robot_colours(n)

    (ax0, ax1), (ay0, ay1) = scen["arena_x"], scen["arena_y"]
    xs = [ax0, ax1, float(p[:, :, 0].min()), float(p[:, :, 0].max())]
    ys = [ay0, ay1, float(p[:, :, 1].min()), float(p[:, :, 1].max())]
    margin = 0.03 * max(max(xs) - min(xs), max(ys) - min(ys)) + scen["radius"]
    x_lo, x_hi = min(xs) - margin, max(xs) + margin
    y_lo, y_hi = min(ys) - margin, max(ys) + margin
    aspect = (y_hi - y_lo) / (x_hi - x_lo)
    map_h = min(max(11.0 * aspect, 2.2), 8.0)

    fig = plt.figure(figsize=(13, map_h + 4.2), layout="constrained")
    gs = fig.add_gridspec(2, 1, height_ratios=[map_h + 0.9, 3.3])
    ax = fig.add_subplot(gs[0])
    axs = fig.add_subplot(gs[1])

    for o in scen["obstacles"]:
        ax.add_patch(_obstacle_patch(o, dict(facecolor="0.6", edgecolor="0.35", linewidth=0.8, zorder=1)))
    if scen["obstacles"]:
        ax.fill([], [], facecolor="0.6", edgecolor="0.35", label="obstacles")
    # Walls (map.arena.walls) are drawn solid and thick; a drawn-only arena dashed.
    arena_style = dict(linestyle="-", linewidth=2.5) if scen["arena_walls"] else dict(linestyle="--", linewidth=1.0)
    ax.add_patch(Rectangle((ax0, ay0), ax1 - ax0, ay1 - ay0, fill=False, edgecolor="black", zorder=1,
                           **arena_style))
    ax.plot([], [], color="black", label="arena walls" if scen["arena_walls"] else "arena", **arena_style)
    ax.axvline(scen["goal_x"], color="tab:green", linestyle="-.", linewidth=1.5, zorder=2,
               label=f"goal x = {scen['goal_x']:g} m")

    segments = np.concatenate([np.stack([p[i, :-1, :2], p[i, 1:, :2]], axis=1) for i in range(n)]) \
        if p.shape[1] > 1 else np.zeros((0, 2, 2))
    seg_speed = np.concatenate([(speed[i, :-1] + speed[i, 1:]) / 2 for i in range(n)]) \
        if p.shape[1] > 1 else np.zeros(0)
    vmax = float(speed.max()) if speed.size and speed.max() > 0 else 1.0
    lc = LineCollection(segments, cmap="viridis", norm=Normalize(0.0, vmax), linewidths=2.0, zorder=3)
    lc.set_array(seg_speed)
    ax.add_collection(lc)
    cbar = fig.colorbar(lc, ax=ax, pad=0.01, aspect=max(8, 12 * map_h / 4))
    cbar.set_label("speed (m/s)")

    for i in range(n):
        ax.plot(*p[i, 0, :2], marker="o", markersize=7, markerfacecolor="white",
                markeredgecolor=colours[i], markeredgewidth=2, linestyle="none", zorder=4)
        ax.plot(*p[i, -1, :2], marker="s", markersize=6, color=colours[i], markeredgecolor="black",
                linestyle="none", zorder=4)
        ax.annotate(str(run["ids"][i]), p[i, 0, :2], xytext=(-9, 0), textcoords="offset points",
                    ha="right", va="center", fontsize=8, color=colours[i], fontweight="bold")
        ax.annotate(str(run["ids"][i]), p[i, -1, :2], xytext=(6, 4), textcoords="offset points",
                    fontsize=8, color=colours[i], fontweight="bold")
    ax.plot([], [], marker="o", markerfacecolor="white", markeredgecolor="black", linestyle="none", label="start")
    ax.plot([], [], marker="s", color="0.5", markeredgecolor="black", linestyle="none", label="end")

    hits = _collision_points(run)
    if hits:
        ax.scatter([h[0] for h in hits], [h[1] for h in hits], s=140, marker="X", color="red",
                   edgecolor="black", linewidth=0.8, zorder=5, label=f"collision ({len(run['summary']['collisions'])})")

    ax.set_xlim(x_lo, x_hi)
    ax.set_ylim(y_lo, y_hi)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Robot paths coloured by speed")
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.18 if map_h < 4 else -0.08), ncols=6,
              fontsize=8, frameon=False)

    for i in range(n):
        axs.plot(t, speed[i], color=colours[i], linewidth=1.2, label=f"robot {run['ids'][i]}")
    for _, _, step in hits:
        axs.axvline(t[step], color="red", linewidth=1.0, linestyle=":")
    if hits:
        axs.plot([], [], color="red", linewidth=1.0, linestyle=":", label="collision")
    axs.set_xlim(t[0], t[-1] if t[-1] > t[0] else t[0] + 1)
    axs.set_ylim(bottom=0)
    axs.set_xlabel("time (s)")
    axs.set_ylabel("speed |v| (m/s)")
    axs.set_title("Speed of each robot")
    axs.grid(True, alpha=0.3)
    axs.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=min(n + 1, 10), fontsize=8,
               frameon=False)
    fig.suptitle(f"Paths: {_title(run)}")
    return fig


def _summary_number(run, key):
    v = run["summary"].get(key)
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else math.nan


def plot_order(run, plt, low):
    import numpy as np
    m = run["metrics"]
    t, pol, pair = m["t_s"], m["order_polarization"], m["order_pairwise"]
    # Step 0 is the start at rest: order is measured over steps 1..K, as in the summary.
    if len(t) > 1:
        t, pol, pair = t[1:], pol[1:], pair[1:]
    fig, ax = plt.subplots(figsize=(12, 4.8), layout="constrained")
    mask = pol < low
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    first = True
    for a, b in runs_of(mask):
        ax.axvspan(t[a] - dt / 2, t[b] + dt / 2, color="red", alpha=0.18, linewidth=0,
                   label=(f"polarization < {low:g} ({100 * mask.mean():.1f} % of the time)" if first else None))
        first = False
    ax.plot(t, pol, color="tab:blue", linewidth=1.4, gid="order_polarization",
            label=f"polarization |(1/n) Σ v_i/|v_i|| (mean {_summary_number(run, 'order_polarization'):.4f})")
    ax.plot(t, pair, color="tab:purple", linewidth=1.1, linestyle="--", gid="order_pairwise",
            label=f"pairwise cosine (mean {_summary_number(run, 'order_pairwise'):.4f})")
    ax.axhline(low, color="red", linewidth=0.8, linestyle=":", label=f"low-order threshold {low:g}")
    ax.set_xlim(t[0], t[-1] if t[-1] > t[0] else t[0] + 1)
    ymin = min(0.0, float(min(pol.min(), pair.min())))
    ax.set_ylim(ymin - 0.02, 1.05)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("order (1 = aligned)")
    ax.set_title(f"Order over time: {_title(run)}")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncols=2, fontsize=9, frameon=False)
    return fig


def plot_modes(run, plt):
    import numpy as np
    m = run["metrics"]
    t = m["t_s"]
    counts = np.stack([m[name] for name in MODES])  # (3, K+1)
    kappa = m["kappa_mean_formation"].copy()
    n = len(run["ids"])
    # Row k carries the decisions that produced state k; row 0 (the start) has none, so the
    # decisions of row k are drawn over (t[k-1], t[k]] for k = 1..K.
    if len(t) > 1:
        counts[:, 0], kappa[0] = counts[:, 1], kappa[1]
        counted = slice(1, None)
    else:
        counted = slice(0, None)
    fig, ax = plt.subplots(figsize=(12, 5.2), layout="constrained")
    bottom = np.zeros(len(t))
    total = max(1, counts[:, counted].sum())
    for k, name in enumerate(MODES):
        top = bottom + counts[k]
        share = 100.0 * counts[k, counted].sum() / total
        ax.fill_between(t, bottom, top, step="pre", color=MODE_COLOURS[name], alpha=0.85, linewidth=0,
                        label=f"{name} ({share:.1f} % of robot-steps)")
        bottom = top
    ax.set_xlim(t[0], t[-1] if t[-1] > t[0] else t[0] + 1)
    ax.set_ylim(0, n)
    ax.set_yticks(range(n + 1))
    ax.set_xlabel("time (s)")
    ax.set_ylabel("number of robots in each mode")
    ax.set_title(f"Modes over time: {_title(run)}")

    ax2 = ax.twinx()
    finite = kappa[counted][np.isfinite(kappa[counted])]
    label = "mean kappa over robots in formation"
    label += f" (overall {finite.mean():.3f}, min {finite.min():.3f})" if finite.size else ": no robot in formation"
    ax2.plot(t, kappa, color="black", linewidth=1.5, label=label, drawstyle="steps-pre", gid="kappa_mean_formation")
    ax2.set_ylim(0, 1.2 * max(1.0, float(finite.max()) if finite.size else 1.0))
    ax2.set_ylabel("kappa (formation scale, 1 = task shape)")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncols=2, fontsize=9,
              frameon=False)
    return fig


def plot_distances(run, plt):
    import numpy as np
    m = run["metrics"]
    t = m["t_s"]
    r = run["map"]["radius"]
    collisions = _collision_steps(run)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(12, 6.8), sharex=True, layout="constrained")
    for ax, key, limit, lname, what, kind in (
            (a1, "min_robot_distance_m", 2 * r, "2r", "min robot-robot distance (centres)", "robot_robot"),
            (a2, "min_obstacle_clearance_m", r, "r", "min obstacle clearance (centre to surface)", "robot_obstacle")):
        d = m[key]
        finite = d[np.isfinite(d)]
        if finite.size:
            ax.plot(t, d, color="tab:blue", linewidth=1.3, gid=key,
                    label=f"{what}, min {_summary_number(run, key):.3f} m")
            # Zoom on the range near contact: clip far-away values (noted in the legend).
            cap = max(6.0 * limit, 3.0)
            clipped = float(finite.max()) > cap
            ax.set_ylim(0, cap if clipped else max(float(finite.max()) * 1.08, limit * 1.6))
            if clipped:
                ax.plot([], [], linestyle="none", label=f"(axis clipped at {cap:.1f} m, max {finite.max():.1f} m)")
            below = d < limit
            if below.any():
                ax.fill_between(t, 0, 1, where=below, transform=ax.get_xaxis_transform(), color="red",
                                alpha=0.15, linewidth=0, label=f"below {lname}")
        else:
            ax.text(0.5, 0.5, "no obstacles in the map" if kind == "robot_obstacle" else "a single robot",
                    transform=ax.transAxes, ha="center", va="center", color="0.4")
            ax.set_ylim(0, limit * 2)
        ax.axhline(limit, color="red", linestyle="--", linewidth=1.2,
                   label=f"contact limit {lname} = {limit:.2f} m")
        marked = [s for s, c in collisions if c.get("kind") == kind]
        if marked and finite.size:
            ax.scatter(t[marked], d[marked], marker="X", s=90, color="red", edgecolor="black",
                       zorder=5, label=f"collision ({len(marked)})")
        ax.set_ylabel("distance (m)")
        ax.set_title(what[0].upper() + what[1:])
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=9, framealpha=0.9)
    a2.set_xlabel("time (s)")
    a2.set_xlim(t[0], t[-1] if t[-1] > t[0] else t[0] + 1)
    fig.suptitle(f"Distances: {_title(run)}")
    return fig


def plotted_series(fig):
    """{gid: {"x": [...], "y": [...]}} of the figure's lines that carry a gid: the data drawn."""
    out = {}
    for ax in fig.axes:
        for line in ax.get_lines():
            if line.get_gid():
                out[line.get_gid()] = {k: [float(v) if math.isfinite(v) else None for v in data]
                                       for k, data in (("x", line.get_xdata()), ("y", line.get_ydata()))}
    return out


# ---------------------------------------------------------------------------------------------
# Experiment figure

def plot_comparison(groups, plt, title):
    import numpy as np
    scenarios = list(dict.fromkeys(g["scenario"] for g in groups))
    variants = list(dict.fromkeys((g["controller"], g["preset"]) for g in groups))
    by_key = {(g["scenario"], g["controller"], g["preset"]): g for g in groups}
    import matplotlib
    cmap = matplotlib.colormaps["tab10" if len(variants) <= 10 else "tab20"]
    colours = {v: cmap(i % cmap.N) for i, v in enumerate(variants)}
    width = 0.8 / len(variants)
    x = np.arange(len(scenarios))

    fig = plt.figure(figsize=(max(12, 2.2 + 1.6 * len(scenarios) * max(1, len(variants) / 3)), 9.2),
                     layout="constrained")
    gs = fig.add_gridspec(3, 2, height_ratios=[1, 1, 0.11 * (1 + (len(variants) - 1) // 6)])
    axes = np.array([[fig.add_subplot(gs[r, c]) for c in range(2)] for r in range(2)])
    legend_ax = fig.add_subplot(gs[2, :])
    legend_ax.axis("off")
    panels = (
        (axes[0, 0], "success_rate", None, "success rate (%)", "Success rate with 95 % interval", 100.0),
        (axes[0, 1], "travel_time_mean", "travel_time_sd", "travel time (s)", "Travel time (successful trials)", 1.0),
        (axes[1, 0], "order_mean", "order_sd", "order (polarization)", "Order (successful trials)", 1.0),
        (axes[1, 1], "energy_mean", "energy_sd", "energy (m²/s³)", "Energy (successful trials)", 1.0),
    )
    for ax, key, sd_key, ylabel, ptitle, scale in panels:
        tops = [0.0]
        for j, var in enumerate(variants):
            xs = x - 0.4 + width * (j + 0.5)
            vals, lo, hi, sds = [], [], [], []
            for s in scenarios:
                g = by_key.get((s,) + var)
                val = g[key] * scale if g is not None else math.nan
                vals.append(val)
                if key == "success_rate" and g is not None:
                    l = g["ci_low"] * 100 if math.isfinite(g["ci_low"]) else val
                    h = g["ci_high"] * 100 if math.isfinite(g["ci_high"]) else val
                    lo.append(max(0.0, val - l) if math.isfinite(val) else 0.0)
                    hi.append(max(0.0, h - val) if math.isfinite(val) else 0.0)
                sds.append(g[sd_key] if (g is not None and sd_key and math.isfinite(g[sd_key])) else 0.0)
            vals = np.array(vals)
            ok = np.isfinite(vals)
            if key == "success_rate":
                err = np.array([lo, hi])
            else:
                err = np.array(sds)
            label = f"{var[0]} / {var[1]}" if var[1] else var[0]
            ax.bar(xs[ok], vals[ok], width * 0.92, color=colours[var], edgecolor="black", linewidth=0.5,
                   yerr=err[..., ok] if err.size else None, capsize=3, error_kw={"linewidth": 1.0},
                   label=label)
            for xi, s, good in zip(xs, scenarios, ok):
                g = by_key.get((s,) + var)
                if g is None:
                    continue
                if key == "success_rate":
                    ax.annotate(f"{g['successes']}/{g['trials']}", (xi, 0), xytext=(0, 2),
                                textcoords="offset points", ha="center", va="bottom", fontsize=7,
                                rotation=90 if len(variants) > 4 else 0)
                elif not good:
                    ax.annotate("n/a", (xi, 0), xytext=(0, 2), textcoords="offset points",
                                ha="center", va="bottom", fontsize=7, color="0.3")
            if ok.any():
                up = vals[ok] + (err[1][ok] if key == "success_rate" else err[ok])
                tops.append(float(np.max(up)))
        ax.set_xticks(x, scenarios, rotation=15 if len(scenarios) > 3 else 0)
        ax.set_xlim(-0.6, len(scenarios) - 0.4)
        if key == "success_rate":
            ax.set_ylim(0, 109)
        elif key == "order_mean":
            ax.set_ylim(0, 1.08)
        else:
            ax.set_ylim(0, max(tops) * 1.12 if max(tops) > 0 else 1.0)
        ax.set_xlabel("scenario")
        ax.set_ylabel(ylabel)
        ax.set_title(ptitle if key == "success_rate" else ptitle + ", mean ± sd")
        ax.grid(True, axis="y", alpha=0.3)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    legend_ax.legend(handles, labels, loc="center", ncols=min(len(variants), 6),
                     title="controller / preset", fontsize=9, frameon=False)
    fig.suptitle(f"Comparison: {title}")
    return fig


# ---------------------------------------------------------------------------------------------
# Main

def plot_sweep(groups, plt, title):
    """An experiment swept over two keys (erc-experiment --sweep A=... --sweep B=...): per
    scenario and preset, success rate and the smallest robot-robot distance of any trial, over
    the grid of the two keys."""
    import numpy as np
    keys = [k for k, _ in groups[0]["cell"]]
    if len(keys) != 2 or any([k for k, _ in g["cell"]] != keys for g in groups):
        raise InputError(title, "the sweep figure needs every row swept over the same two keys, found "
                         + "; ".join(sorted({", ".join(k for k, _ in g["cell"]) for g in groups})))
    xs = sorted({g["cell"][0][1] for g in groups}, key=lambda v: (isinstance(v, str), v))
    ys = sorted({g["cell"][1][1] for g in groups}, key=lambda v: (isinstance(v, str), v))
    variants = list(dict.fromkeys((g["scenario"], g["controller"], g["preset"]) for g in groups))
    fig, axes = plt.subplots(len(variants), 2, figsize=(10.5, 0.6 + 3.6 * len(variants)), squeeze=False,
                             layout="constrained")
    fmt = lambda v: f"{v:g}" if isinstance(v, float) else str(v)
    for row, variant in enumerate(variants):
        cells = {(g["cell"][0][1], g["cell"][1][1]): g for g in groups
                 if (g["scenario"], g["controller"], g["preset"]) == variant}
        for col, (key, label, cmap, lo, hi, text) in enumerate((
                ("success_rate", "success (%)", "RdYlGn", 0.0, 100.0, lambda v: f"{v:.0f}"),
                ("min_robot_distance_min", "smallest robot-robot distance (m)", "viridis", None, None,
                 lambda v: f"{v:.3f}"))):
            scale = 100.0 if key == "success_rate" else 1.0
            grid = np.full((len(ys), len(xs)), np.nan)
            for (x, y), g in cells.items():
                grid[ys.index(y), xs.index(x)] = g[key] * scale
            ax = axes[row, col]
            im = ax.imshow(grid, origin="lower", cmap=cmap, vmin=lo, vmax=hi, aspect="auto")
            for (i, j), v in np.ndenumerate(grid):
                if math.isfinite(v):
                    ax.text(j, i, text(v), ha="center", va="center", fontsize=9,
                            color="black" if key == "success_rate" else "white")
            ax.set_xticks(range(len(xs)), [fmt(v) for v in xs])
            ax.set_yticks(range(len(ys)), [fmt(v) for v in ys])
            ax.set_xlabel(keys[0])
            ax.set_ylabel(keys[1])
            ax.set_title(f"{variant[0]}, {variant[2]}: {label}")
            fig.colorbar(im, ax=ax, shrink=0.85)
    fig.suptitle(f"{title}: sweep over {keys[0]} x {keys[1]}")
    return fig


def load_run(d):
    run = {"dir": d}
    run.update(load_steps(os.path.join(d, "steps.csv")))
    run["metrics"] = load_metrics(os.path.join(d, "metrics.csv"), run["steps"])
    run["summary"] = load_summary(os.path.join(d, "summary.json"))
    path = os.path.join(d, "scenario.yaml")
    run["scenario"] = load_scenario(path)
    run["map"] = _scenario_view(path, run["scenario"])
    return run


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog=PROG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Plot recorded swarm runs and experiment tables (figures like the paper's).",
        epilog=(
            "inputs, decided by content:\n"
            "  run directory (steps.csv, metrics.csv, summary.json, scenario.yaml; from --record DIR)\n"
            "      -> paths, order, modes, distances\n"
            "  experiment directory (table.csv)\n"
            "      -> comparison, or sweep when erc-experiment --sweep made it\n"
            "A file path (DIR/steps.csv, DIR/table.csv) is accepted too. The paths written are\n"
            "printed, one a line. With several inputs and --out, each input's figures go to\n"
            "OUT/<input folder name>/.\n\n"
            "exit codes: 0 figures written, 2 bad usage or a missing or malformed input\n"
            "(one line 'erc-plot: FILE: what is wrong' on stderr).\n\n"
            "examples:\n"
            "  erc-plot runs/paper-pentagon\n"
            "  erc-plot runs/run1 --out runs/figs --format svg --only paths,order\n"
            "  erc-plot experiments/table1 --low-order 0.9"))
    ap.add_argument("paths", nargs="+", metavar="PATH", help="run or experiment directory")
    ap.add_argument("--out", metavar="DIR", help="where to write the figures (default: each input's directory)")
    ap.add_argument("--format", choices=("png", "svg"), default="png", help="image format (default png)")
    ap.add_argument("--low-order", type=float, default=0.95, metavar="X",
                    help="order.png shades steps with polarization below X (default 0.95)")
    ap.add_argument("--dpi", type=int, default=110, help="PNG resolution (default 110)")
    ap.add_argument("--only", metavar="LIST",
                    help="comma-separated subset of: " + ", ".join(RUN_FIGURES + EXPERIMENT_FIGURES))
    ap.add_argument("--dump-series", action="store_true",
                    help="also write NAME.series.json next to each run figure: the x and y data of "
                         "its curves (order, distances, kappa) exactly as drawn, null for gaps")
    args = ap.parse_args(argv)
    if not 0.0 < args.low_order <= 1.0:
        ap.error(f"--low-order: expected a number in (0, 1], found {args.low_order:g}")
    if not 20 <= args.dpi <= 600:
        ap.error(f"--dpi: expected 20..600, found {args.dpi}")
    if args.only:
        wanted = [w.strip() for w in args.only.split(",") if w.strip()]
        bad = [w for w in wanted if w not in RUN_FIGURES + EXPERIMENT_FIGURES]
        if bad or not wanted:
            ap.error(f"--only: expected names from {', '.join(RUN_FIGURES + EXPERIMENT_FIGURES)}, "
                     f"found {args.only!r}")
        args.only = set(wanted)
    else:
        args.only = set(RUN_FIGURES + EXPERIMENT_FIGURES)
    return args


def output_dirs(jobs, out):
    """One output directory per job: the input's own, OUT, or OUT/<input folder name>."""
    dirs = []
    seen = {}
    distinct_inputs = list(dict.fromkeys(os.path.abspath(d) for _, d, _ in jobs))
    for kind, d, _ in jobs:
        if out is None:
            dirs.append(d)
        elif len(distinct_inputs) == 1:
            dirs.append(out)
        else:
            name = os.path.basename(os.path.abspath(d)) or "input"
            key = os.path.abspath(d)
            if key not in seen:
                used = set(seen.values())
                candidate, k = name, 2
                while candidate in used:
                    candidate, k = f"{name}-{k}", k + 1
                seen[key] = candidate
            dirs.append(os.path.join(out, seen[key]))
    for od in dict.fromkeys(dirs):
        try:
            os.makedirs(od, exist_ok=True)
        except OSError as e:
            raise InputError(od, f"cannot create the output directory: {e.strerror or e}")
        if not os.access(od, os.W_OK):
            raise InputError(od, "output directory is not writable")
    return dirs


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        # Read every input before drawing anything.
        jobs = []
        for path in args.paths:
            for kind, d in find_input(path):
                data = load_run(d) if kind == "run" else load_table(os.path.join(d, "table.csv"))
                jobs.append((kind, d, data))
        out_dirs = output_dirs(jobs, args.out)
    except InputError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 2

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    matplotlib.rcParams.update({"svg.hashsalt": "erc-plot", "font.size": 10,
                                "axes.titlesize": 11, "figure.titlesize": 12})

    written = []
    for (kind, d, data), od in zip(jobs, out_dirs):
        if kind == "run":
            figures = [
                ("paths", lambda: plot_paths(data, plt)),
                ("order", lambda: plot_order(data, plt, args.low_order)),
                ("modes", lambda: plot_modes(data, plt)),
                ("distances", lambda: plot_distances(data, plt)),
            ]
        else:
            title = os.path.basename(os.path.abspath(d))
            if any(g["cell"] for g in data):
                figures = [("sweep", lambda: plot_sweep(data, plt, title))]
            else:
                figures = [("comparison", lambda: plot_comparison(data, plt, title))]
        for name, make in figures:
            if name not in args.only:
                continue
            target = os.path.join(od, f"{name}.{args.format}")
            fig = make()
            meta = {"Date": None} if args.format == "svg" else {"Software": "erc-plot (matplotlib)"}
            try:
                fig.savefig(target, format=args.format, dpi=args.dpi, metadata=meta)
                series = plotted_series(fig) if args.dump_series else None
                if series:
                    with open(os.path.join(od, f"{name}.series.json"), "w", encoding="utf-8") as f:
                        json.dump(series, f)
            except OSError as e:
                print(f"{PROG}: {e.filename or target}: cannot write: {e.strerror or e}", file=sys.stderr)
                return 2
            finally:
                plt.close(fig)
            written.append(target)
            print(target, flush=True)
    if not written:
        print(f"{PROG}: nothing to plot: --only selects no figure for these inputs", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
