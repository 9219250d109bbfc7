# SPDX-License-Identifier: MIT
"""What the Python tests share: the command line to compare with, pictures
written as PFM (whose values the command line reads as they are, with
--scale 1, in sRGB primaries: the arrays' own assumptions), and a PPM
decoder for the command line's codes."""

import os
import pathlib
import subprocess
import zlib

import numpy as np
import pytest

SOURCE = pathlib.Path(os.environ.get("WARDTONE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
EXECUTABLE = os.environ.get("WARDTONE_EXECUTABLE", str(SOURCE / "build" / "wardtone"))
SAMPLE = SOURCE / "sample" / "daylit_room.hdr"


def run_cli(*arguments, check=True):
    """The command line's (exit status, standard error)."""
    result = subprocess.run([EXECUTABLE, *map(str, arguments)], capture_output=True, text=True)
    if check and result.returncode != 0:
        raise AssertionError(f"wardtone {' '.join(map(str, arguments))} failed: {result.stderr}")
    return result.returncode, result.stderr


def cli_error(*arguments):
    """The command line's error message, without its "wardtone: error: "."""
    status, stderr = run_cli(*arguments, check=False)
    assert status != 0
    line = stderr.strip().splitlines()[-1]
    assert line.startswith("wardtone: error: "), stderr
    # The command line's pointer to its help is its own.
    return line[len("wardtone: error: "):].removesuffix(" (see wardtone --help)")


def png_picture(path):
    """A PNG as a picture: every chunk but the image data, in order, and the
    image data decompressed. igzip does not always deflate the same pixels
    into the same bytes (docs/PERFORMANCE.md), so PNGs written by separate
    processes are compared this way."""
    data = pathlib.Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    chunks, image_data, at = [], b"", 8
    while at < len(data):
        length = int.from_bytes(data[at:at + 4], "big")
        kind, body = data[at + 4:at + 8], data[at + 8:at + 8 + length]
        if kind == b"IDAT":
            image_data += body
        else:
            chunks.append((kind, body))
        at += 12 + length
    return chunks, zlib.decompress(image_data)


def read_ppm(path):
    """The codes of a binary PPM (P6), 8 or 16 bits, as H×W×3."""
    data = pathlib.Path(path).read_bytes()
    fields, at = [], 0
    while len(fields) < 4:
        while data[at:at + 1].isspace():
            at += 1
        if data[at:at + 1] == b"#":
            at = data.index(b"\n", at)
            continue
        end = at
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[at:end])
        at = end
    at += 1
    assert fields[0] == b"P6"
    width, height, maximum = (int(value) for value in fields[1:])
    dtype = np.dtype(">u2") if maximum > 255 else np.uint8
    return np.frombuffer(data[at:], dtype=dtype, count=width * height * 3).reshape(height, width, 3)


def write_pfm(path, pixels):
    """An H×W×3 float32 picture as a little-endian PFM (rows bottom to top)."""
    pixels = np.asarray(pixels, dtype="<f4")
    height, width, _ = pixels.shape
    with open(path, "wb") as out:
        out.write(f"PF\n{width} {height}\n-1.0\n".encode())
        out.write(np.ascontiguousarray(pixels[::-1]).tobytes())


def generated_picture(height=121, width=163, seed=3):
    """Luminances over six decades with a few bright pixels, colours varied:
    the sums' rounding depends on their order."""
    random = np.random.default_rng(seed)
    luminance = 10.0 ** random.uniform(-2.0, 4.0, size=(height, width))
    luminance.flat[::211] = 5e5
    tint = random.uniform(0.5, 1.5, size=(height, width, 3))
    return (luminance[..., None] * tint).astype(np.float32)


@pytest.fixture(scope="session")
def picture_file(tmp_path_factory):
    """The generated picture and a PFM file of it."""
    pixels = generated_picture()
    path = tmp_path_factory.mktemp("pictures") / "generated.pfm"
    write_pfm(path, pixels)
    return pixels, path
