#!/usr/bin/python3
"""erc-plot: figures of recorded swarm runs and of experiment tables.

A run directory (erc-launch / erc-sim --record DIR: steps.csv, summary.json, scenario.yaml) gives
  paths.png      the map with every robot's path coloured by its speed, and each robot's speed
  order.png      polarization and pairwise order over time, low-order stretches shaded
  modes.png      robots in formation / tailgating / none mode over time, mean kappa
  distances.png  min robot-robot distance and min obstacle clearance against 2r and r
An experiment directory (table.csv) gives
  comparison.png success rate (95 % interval), travel time, order and energy per scenario

Only the standard library, numpy and matplotlib (Agg backend) are used.
"""

import argparse
import csv
import json
import math
import os
import re
import sys

PROG = "erc-plot"
RUN_FIGURES = ("paths", "order", "modes", "distances")
EXPERIMENT_FIGURES = ("comparison",)
MODES = ("formation", "tailgating", "none")
MODE_COLOURS = {"formation": "#4c72b0", "tailgating": "#dd8452", "none": "#9a9a9a"}


class InputError(Exception):
    """A missing or malformed input: reported as one line `erc-plot: FILE: what`, exit 2."""

    def __init__(self, where, what):
        super().__init__(f"{where}: {what}")
        self.where = where
        self.what = what


# ---------------------------------------------------------------------------------------------
# A small YAML reader for the subset the scenario files use: block mappings and sequences by
# indentation, flow sequences [..] and flow mappings {..} (possibly spanning lines), plain,
# single- and double-quoted scalars, comments. No anchors, tags, block scalars or multi-docs.

class YamlError(Exception):
    def __init__(self, line, what):
        super().__init__(f"line {line}: {what}")
        self.line = line
        self.what = what


_INT_RE = re.compile(r"^[-+]?(0|[1-9][0-9]*)$")
_FLOAT_RE = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


def _resolve_plain(text):
    if text in ("", "~", "null", "Null", "NULL"):
        return None
    if text in ("true", "True", "TRUE"):
        return True
    if text in ("false", "False", "FALSE"):
        return False
    if _INT_RE.match(text):
        return int(text)
    if _FLOAT_RE.match(text):
        return float(text)
    low = text.lower()
    if low in (".inf", "+.inf"):
        return math.inf
    if low == "-.inf":
        return -math.inf
    if low == ".nan":
        return math.nan
    return text


def _strip_comment(line):
    """The line without a trailing comment (a # at the start or after blank, outside quotes)."""
    quote = None
    i = 0
    while i < len(line):
        c = line[i]
        if quote == '"':
            if c == "\\":
                i += 1
            elif c == '"':
                quote = None
        elif quote == "'":
            if c == "'":
                if i + 1 < len(line) and line[i + 1] == "'":
                    i += 1
                else:
                    quote = None
        elif c in "\"'" and (i == 0 or line[i - 1] in " \t[{,:-"):
            quote = c
        elif c == "#" and (i == 0 or line[i - 1] in " \t"):
            return line[:i]
        i += 1
    return line


def _bracket_depth(text):
    depth = 0
    quote = None
    i = 0
    while i < len(text):
        c = text[i]
        if quote == '"':
            if c == "\\":
                i += 1
            elif c == '"':
                quote = None
        elif quote == "'":
            if c == "'":
                quote = None
        elif c in "\"'" and (i == 0 or text[i - 1] in " \t[{,:"):
            quote = c
        elif c in "[{":
            depth += 1
        elif c in "]}":
            depth -= 1
        i += 1
    return depth


