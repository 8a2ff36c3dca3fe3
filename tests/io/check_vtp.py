#!/usr/bin/env python3
"""Independent reader for libclog's VTK output (used by test_vtk.cpp).

Parses the .pvd collection and each .vtp frame with xml.etree, decodes VTK's inline binary
arrays (base64 of a UInt64 byte count followed by little-endian values) and checks them against
the values test_vtk.cpp stored. Exit status 0 on success.
"""
import base64
import struct
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

FORMATS = {"Float64": "d", "UInt64": "Q", "Int64": "q", "UInt8": "B"}


def decode(array):
    raw = base64.b64decode(array.text.strip())
    (nbytes,) = struct.unpack("<Q", raw[:8])
    fmt = FORMATS[array.get("type")]
    count = nbytes // struct.calcsize(fmt)
    assert len(raw) == 8 + nbytes, "byte count header disagrees with the data"
    return struct.unpack("<%d%s" % (count, fmt), raw[8:])


def close(a, b, tol=1e-15):
    return abs(a - b) <= tol * max(1.0, abs(b))


def main(pvd):
    pvd = Path(pvd)
    sets = ET.parse(pvd).getroot().find("Collection").findall("DataSet")
    assert [float(d.get("timestep")) for d in sets] == [0.0, 2.5e-4], "pvd times"
    for d in sets:
        root = ET.parse(pvd.parent / d.get("file")).getroot()
        assert root.get("type") == "PolyData" and root.get("header_type") == "UInt64"
        piece = root.find("PolyData/Piece")
        n = int(piece.get("NumberOfPoints"))
        assert n == 7, n
        arrays = {a.get("Name"): decode(a) for a in piece.iter("DataArray")}
        assert close(decode(root.find("PolyData/FieldData/DataArray"))[0], float(d.get("timestep")))
        pos = arrays["position"]
        for i in range(n):
            assert close(arrays["radius"][i], (1.0 + 0.1 * i) * 1e-6, 1e-12)
            assert close(pos[3 * i], i * 1e-6, 1e-12) and close(pos[3 * i + 1], 2e-6, 1e-12)
            assert close(arrays["charge"][i], -1e-15 * i, 1e-12)
            assert close(arrays["angular_velocity"][3 * i + 2], 100.0 * i, 1e-12)
            assert arrays["id"][i] == i
        assert arrays["flags"][2] == 3 and arrays["flags"][0] == 0
        assert list(arrays["offsets"]) == list(range(1, n + 1))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
