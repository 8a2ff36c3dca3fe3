#!/usr/bin/env python3
"""Independent check of libclog's VTK output (run by test_vtk.cpp).

Decodes the .pvd collection and its .vtp frames with scripts/clog_vtk.py (Python's xml, base64
and struct: no code shared with the C++ writer) and compares with the values test_vtk.cpp stored.
Exit status 0 on success; an AssertionError otherwise.
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
from clog_vtk import read_series  # noqa: E402


def close(a, b, tol=1e-12):
    return abs(a - b) <= tol * max(1e-300, abs(b)) or a == b


def main(pvd):
    series = read_series(pvd)
    assert [t for t, _ in series] == [0.0, 2.5e-4], "pvd times"
    for t, f in series:
        n = f["number_of_points"]
        assert n == 7 and len(f["radius"]) == 7, n
        assert f["time"] == t
        for i in range(n):
            assert close(f["radius"][i], (1.0 + 0.1 * i) * 1e-6), f["radius"][i]
            assert close(f["position"][i][0], i * 1e-6) and close(f["position"][i][1], 2e-6)
            assert close(f["position"][i][2], -3e-6)
            assert close(f["velocity"][i][2], -0.01 * i)
            assert close(f["charge"][i], -1e-15 * i)
            assert close(f["angular_velocity"][i][2], 100.0 * i)
            assert f["id"][i] == i
        assert f["flags"][2] == 3 and f["flags"][0] == 0
        assert f["connectivity"] == list(range(n)) and f["offsets"] == list(range(1, n + 1))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