class _Flow:
    """Recursive descent over one flow value (a scalar, [..] or {..})."""

    _ESCAPES = {"n": "\n", "t": "\t", "r": "\r", '"': '"', "\\": "\\", "/": "/", "0": "\0",
                " ": " ", "a": "\a", "b": "\b", "e": "\x1b", "f": "\f", "v": "\v"}

    def __init__(self, text, line):
        self.s = text
        self.i = 0
        self.line = line

    def fail(self, what):
        raise YamlError(self.line, what)

    def skip(self):
        while self.i < len(self.s) and self.s[self.i] in " \t\n":
            self.i += 1

    def peek(self):
        self.skip()
        return self.s[self.i] if self.i < len(self.s) else ""

    def parse_all(self):
        value = self.value(top=True)
        self.skip()
        if self.i != len(self.s):
            self.fail(f"unexpected text after a value: {self.s[self.i:]!r}")
        return value

    def value(self, top=False, key=False):
        c = self.peek()
        if c == "[":
            return self.sequence()
        if c == "{":
            return self.mapping()
        if c == '"':
            return self.double_quoted()
        if c == "'":
            return self.single_quoted()
        return self.plain(top, key)

    def closes(self, close, what):
        """After an item of a flow collection: True, past `close`, at its end;
        False, past any comma, before the next item. A trailing comma is allowed."""
        c = self.peek()
        if c == ",":
            self.i += 1
            c = self.peek()
            if c != close:
                return False
        if c == close:
            self.i += 1
            return True
        pair = "[..]" if close == "]" else "{..}"
        self.fail(f"a flow {what} {pair} is not closed" if not c else f"expected , or {close} in a flow {what}, found {c!r}")

    def sequence(self):
        self.i += 1
        items = []
        if self.peek() == "]":
            self.i += 1
            return items
        while True:
            items.append(self.value())
            if self.closes("]", "sequence"):
                return items

    def mapping(self):
        self.i += 1
        out = {}
        if self.peek() == "}":
            self.i += 1
            return out
        while True:
            k = self.value(key=True)
            if self.peek() != ":":
                self.fail(f"expected ':' after the key {k!r} in a flow mapping")
            self.i += 1
            if self.peek() in (",", "}"):
                v = None
            else:
                v = self.value()
            if not isinstance(k, (str, int, float, bool)) and k is not None:
                self.fail("a flow mapping key must be a scalar")
            if k in out:
                self.fail(f"duplicate key {k!r}")
            out[k] = v
            if self.closes("}", "mapping"):
                return out

    def double_quoted(self):
        self.i += 1
        out = []
        while self.i < len(self.s):
            c = self.s[self.i]
            if c == '"':
                self.i += 1
                return "".join(out)
            if c == "\\":
                if self.i + 1 >= len(self.s):
                    break
                e = self.s[self.i + 1]
                if e in self._ESCAPES:
                    out.append(self._ESCAPES[e])
                    self.i += 2
                elif e in "xuU":
                    width = {"x": 2, "u": 4, "U": 8}[e]
                    digits = self.s[self.i + 2:self.i + 2 + width]
                    if len(digits) != width or not all(d in "0123456789abcdefABCDEF" for d in digits):
                        self.fail(f"bad escape \\{e}{digits}")
                    out.append(chr(int(digits, 16)))
                    self.i += 2 + width
                else:
                    self.fail(f"unknown escape \\{e}")
                continue
            out.append(c)
            self.i += 1
        self.fail("a double-quoted string is not closed")

    def single_quoted(self):
        self.i += 1
        out = []
        while self.i < len(self.s):
            c = self.s[self.i]
            if c == "'":
                if self.s[self.i + 1:self.i + 2] == "'":
                    out.append("'")
                    self.i += 2
                    continue
                self.i += 1
                return "".join(out)
            out.append(c)
            self.i += 1
        self.fail("a single-quoted string is not closed")

    def plain(self, top, key):
        start = self.i
        while self.i < len(self.s):
            c = self.s[self.i]
            if not top and c in ",[]{}":
                break
            if key and c == ":":
                break
            if not top and c == ":" and (self.i + 1 >= len(self.s) or self.s[self.i + 1] in " ,]}"):
                break
            self.i += 1
        text = self.s[start:self.i].strip()
        if not text and not top:
            self.fail("expected a value")
        return _resolve_plain(text)


def _split_key(content, line):
    """For a block mapping line `key: value`: (key, value text), or None if it is not one."""
    if content[:1] in "\"'":
        f = _Flow(content, line)
        k = f.value(key=True)
        rest = content[f.i:]
        if rest.startswith(":") and (len(rest) == 1 or rest[1] in " \t"):
            return k, rest[1:].strip()
        return None
    if content[:1] in "[{":
        return None
    m = re.search(r":(\s|$)", content)
    if not m:
        return None
    return _resolve_plain(content[:m.start()].strip()), content[m.end():].strip()


