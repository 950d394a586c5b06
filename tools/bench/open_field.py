#!/usr/bin/env python3
"""Writes the open-field scale scenario of N robots (deploy/scenarios/open-N.yaml).

A rank of N robots 1.5 m apart at x = -18 crosses 20 m of open field past one pole, holding the
same rank (explicit offsets), with the safe preset's controller. Nothing in it is narrow: it
measures what the runtime costs per robot, not what ERC does in a passage.

Usage: tools/bench/open_field.py N > deploy/scenarios/open-N.yaml
"""
import argparse

SPACING_M = 1.5


def scenario(n: int) -> str:
    height = SPACING_M * n
    lines = [
        f"# Open field, {n} robots: a rank {SPACING_M} m apart crossing 20 m past one pole, with the safe",
        f"# preset's controller; a scale benchmark (tools/bench/scale_bench.sh). Written by",
        f"# tools/bench/open_field.py {n}.",
        f"name: open-{n}",
        "seed: 1",
        "robots:",
        "  radius_m: 0.3",
        f"  count: {n}                          # a column at x = -18, spread evenly over the arena's y",
        "task:",
        "  shape: offsets                     # the same rank, centred",
        "  offsets:",
    ]
    lines += [f"    - [0.0, {(i - (n - 1) / 2) * SPACING_M:.2f}, 0.0]" for i in range(n)]
    lines += [
        "controller:",
        "  name: erc",
        "  v_ref_mps: 1.3",
        "  speed_cap: true",
        "  peer_velocity_approach_only: true",
        "  brake_aware_alert: true",
        "  remember_peers: true",
        "  extrapolate_peers: true",
        "  avoid_sensed_robots: true",
        "sensing: {range_m: 3.0, detect_robots: true}",
        "map:",
        f"  arena: {{x: [-20, 5], y: [0, {height:g}]}}",
        "  obstacles:",
        f"    - {{name: pole, cylinder: {{center: [-8, {height / 2 + 0.4:g}, 0], radius_m: 0.2, height_m: 3}}}}",
        "goal: {x: 2.0}",
        "time: {step_s: 0.05, limit_s: 40.0}",
        "run: {clock: lockstep, update: simultaneous, stale_command: brake}",
    ]
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("n", type=int, help="number of robots (1 to 111 fit one host)")
    args = parser.parse_args()
    if args.n < 1:
        parser.error("n must be at least 1")
    print(scenario(args.n), end="")


if __name__ == "__main__":
    main()
