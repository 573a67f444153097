#!/usr/bin/python3
"""Checks a recording with pandas (Debian's python3-pandas): header, columns, and that only the
final line may be cut. Usage: check_recording.py FILE [MIN_DURATION_S]
Prints "rows=N duration=D" and exits 0 when the file is fine, 1 otherwise."""
import sys

import pandas as pd

HEADER = ("t_s,alpha_rad,alpha_dot_rad_s,theta_rad,theta_dot_rad_s,alpha_ref_rad,u_duty,"
          "u_nom_duty,voltage_V,barrier,mode,cbf_active,qp_iterations,qp_status,faults,"
          "alpha_measured_rad,alpha_dot_measured_rad_s")


def main():
    path = sys.argv[1]
    min_duration = float(sys.argv[2]) if len(sys.argv) > 2 else 0.0
    raw = open(path, "rb").read().decode("ascii")
    lines = raw.split("\n")
    complete = lines[:-1]  # the text after the last newline is the (possibly cut) final line
    headers = [l for l in complete if l == HEADER]
    if len(headers) != 1:
        print("header row found %d times" % len(headers))
        return 1
    past_header = False
    for i, line in enumerate(complete, 1):
        if line == HEADER:
            past_header = True
            continue
        if not line.startswith("#") and past_header and line.count(",") != HEADER.count(","):
            print("line %d: %d columns" % (i, line.count(",") + 1))
            return 1
    df = pd.read_csv(path, comment="#")
    if list(df.columns) != HEADER.split(","):
        print("columns differ: %s" % list(df.columns))
        return 1
    body = df.iloc[:-1] if lines[-1] != "" else df
    # gap rows (all but t_s empty) are allowed; other rows must be complete
    data = body[body["alpha_rad"].notna()]
    if data.isna().any().any():
        print("NaN inside complete rows")
        return 1
    full = df[df["alpha_rad"].notna()]
    duration = float(full["t_s"].iloc[-1] - full["t_s"].iloc[0]) if len(full) > 1 else 0.0
    print("rows=%d duration=%.3f cut_tail=%d" % (len(df), duration, 1 if lines[-1] != "" else 0))
    if duration < min_duration:
        print("duration %.3f s < expected %.3f s" % (duration, min_duration))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