def parse_yaml(text):
    """The document as nested dicts / lists / scalars. Raises YamlError."""
    lines = []  # (line number, indent, content)
    raw = text.split("\n")
    i = 0
    while i < len(raw):
        number = i + 1
        body = _strip_comment(raw[i].rstrip("\r")).rstrip()
        i += 1
        if not body.strip() or body.strip() in ("---", "..."):
            continue
        stripped = body.lstrip(" ")
        if stripped.startswith("\t"):
            raise YamlError(number, "tab in indentation")
        indent = len(body) - len(stripped)
        # A flow collection may go on over the next lines: join them.
        while _bracket_depth(stripped) > 0 and i < len(raw):
            stripped += " " + _strip_comment(raw[i].rstrip("\r")).strip()
            i += 1
        if _bracket_depth(stripped) > 0:
            raise YamlError(number, "a flow collection [..] or {..} is not closed")
        lines.append((number, indent, stripped))

    def block(idx, indent):
        number, ind, content = lines[idx]
        if content == "-" or content.startswith("- "):
            return sequence(idx, indent)
        if _split_key(content, number) is not None:
            return mapping(idx, indent)
        value = _Flow(content, number).parse_all()
        return value, idx + 1

    def nested(idx, parent_indent, number, allow_same_indent_seq):
        """The value of a key or dash with nothing after it on its own line."""
        if idx < len(lines):
            nnum, nind, ncontent = lines[idx]
            if nind > parent_indent:
                return block(idx, nind)
            if allow_same_indent_seq and nind == parent_indent and (ncontent == "-" or ncontent.startswith("- ")):
                return sequence(idx, nind)
        return None, idx

    def sequence(idx, indent):
        items = []
        while idx < len(lines):
            number, ind, content = lines[idx]
            if ind < indent:
                break
            if ind > indent:
                raise YamlError(number, "bad indentation")
            if not (content == "-" or content.startswith("- ")):
                break
            rest = content[1:].lstrip(" ")
            if not rest:
                value, idx = nested(idx + 1, indent, number, False)
                items.append(value)
                continue
            inner_indent = indent + (len(content) - len(rest))
            if rest == "-" or rest.startswith("- ") or _split_key(rest, number) is not None:
                # An entry starting on the dash's line: parse it as a block at the inner indent.
                lines[idx] = (number, inner_indent, rest)
                value, idx = block(idx, inner_indent)
            else:
                value = _Flow(rest, number).parse_all()
                idx += 1
            items.append(value)
        return items, idx

    def mapping(idx, indent):
        out = {}
        while idx < len(lines):
            number, ind, content = lines[idx]
            if ind < indent:
                break
            if ind > indent:
                raise YamlError(number, "bad indentation")
            kv = _split_key(content, number)
            if kv is None:
                if content == "-" or content.startswith("- "):
                    raise YamlError(number, "a sequence entry where a mapping key was expected")
                raise YamlError(number, f"expected 'key: value', found {content!r}")
            key, rest = kv
            if key in out:
                raise YamlError(number, f"duplicate key {key!r}")
            if rest:
                out[key] = _Flow(rest, number).parse_all()
                idx += 1
            else:
                out[key], idx = nested(idx + 1, indent, number, True)
        return out, idx

    if not lines:
        return None
    value, idx = block(0, lines[0][1])
    if idx != len(lines):
        raise YamlError(lines[idx][0], "bad indentation")
    return value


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


def _integer(text, where, column):
    try:
        return int(text)
    except ValueError:
        raise InputError(where, f"column {column}: expected an integer, found {text!r}")


STEP_COLUMNS = ("robot", "step", "t", "px", "py", "pz", "vx", "vy", "vz", "ux", "uy", "uz",
                "mode", "kappa", "leader")


def load_steps(path):
    import numpy as np
    text = _read_text(path)
    rows = list(csv.reader(text.splitlines()))
    if not rows or not any(rows[0]):
        raise InputError(path, "empty file, expected the header " + ",".join(STEP_COLUMNS))
    header = [h.strip() for h in rows[0]]
    missing = [c for c in STEP_COLUMNS if c not in header]
    if missing:
        raise InputError(path, f"line 1: header lacks column(s) {', '.join(missing)}")
    col = {c: header.index(c) for c in STEP_COLUMNS}
    per_robot = {}
    for lineno, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        where = f"{path}:{lineno}"
        if len(row) != len(header):
            raise InputError(where, f"{len(row)} fields, expected {len(header)}")
        robot = _integer(row[col["robot"]], where, "robot")
        step = _integer(row[col["step"]], where, "step")
        mode = row[col["mode"]].strip()
        if mode not in MODES:
            raise InputError(where, f"column mode: expected one of {', '.join(MODES)}, found {mode!r}")
        values = [_number(row[col[c]], where, c) for c in
                  ("t", "px", "py", "pz", "vx", "vy", "vz", "ux", "uy", "uz", "kappa")]
        leader = _integer(row[col["leader"]], where, "leader")
        entries = per_robot.setdefault(robot, [])
        if step != len(entries):
            expected = len(entries)
            raise InputError(where, f"robot {robot}: step {step}, expected step {expected} "
                             "(rows of a robot must run 0, 1, 2, ...)")
        entries.append((values, MODES.index(mode), leader))
    if not per_robot:
        raise InputError(path, "no data rows after the header")
    ids = sorted(per_robot)
    counts = {len(per_robot[r]) for r in ids}
    if len(counts) != 1:
        detail = ", ".join(f"robot {r}: {len(per_robot[r])}" for r in ids)
        raise InputError(path, f"robots have different numbers of steps ({detail})")
    n_rows = counts.pop()
    data = np.array([[e[0] for e in per_robot[r]] for r in ids], dtype=float)  # (n, K+1, 11)
    run = {
        "ids": ids,
        "t": data[0, :, 0],
        "p": data[:, :, 1:4],
        "v": data[:, :, 4:7],
        "u": data[:, :, 7:10],
        "kappa": data[:, :, 10],
        "mode": np.array([[e[1] for e in per_robot[r]] for r in ids], dtype=int),
        "leader": np.array([[e[2] for e in per_robot[r]] for r in ids], dtype=int),
        "steps": n_rows - 1,
    }
    if n_rows > 1 and np.any(np.diff(run["t"]) <= 0):
        raise InputError(path, "column t does not increase with the step")
    return run


