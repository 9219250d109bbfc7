#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The Python module's cost, measured in one run on one picture:

1. overhead: wardtone.tone_map() against the command line doing the same
   job. Two pairs: the Radiance file (both decode it), and the picture
   already in memory (Python gets the float array; the command line reads
   the same floats as a PFM file from the page cache, the nearest it comes
   to memory), the command line writing PPM, the codes with no encoder's
   cost, to /dev/shm.
2. the obvious numpy implementation of the same formula (mean luminance,
   Ward's factor, clip, sRGB curve, round) on the same array.

usage: /usr/bin/python3 bench/python_bench.py [--build DIR] [--runs N] [--size WxH]
(PYTHONPATH must reach DIR/python; the picture is made with
DIR/bench/wardtone_make_bench_picture from sample/daylit_room.hdr.)
"""

import argparse
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

SOURCE = pathlib.Path(__file__).resolve().parents[1]


def best_of(runs, work):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        work()
        times.append(time.perf_counter() - start)
    return min(times)


def numpy_tone_map(pixels, ldmax=100.0):
    """Ward's factor and the sRGB curve as a numpy user would write them
    (sRGB primaries in, so no colour matrix)."""
    rgb = pixels.astype(np.float64)
    luminance = rgb @ np.array([0.2126390, 0.7151687, 0.0721923])
    lwa = luminance[np.isfinite(luminance) & (luminance >= 0)].mean()
    lda = ldmax / 2
    m = ((1.219 + lda ** 0.4) / (1.219 + lwa ** 0.4)) ** 2.5
    display = np.clip(rgb * (m / ldmax), 0.0, 1.0)
    encoded = np.where(display <= 0.0031308, 12.92 * display, 1.055 * display ** (1 / 2.4) - 0.055)
    return np.rint(encoded * 255).astype(np.uint8)


def write_pfm(path, pixels):
    height, width, _ = pixels.shape
    with open(path, "wb") as out:
        out.write(f"PF\n{width} {height}\n-1.0\n".encode())
        out.write(np.ascontiguousarray(pixels[::-1], dtype="<f4").tobytes())


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default=str(SOURCE / "build"))
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--size", default="4096x2048")
    args = parser.parse_args()
    build = pathlib.Path(args.build)
    sys.path.insert(0, str(build / "python"))
    import wardtone

    width, height = args.size.split("x")
    scratch = pathlib.Path(tempfile.mkdtemp(dir="/dev/shm" if os.path.isdir("/dev/shm") else None))
    picture = scratch / "bench.hdr"
    subprocess.run([str(build / "bench" / "wardtone_make_bench_picture"), str(picture), width, height,
                    str(SOURCE / "sample" / "daylit_room.hdr")], check=True, capture_output=True)
    cli = [str(build / "wardtone")]
    out = scratch / "out.ppm"

    # The file's cd/m² taken as sRGB values: the array, the PFM and numpy
    # start from the same numbers with the same meaning.
    srgb = wardtone.read(picture)[0]
    pfm = scratch / "bench.pfm"
    write_pfm(pfm, srgb)

    # Every candidate once before timing (page cache, first-touch pages).
    subprocess.run(cli + [str(picture), "-o", str(out)], check=True)
    subprocess.run(cli + [str(pfm), "-o", str(out), "--scale", "1"], check=True, capture_output=True)
    codes = wardtone.tone_map(srgb)
    assert np.array_equal(codes, wardtone.tone_map(pfm, scale=1))

    results = {
        "cli_hdr": best_of(args.runs, lambda: subprocess.run(cli + [str(picture), "-o", str(out)], check=True)),
        "python_hdr": best_of(args.runs, lambda: wardtone.tone_map(picture)),
        "cli_pfm": best_of(args.runs, lambda: subprocess.run(cli + [str(pfm), "-o", str(out), "--scale", "1"],
                                                             check=True, capture_output=True)),
        "python_array": best_of(args.runs, lambda: wardtone.tone_map(srgb)),
        "numpy_array": best_of(max(1, args.runs // 2), lambda: numpy_tone_map(srgb)),
    }
    agree = np.mean(numpy_tone_map(srgb) == codes)
    print(f"picture {width}x{height}, best of {args.runs} runs, {os.cpu_count()} CPUs")
    for name, seconds in results.items():
        print(f"  {name:13s} {seconds * 1000:9.1f} ms")
    print(f"  Python / command line, Radiance file:  {results['python_hdr'] / results['cli_hdr']:.3f}")
    print(f"  Python (array) / command line (PFM):   {results['python_array'] / results['cli_pfm']:.3f}")
    print(f"  numpy / Python, same array:            {results['numpy_array'] / results['python_array']:.2f}")
    print(f"  numpy's codes equal to wardtone's:     {agree * 100:.3f} %")
    for path in scratch.iterdir():
        path.unlink()
    scratch.rmdir()


if __name__ == "__main__":
    main()
