"""Shared fixtures of the Python module's tests: the toy models and the rendered scene that the
InstalledPipeline ctest (tests/tools/install_test.sh) leaves in VOXGRASP_TEST_RUN, and the build's
`voxgrasp` binary (VOXGRASP_BIN)."""
import os
import struct
import zlib

import numpy as np
import pytest


def read_png16(path):
    """A 16-bit grayscale PNG as uint16 [height, width], with the standard library alone (the test
    machine has no Python image library): the depth images `voxgrasp render` writes."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, bit_depth, colour, _, _, interlace = header
    assert bit_depth == 16 and colour == 0 and interlace == 0, f"{path}: not a 16-bit grayscale PNG"
    raw = np.frombuffer(zlib.decompress(idat), dtype=np.uint8).reshape(height, 1 + 2 * width)
    bpp, stride = 2, 2 * width
    out = np.zeros((height, stride), dtype=np.int32)
    prev = np.zeros(stride, dtype=np.int32)
    for v in range(height):
        filt, line = raw[v, 0], raw[v, 1:].astype(np.int32)
        if filt == 0:
            cur = line
        elif filt == 2:
            cur = (line + prev) & 0xFF
        else:  # Sub, Average and Paeth depend on the bytes to the left: one at a time
            cur = line.copy()
            for i in range(stride):
                a = cur[i - bpp] if i >= bpp else 0
                b = prev[i]
                c = prev[i - bpp] if i >= bpp else 0
                if filt == 1:
                    pred = a
                elif filt == 3:
                    pred = (a + b) // 2
                else:
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                cur[i] = (line[i] + pred) & 0xFF
        out[v] = cur
        prev = cur
    return (out[:, 0::2] * 256 + out[:, 1::2]).astype(np.uint16)


@pytest.fixture(scope="session")
def run_dir():
    return os.environ["VOXGRASP_TEST_RUN"]


@pytest.fixture(scope="session")
def models(run_dir):
    return os.path.join(run_dir, "models")


@pytest.fixture(scope="session")
def scene(run_dir):
    return os.path.join(run_dir, "scene")


@pytest.fixture(scope="session")
def voxgrasp_bin():
    return os.environ["VOXGRASP_BIN"]


@pytest.fixture(scope="session")
def depth_mm(scene):
    return read_png16(os.path.join(scene, "depth.png"))