def load_summary(path):
    text = _read_text(path)
    try:
        s = json.loads(text)
    except json.JSONDecodeError as e:
        raise InputError(path, f"line {e.lineno}: not valid JSON ({e.msg})")
    if not isinstance(s, dict):
        raise InputError(path, "expected a JSON object")
    collisions = s.get("collisions", [])
    if not isinstance(collisions, list):
        raise InputError(path, "collisions: expected a list")
    for i, c in enumerate(collisions):
        if not isinstance(c, dict) or not isinstance(c.get("step"), int) or \
                not isinstance(c.get("robots"), list):
            raise InputError(path, f"collisions[{i}]: expected {{step, robots, ...}}")
    return s


def _want_number(value, where, key, positive=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise InputError(where, f"{key}: expected a number, found {value!r}")
    if positive and not value > 0:
        raise InputError(where, f"{key}: expected a number > 0, found {value!r}")
    return float(value)


def _want_point(value, where, key, dims=(2, 3)):
    if not isinstance(value, list) or len(value) not in dims:
        raise InputError(where, f"{key}: expected a point [x, y{', z' if 3 in dims else ''}], found {value!r}")
    return [_want_number(v, where, f"{key}[{i}]") for i, v in enumerate(value)]


def load_scenario(path):
    """The keys the plots need: radius, arena, obstacles (xy footprints), goal x."""
    text = _read_text(path)
    try:
        doc = parse_yaml(text)
    except YamlError as e:
        raise InputError(f"{path}:{e.line}", e.what)
    if not isinstance(doc, dict):
        raise InputError(path, "expected a YAML mapping at the top")

    def section(name):
        v = doc.get(name)
        if v is None:
            return {}
        if not isinstance(v, dict):
            raise InputError(path, f"{name}: expected a mapping")
        return v

    robots, mp, goal = section("robots"), section("map"), section("goal")
    out = {"name": doc.get("name") if isinstance(doc.get("name"), str) else None}
    if "radius_m" not in robots:
        raise InputError(path, "robots.radius_m: missing")
    out["radius"] = _want_number(robots["radius_m"], path, "robots.radius_m", positive=True)
    arena = mp.get("arena", {"x": [-20, 25], "y": [0, 6.5]})
    if not isinstance(arena, dict):
        raise InputError(path, "map.arena: expected {x: [xmin, xmax], y: [ymin, ymax]}")
    for axis, default in (("x", [-20, 25]), ("y", [0, 6.5])):
        iv = arena.get(axis, default)
        if not isinstance(iv, list) or len(iv) != 2:
            raise InputError(path, f"map.arena.{axis}: expected [min, max], found {iv!r}")
        lo, hi = (_want_number(v, path, f"map.arena.{axis}") for v in iv)
        if not lo < hi:
            raise InputError(path, f"map.arena.{axis}: expected min < max, found {iv!r}")
        out["arena_" + axis] = (lo, hi)
    out["arena_walls"] = arena.get("walls", False) is True
    obstacles = mp.get("obstacles") or []
    if not isinstance(obstacles, list):
        raise InputError(path, "map.obstacles: expected a list")
    out["obstacles"] = []
    for i, o in enumerate(obstacles):
        key = f"map.obstacles[{i}]"
        if not isinstance(o, dict):
            raise InputError(path, f"{key}: expected a mapping")
        ob = {"name": str(o.get("name", f"obstacle-{i}"))}
        if "polygon" in o:
            poly = o["polygon"]
            if not isinstance(poly, list) or len(poly) < 3:
                raise InputError(path, f"{key}.polygon: expected at least 3 points [[x, y], ...]")
            ob["kind"] = "polygon"
            ob["polygon"] = [_want_point(p, path, f"{key}.polygon[{j}]", (2,)) for j, p in enumerate(poly)]
            z = o.get("z", [-1.0, 3.0])
            if not isinstance(z, list) or len(z) != 2:
                raise InputError(path, f"{key}.z: expected [zmin, zmax]")
            ob["z"] = [_want_number(v, path, f"{key}.z") for v in z]
        elif "box" in o:
            b = o["box"]
            if not isinstance(b, dict):
                raise InputError(path, f"{key}.box: expected {{center, size}}")
            ob["kind"] = "box"
            c = _want_point(b.get("center"), path, f"{key}.box.center")
            ob["center"] = c + [0.0] * (3 - len(c))
            ob["size"] = _want_point(b.get("size"), path, f"{key}.box.size", (3,))
        elif "cylinder" in o:
            c = o["cylinder"]
            if not isinstance(c, dict):
                raise InputError(path, f"{key}.cylinder: expected {{center, radius_m, height_m}}")
            ob["kind"] = "cylinder"
            cc = _want_point(c.get("center"), path, f"{key}.cylinder.center")
            ob["center"] = cc + [0.0] * (3 - len(cc))
            ob["radius"] = _want_number(c.get("radius_m"), path, f"{key}.cylinder.radius_m", True)
            ob["height"] = _want_number(c.get("height_m"), path, f"{key}.cylinder.height_m", True)
        elif "sphere" in o:
            c = o["sphere"]
            if not isinstance(c, dict):
                raise InputError(path, f"{key}.sphere: expected {{center, radius_m}}")
            ob["kind"] = "sphere"
            cc = _want_point(c.get("center"), path, f"{key}.sphere.center")
            ob["center"] = cc + [0.0] * (3 - len(cc))
            ob["radius"] = _want_number(c.get("radius_m"), path, f"{key}.sphere.radius_m", True)
        else:
            raise InputError(path, f"{key}: expected one of polygon, box, cylinder, sphere")
        out["obstacles"].append(ob)
    out["goal_x"] = _want_number(goal["x"], path, "goal.x") if "x" in goal else None
    return out


TABLE_COLUMNS = ("scenario", "controller", "preset", "trials", "successes", "collisions", "timeouts",
                 "success_rate", "ci_low", "ci_high", "order_mean", "order_sd", "travel_time_mean",
                 "travel_time_sd", "energy_mean", "energy_sd", "mean_speed_paper_mean",
                 "mean_speed_paper_sd", "min_robot_distance_mean", "min_clearance_mean")
TABLE_FRACTIONS = ("success_rate", "ci_low", "ci_high")
TABLE_METRICS = ("order_mean", "order_sd", "travel_time_mean", "travel_time_sd", "energy_mean",
                 "energy_sd", "mean_speed_paper_mean", "mean_speed_paper_sd",
                 "min_robot_distance_mean", "min_clearance_mean")


def load_table(path):
    text = _read_text(path)
    rows = list(csv.reader(text.splitlines()))
    if not rows or not any(rows[0]):
        raise InputError(path, "empty file, expected a header with " + ",".join(TABLE_COLUMNS[:4]) + ",...")
    header = [h.strip() for h in rows[0]]
    missing = [c for c in TABLE_COLUMNS if c not in header]
    if missing:
        raise InputError(path, f"line 1: header lacks column(s) {', '.join(missing)}")
    col = {c: header.index(c) for c in header}
    groups = []
    for lineno, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        where = f"{path}:{lineno}"
        if len(row) != len(header):
            raise InputError(where, f"{len(row)} fields, expected {len(header)}")
        g = {c: row[col[c]].strip() for c in ("scenario", "controller", "preset")}
        g["line"] = lineno
        for c in ("trials", "successes", "collisions", "timeouts"):
            g[c] = _integer(row[col[c]], where, c)
            if g[c] < 0:
                raise InputError(where, f"column {c}: expected >= 0, found {g[c]}")
        if g["successes"] > g["trials"]:
            raise InputError(where, f"successes {g['successes']} > trials {g['trials']}")
        for c in TABLE_FRACTIONS + TABLE_METRICS:
            cell = row[col[c]].strip()
            if cell == "" or cell.lower() in ("nan", "-nan", "na", "n/a"):
                g[c] = math.nan
            else:
                g[c] = _number(cell, where, c)
        key = (g["scenario"], g["controller"], g["preset"])
        if any((h["scenario"], h["controller"], h["preset"]) == key for h in groups):
            raise InputError(where, f"scenario {key[0]}, controller {key[1]}, preset {key[2]}: "
                             "a second row for the same group")
        groups.append(g)
    if not groups:
        raise InputError(path, "no data rows after the header")
    # success_rate and its 95 % interval are fractions in [0, 1].
    for g in groups:
        where = f"{path}:{g['line']}"
        for c in TABLE_FRACTIONS:
            if math.isfinite(g[c]) and not 0.0 <= g[c] <= 1.0:
                raise InputError(where, f"column {c}: expected a fraction in [0, 1], found {g[c]:g}")
        if math.isfinite(g["ci_low"]) and math.isfinite(g["ci_high"]) and g["ci_low"] > g["ci_high"] + 1e-9:
            raise InputError(where, f"ci_low {g['ci_low']:g} > ci_high {g['ci_high']:g}")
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


# ---------------------------------------------------------------------------------------------
# Derived quantities

def planar_order(v):
    """(polarization, pairwise) per step from velocities (n, K, 3); robots at rest count 0."""
    import numpy as np
    planar = v[:, :, :2]
    norm = np.linalg.norm(planar, axis=2, keepdims=True)
    unit = np.divide(planar, norm, out=np.zeros_like(planar), where=norm > 0)
    n = v.shape[0]
    s = unit.sum(axis=0)                      # (K, 2)
    s2 = (s * s).sum(axis=1)
    pol = np.sqrt(s2) / n
    if n < 2:
        pair = np.ones(v.shape[1])
    else:
        self_dots = (unit * unit).sum(axis=2).sum(axis=0)
        pair = (s2 - self_dots) / (n * (n - 1))
    return pol, pair


def min_robot_distance(p):
    import numpy as np
    n = p.shape[0]
    if n < 2:
        return np.full(p.shape[1], np.inf)
    best = np.full(p.shape[1], np.inf)
    for i in range(n):
        for j in range(i + 1, n):
            best = np.minimum(best, np.linalg.norm(p[i] - p[j], axis=1))
    return best


def _polygon_distance(xy, z, poly, zr):
    """Distance of points (m, 2) at heights z (m,) to a convex prism (polygon, [zmin, zmax])."""
    import numpy as np
    pts = np.asarray(poly, dtype=float)
    a = pts
    b = np.roll(pts, -1, axis=0)
    # Inside test (either orientation): all edge cross products of one sign.
    cross = ((b[:, 0] - a[:, 0])[None, :] * (xy[:, 1:2] - a[:, 1][None, :]) -
             (b[:, 1] - a[:, 1])[None, :] * (xy[:, 0:1] - a[:, 0][None, :]))
    inside = np.all(cross >= 0, axis=1) | np.all(cross <= 0, axis=1)
    d2 = np.full(len(xy), np.inf)
    for k in range(len(pts)):
        e = b[k] - a[k]
        ee = float(e @ e)
        w = xy - a[k]
        t = np.clip((w @ e) / ee, 0.0, 1.0) if ee > 0 else np.zeros(len(xy))
        foot = a[k] + t[:, None] * e[None, :]
        d2 = np.minimum(d2, ((xy - foot) ** 2).sum(axis=1))
    horizontal = np.where(inside, 0.0, np.sqrt(d2))
    vertical = np.maximum(0.0, np.maximum(zr[0] - z, z - zr[1]))
    return np.hypot(horizontal, vertical)


def obstacle_clearance(p, obstacles):
    """Min distance over obstacles of every robot centre (n, K, 3) -> per step (K,)."""
    import numpy as np
    n, k, _ = p.shape
    pts = p.reshape(-1, 3)
    best = np.full(len(pts), np.inf)
    for o in obstacles:
        if o["kind"] == "polygon":
            d = _polygon_distance(pts[:, :2], pts[:, 2], o["polygon"], o["z"])
        elif o["kind"] == "box":
            half = np.asarray(o["size"]) / 2.0
            q = np.abs(pts - np.asarray(o["center"])) - half
            d = np.linalg.norm(np.maximum(q, 0.0), axis=1)
        elif o["kind"] == "cylinder":
            c = np.asarray(o["center"])
            radial = np.maximum(0.0, np.hypot(pts[:, 0] - c[0], pts[:, 1] - c[1]) - o["radius"])
            axial = np.maximum(0.0, np.abs(pts[:, 2] - c[2]) - o["height"] / 2.0)
            d = np.hypot(radial, axial)
        else:  # sphere
            d = np.maximum(0.0, np.linalg.norm(pts - np.asarray(o["center"]), axis=1) - o["radius"])
        best = np.minimum(best, d)
    return best.reshape(n, k).min(axis=0)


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


def _collision_points(run):
    """[(x, y, label)] where the summary's collisions happened."""
    s = run["summary"]
    index = {rid: i for i, rid in enumerate(run["ids"])}
    points = []
    for c in s.get("collisions", []):
        step = min(max(int(c["step"]), 0), run["steps"])
        for rid in c["robots"]:
            if rid in index:
                x, y = run["p"][index[rid], step, :2]
                points.append((x, y, c))
    return points


def plot_paths(run, plt, path):
    import numpy as np
    from matplotlib.collections import LineCollection
    from matplotlib.colors import Normalize
    from matplotlib.patches import Circle, Polygon, Rectangle

    scen = run["scenario"]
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
        style = dict(facecolor="0.6", edgecolor="0.35", linewidth=0.8, zorder=1)
        if o["kind"] == "polygon":
            patch = Polygon(o["polygon"], closed=True, **style)
        elif o["kind"] == "box":
            (cx, cy, _), (sx, sy, _) = o["center"], o["size"]
            patch = Rectangle((cx - sx / 2, cy - sy / 2), sx, sy, **style)
        else:
            patch = Circle(o["center"][:2], o["radius"], **style)
        ax.add_patch(patch)
    if scen["obstacles"]:
        ax.fill([], [], facecolor="0.6", edgecolor="0.35", label="obstacles")
    # Walls (map.arena.walls) are drawn solid and thick; a drawn-only arena dashed.
    arena_style = dict(linestyle="-", linewidth=2.5) if scen["arena_walls"] else dict(linestyle="--", linewidth=1.0)
    ax.add_patch(Rectangle((ax0, ay0), ax1 - ax0, ay1 - ay0, fill=False, edgecolor="black", zorder=1,
                           **arena_style))
    ax.plot([], [], color="black", label="arena walls" if scen["arena_walls"] else "arena", **arena_style)
    if scen["goal_x"] is not None:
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
    for h in hits:
        c = h[2]
        axs.axvline(t[min(max(int(c["step"]), 0), run["steps"])], color="red", linewidth=1.0, linestyle=":")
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


def plot_order(run, plt, path, low):
    import numpy as np
    t = run["t"]
    pol, pair = planar_order(run["v"])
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
    ax.plot(t, pol, color="tab:blue", linewidth=1.4,
            label=f"polarization |(1/n) Σ v_i/|v_i|| (mean {pol.mean():.4f})")
    ax.plot(t, pair, color="tab:purple", linewidth=1.1, linestyle="--",
            label=f"pairwise cosine (mean {pair.mean():.4f})")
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


def plot_modes(run, plt, path):
    import numpy as np
    t, mode, kappa = run["t"], run["mode"], run["kappa"]
    n = mode.shape[0]
    # Row k carries the decision that produced state k; row 0 (the start) has none, so the
    # decision of row k is drawn over (t[k-1], t[k]] for k = 1..K.
    if len(t) > 1:
        mode, kappa = mode[:, 1:], kappa[:, 1:]
        mode = np.concatenate([mode[:, :1], mode], axis=1)
        kappa = np.concatenate([kappa[:, :1], kappa], axis=1)
        counted = slice(1, None)
    else:
        counted = slice(0, None)
    counts = np.stack([(mode == k).sum(axis=0) for k in range(len(MODES))])  # (3, K+1)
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
    in_formation = mode == MODES.index("formation")
    k_sum = np.where(in_formation, kappa, 0.0).sum(axis=0)
    k_cnt = in_formation.sum(axis=0)
    k_mean = np.where(k_cnt > 0, k_sum / np.maximum(k_cnt, 1), np.nan)
    finite = k_mean[counted][np.isfinite(k_mean[counted])]
    label = "mean kappa over robots in formation"
    label += f" (overall {finite.mean():.3f}, min {finite.min():.3f})" if finite.size else ": no robot in formation"
    ax2.plot(t, k_mean, color="black", linewidth=1.5, label=label, drawstyle="steps-pre")
    ax2.set_ylim(0, 1.2 * max(1.0, float(finite.max()) if finite.size else 1.0))
    ax2.set_ylabel("kappa (formation scale, 1 = task shape)")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncols=2, fontsize=9,
              frameon=False)
    return fig


