"""The coupling analysis of the truck's study designs in NumPy and SciPy, timed: the
independent reference that `covib study` is measured against (docs/ARCHITECTURE.md,
"Against SciPy").

    cargo run --release -p covib-benches --example scipy_export -- 1000 designs.json
    python3 benches/scipy/scipy_loop.py designs.json

For each design (written by `scipy_export`): gamma_i = ||A_i||_F / ||D||_F (eq 26), and
lambda_i = ||H(D)||_2 / ||H(D - A_i)||_2 (eq 28), H(D) solving D^T H + H D + I = 0 (eq 29).
Each D is balanced first (scipy.linalg.matrix_balance, powers of two, no permutation), as
covib does: SI state matrices are badly scaled. D - A_i falls apart into subsystem i and
the rest, so it is solved as those two blocks, ||H||_2 being the larger of their norms:
five solves per truck design (18, 12, 6, 12 and 6 states), as in covib's fast path.

Prints the time per design (best of three passes over all designs) and the largest
relative difference from covib's own gamma and lambda, which the export carries.
"""

import json
import sys
import time

import numpy as np
import scipy.linalg as sl


def h_norm(d):
    """||H(D)||_2 for D^T H + H D + I = 0, on the balanced D' = S^-1 D S."""
    db, (s, _) = sl.matrix_balance(d, permute=False, separate=True)
    # D'^T H' + H' D' + S^2 = 0 with H' = S H S
    hb = sl.solve_continuous_lyapunov(db.T, -np.diag(s * s))
    h = hb / np.outer(s, s)
    h = 0.5 * (h + h.T)
    return np.linalg.eigvalsh(h)[-1]


def analyze(design):
    n = design["n"]
    d = np.array(design["d"]).reshape((n, n), order="F")
    dn = np.linalg.norm(d, "fro")
    hd = h_norm(d)
    gamma, lam = [], []
    for a_flat, sub in zip(design["a"], design["subsystem_states"]):
        a = np.array(a_flat).reshape((n, n), order="F")
        gamma.append(np.linalg.norm(a, "fro") / dn)
        di = d - a
        rest = [k for k in range(n) if k not in set(sub)]
        hi = max(h_norm(di[np.ix_(sub, sub)]), h_norm(di[np.ix_(rest, rest)]))
        lam.append(hd / hi)
    return gamma, lam


def main():
    with open(sys.argv[1]) as f:
        designs = json.load(f)
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        results = [analyze(x) for x in designs]
        best = min(best, (time.perf_counter() - t0) / len(designs))
    worst = 0.0
    for x, (g, lam) in zip(designs, results):
        for got, want in zip(g + lam, x["gamma"] + x["lambda"]):
            worst = max(worst, abs(got / want - 1.0))
    print(f"{len(designs)} designs, {best * 1e3:.3f} ms per design (best of 3 passes)")
    print(f"largest relative difference from covib's gamma and lambda: {worst:.2e}")


if __name__ == "__main__":
    main()
