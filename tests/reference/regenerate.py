#!/usr/bin/python3
"""Regenerates tests/reference/design_scipy.json independently of the C++ code.

It rebuilds the linear model of eq. (9) from the Section V parameters, discretizes it with
SciPy's cont2discrete (ZOH), and solves the Riccati equations with SciPy's
solve_continuous_are / solve_discrete_are. It also reports how each printed number of the paper
(paper_printed.json) compares, which is where the one irreproducible gain shows up.

Usage: /usr/bin/python3 tests/reference/regenerate.py [--check]
  --check  do not write; exit 1 if the stored JSON differs from a fresh computation.
"""
import json
import os
import sys

import numpy as np
from scipy.linalg import solve_continuous_are, solve_discrete_are
from scipy.signal import cont2discrete

HERE = os.path.dirname(os.path.abspath(__file__))

P = dict(m_p=0.117, m_r=0.119, J_p=6.2533e-4, J_r=9.4559e-4, l_p=0.14298, l_cp=0.0987,
         g=9.81, K_m=0.0601, K_e=0.1836, R_m=2.44, V_supply=12.0)
Q = np.diag([4.5837, 3.2058, 0.0071])
R = np.array([[30.0]])
QD = np.diag([0.0057, 0.0040, 0.0001])
RD = np.array([[0.28]])
TS = 0.02


def model(p):
    """Linearization from the Lagrangian with theta relative to the pendulum (model-notes.md)."""
    M = p["m_p"] * p["l_cp"] ** 2 + p["m_r"] * p["l_p"] ** 2 + p["J_p"]
    mgl = (p["m_p"] * p["l_cp"] + p["m_r"] * p["l_p"]) * p["g"]
    kb = p["K_m"] * p["K_e"] / p["R_m"]
    ku = p["K_m"] * p["V_supply"] / p["R_m"]
    # alpha_ddot = (mgl*alpha - tau)/M ; theta_ddot = tau/J_r - alpha_ddot ; tau = ku*u - kb*thd
    A = np.array([[0.0, 1.0, 0.0],
                  [mgl / M, 0.0, kb / M],
                  [-mgl / M, 0.0, -kb / p["J_r"] - kb / M]])
    B = np.array([[0.0], [-ku / M], [ku / p["J_r"] + ku / M]])
    return A, B


def compute():
    A, B = model(P)
    Pc = solve_continuous_are(A, B, Q, R)
    K = np.linalg.solve(R, B.T @ Pc)
    G, H, _, _, _ = cont2discrete((A, B, np.eye(3), np.zeros((3, 1))), TS, method="zoh")
    Pd = solve_discrete_are(G, H, QD, RD)
    Kd = np.linalg.solve(RD + H.T @ Pd @ H, H.T @ Pd @ G)
    return dict(A=A, B=B, K=K, G=G, H=H, Kd=Kd, Ts=TS)


def as_json(d):
    return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in d.items()}


def compare_with_printed(d):
    with open(os.path.join(HERE, "paper_printed.json")) as f:
        printed = json.load(f)
    for key in ("A", "B", "K", "G", "H", "Kd"):
        ours = np.asarray(d[key], dtype=float)
        theirs = np.asarray(printed[key], dtype=float)
        diff = np.abs(ours - theirs)
        rel = np.where(theirs != 0, diff / np.maximum(np.abs(theirs), 1e-300), diff)
        print(f"{key:3s} max abs diff {diff.max():.3e}  max rel diff {rel.max():.3e}")


def main():
    d = as_json(compute())
    d["_generator"] = "tests/reference/regenerate.py (numpy/scipy)"
    path = os.path.join(HERE, "design_scipy.json")
    compare_with_printed(d)
    if "--check" in sys.argv:
        with open(path) as f:
            stored = json.load(f)
        for key in ("A", "B", "K", "G", "H", "Kd"):
            if not np.allclose(np.asarray(stored[key]), np.asarray(d[key]), rtol=1e-9, atol=1e-12):
                print(f"stored {key} differs from a fresh computation", file=sys.stderr)
                return 1
        print("design_scipy.json is up to date")
        return 0
    with open(path, "w") as f:
        json.dump(d, f, indent=2)
        f.write("\n")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