def plot_distances(run, plt, path):
    import numpy as np
    t, p = run["t"], run["p"]
    r = run["scenario"]["radius"]
    d_robot = min_robot_distance(p)
    obstacles = run["scenario"]["obstacles"]
    d_obst = obstacle_clearance(p, obstacles) if obstacles else np.full(len(t), np.inf)
    run["computed_min_robot"] = float(d_robot.min())
    run["computed_min_clearance"] = float(d_obst.min())
    steps_of = [min(max(int(c["step"]), 0), run["steps"]) for c in run["summary"].get("collisions", [])]
    kinds = [c.get("kind", "") for c in run["summary"].get("collisions", [])]

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(12, 6.8), sharex=True, layout="constrained")
    for ax, d, limit, lname, what, kind in (
            (a1, d_robot, 2 * r, "2r", "min robot-robot distance (centres)", "robot_robot"),
            (a2, d_obst, r, "r", "min obstacle clearance (centre to surface)", "robot_obstacle")):
        finite = d[np.isfinite(d)]
        if finite.size:
            ax.plot(t, np.where(np.isfinite(d), d, np.nan), color="tab:blue", linewidth=1.3,
                    label=f"{what}, min {finite.min():.3f} m")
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
        marked = [s for s, k in zip(steps_of, kinds) if k == kind]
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


