#!/usr/bin/python3
"""Independent peer for the design library: scipy computes, for random controllable
single-input systems of orders 2 to 5,
  * the state-feedback gain placing given poles (scipy.signal.place_poles),
  * the switching law of a sliding-mode controller (1.30-1.38) through the equivalent
    placement A* = A - b g^T with g = A^T k / (k^T b) and a pole at the origin,
  * the exact zero-order-hold discretization (scipy.signal.cont2discrete, method zoh),
and writes them to the JSON file named on the command line. tests/peer/peer_test.cpp compares
slimo's results with these to 1e-8 relative."""
import json
import sys

import numpy as np
from scipy.signal import cont2discrete, place_poles


def random_poles(rng, n, allow_origin=False):
    poles = []
    while len(poles) + 2 <= n:
        re, im = rng.uniform(-3.0, -0.5), rng.uniform(0.3, 2.0)
        poles += [complex(re, im), complex(re, -im)]
    if len(poles) < n:
        poles.append(complex(rng.uniform(-3.0, -0.5), 0.0))
    return poles


def as_pairs(poles):
    return [[p.real, p.imag] for p in poles]


def main(path):
    rng = np.random.default_rng(862)
    cases = []
    for n in range(2, 6):
        for _ in range(4):
            A = rng.uniform(-1.0, 1.0, (n, n))
            b = rng.uniform(-1.0, 1.0, (n, 1))
            poles = random_poles(rng, n)
            K = place_poles(A, b, np.array(poles)).gain_matrix.ravel()
            T = float(rng.uniform(0.05, 0.5))
            F, H, _, _, _ = cont2discrete((A, b, np.eye(n), np.zeros((n, 1))), T, method="zoh")
            # Sliding mode: only x_1 is driven (b = b_1 e_1), poles {0} + n-1 chosen ones.
            b1 = np.zeros((n, 1))
            b1[0, 0] = float(rng.uniform(0.5, 2.0))
            sliding = random_poles(rng, n - 1)
            g = place_poles(A, b1, np.array([0.0] + sliding)).gain_matrix.ravel()
            k = np.linalg.solve(A.T, g)  # g = A^T k / (k^T b): k up to a factor
            k = k / k[0]
            cases.append({
                "A": A.tolist(), "b": b.ravel().tolist(), "poles": as_pairs(poles),
                "K": K.tolist(), "T": T, "F": F.tolist(), "H": H.ravel().tolist(),
                "b_sliding": b1.ravel().tolist(), "sliding_poles": as_pairs(sliding),
                "k_sliding": k.tolist(),
            })
    with open(path, "w", encoding="utf-8") as f:
        json.dump({"generator": "scipy " + __import__("scipy").__version__, "cases": cases}, f)
    print(f"peer_reference_scipy: wrote {len(cases)} cases to {path}")


if __name__ == "__main__":
    main(sys.argv[1])