# ---------------------------------------------------------------------------------------------
# Experiment figure

def plot_comparison(groups, plt, path, title):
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

def load_run(d):
    run = {"dir": d}
    run.update(load_steps(os.path.join(d, "steps.csv")))
    run["summary"] = load_summary(os.path.join(d, "summary.json"))
    run["scenario"] = load_scenario(os.path.join(d, "scenario.yaml"))
    return run


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog=PROG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Plot recorded swarm runs and experiment tables (figures like the paper's).",
        epilog=(
            "inputs, decided by content:\n"
            "  run directory (steps.csv, summary.json, scenario.yaml; from --record DIR)\n"
            "      -> paths, order, modes, distances\n"
            "  experiment directory (table.csv)\n"
            "      -> comparison\n"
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


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        # Read and check every input before drawing anything.
        jobs = []
        for path in args.paths:
            for kind, d in find_input(path):
                data = load_run(d) if kind == "run" else load_table(os.path.join(d, "table.csv"))
                jobs.append((kind, d, data))
        out_dirs = []
        seen = {}
        distinct_inputs = list(dict.fromkeys(os.path.abspath(d) for _, d, _ in jobs))
        for kind, d, _ in jobs:
            if args.out is None:
                out_dirs.append(d)
            elif len(distinct_inputs) == 1:
                out_dirs.append(args.out)
            else:
                name = os.path.basename(os.path.abspath(d)) or "input"
                key = os.path.abspath(d)
                if key not in seen:
                    used = set(seen.values())
                    candidate, k = name, 2
                    while candidate in used:
                        candidate, k = f"{name}-{k}", k + 1
                    seen[key] = candidate
                out_dirs.append(os.path.join(args.out, seen[key]))
        for od in dict.fromkeys(out_dirs):
            try:
                os.makedirs(od, exist_ok=True)
            except OSError as e:
                raise InputError(od, f"cannot create the output directory: {e.strerror or e}")
            if not os.access(od, os.W_OK):
                raise InputError(od, "output directory is not writable")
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
                ("paths", lambda f: plot_paths(data, plt, f)),
                ("order", lambda f: plot_order(data, plt, f, args.low_order)),
                ("modes", lambda f: plot_modes(data, plt, f)),
                ("distances", lambda f: plot_distances(data, plt, f)),
            ]
        else:
            title = os.path.basename(os.path.abspath(d))
            figures = [("comparison", lambda f: plot_comparison(data, plt, f, title))]
        for name, make in figures:
            if name not in args.only:
                continue
            target = os.path.join(od, f"{name}.{args.format}")
            fig = make(target)
            meta = {"Date": None} if args.format == "svg" else {"Software": "erc-plot (matplotlib)"}
            try:
                fig.savefig(target, format=args.format, dpi=args.dpi, metadata=meta)
            except OSError as e:
                print(f"{PROG}: {target}: cannot write: {e.strerror or e}", file=sys.stderr)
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
