#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The Python module's cost, measured in one run on one picture:

1. overhead: the Python call against the command line doing the same job
   on the same picture, already in memory (the page cache, /dev/shm):
   wardtone.convert() against `wardtone IN -o OUT` for PNG and for PPM
   (the same bytes out), and wardtone.tone_map(path), which returns the
   codes instead of writing them. The command line's time includes its
   process start, which a Python call does not pay; so the Python layer's
   own cost is also given as convert()'s wall time over the conversion's
   own time inside the library (the report's "seconds"), run by run.
2. the obvious numpy implementation of the same formula (mean luminance,
   Ward's factor, clip, sRGB curve, round) against wardtone.tone_map() of
   the same float array in memory; and the command line reading the same
   floats as a PFM file, the nearest it comes to an array.

The candidates take turns, run after run; each one's best run counts.

With --dask-workers N, also wardtone.dask.tone_map() of the same array on a
LocalCluster of N worker processes (one thread each), in chunks of
--chunk-rows whole rows, checked against tone_map() code for code.

usage: /usr/bin/python3 bench/python_bench.py [--build DIR] [--runs N] [--size WxH]
         [--dask-workers N] [--chunk-rows R]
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


def best_times(runs, candidates):
    """Each candidate's best time, the candidates taking turns."""
    best = {name: float("inf") for name in candidates}
    for _ in range(runs):
        for name, work in candidates.items():
            start = time.perf_counter()
            work()
            best[name] = min(best[name], time.perf_counter() - start)
    return best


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


def dask_run(wardtone, pixels, codes, args):
    import dask.array as da
    import distributed
    import wardtone.dask

    with distributed.LocalCluster(n_workers=args.dask_workers, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=40) as cluster, \
            distributed.Client(cluster):
        # A fresh name each run (and no hashing of the array for one): no
        # run finds a result that the scheduler still holds from the last.
        def chunked():
            return da.from_array(pixels, chunks=(args.chunk_rows, pixels.shape[1], 3), name=False)

        darr = chunked()
        wardtone.dask.tone_map(darr).compute()  # workers warm, module imported
        seconds = best_times(args.runs, {"dask": lambda: wardtone.dask.tone_map(chunked()).compute()})["dask"]
        same = np.array_equal(wardtone.dask.tone_map(chunked()).compute(), codes)
    print(f"  dask: {args.dask_workers} worker processes, {darr.numblocks[0] * darr.numblocks[1]} chunks of "
          f"{args.chunk_rows} rows: {seconds * 1000:.1f} ms; codes equal to tone_map(array): {same}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default=str(SOURCE / "build"))
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--size", default="4096x2048")
    parser.add_argument("--dask-workers", type=int, default=0)
    parser.add_argument("--chunk-rows", type=int, default=256)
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
    subprocess.run(cli + [str(picture), "-o", str(out)], check=True, capture_output=True)
    subprocess.run(cli + [str(pfm), "-o", str(out), "--scale", "1"], check=True, capture_output=True)
    codes = wardtone.tone_map(srgb)
    assert np.array_equal(codes, wardtone.tone_map(pfm, scale=1))

    def cli_run(*arguments):
        return lambda: subprocess.run(cli + [str(argument) for argument in arguments], check=True,
                                      capture_output=True)

    png, ppm = scratch / "out.png", scratch / "out.ppm"
    results = best_times(args.runs, {
        "cli_png": cli_run(picture, "-o", png),
        "python_convert_png": lambda: wardtone.convert(picture, png),
        "cli_ppm": cli_run(picture, "-o", ppm),
        "python_convert_ppm": lambda: wardtone.convert(picture, ppm),
        "python_tone_map": lambda: wardtone.tone_map(picture),
        "cli_pfm_ppm": cli_run(pfm, "-o", ppm, "--scale", "1"),
        "python_array": lambda: wardtone.tone_map(srgb),
    })
    # What Python adds around the library's conversion: argument and report
    # conversion, the call itself; the median run's ratio.
    layer = []
    for _ in range(args.runs):
        start = time.perf_counter()
        seconds = wardtone.convert(picture, ppm)["seconds"]
        layer.append((time.perf_counter() - start) / seconds)
    results["numpy_array"] = best_times(max(1, args.runs // 2), {"numpy": lambda: numpy_tone_map(srgb)})["numpy"]
    agree = np.mean(numpy_tone_map(srgb) == codes)
    print(f"picture {width}x{height}, best of {args.runs} runs, {os.cpu_count()} CPUs")
    for name, seconds in results.items():
        print(f"  {name:20s} {seconds * 1000:9.1f} ms")
    print(f"  convert / command line, PNG:            {results['python_convert_png'] / results['cli_png']:.3f}")
    print(f"  convert / command line, PPM:            {results['python_convert_ppm'] / results['cli_ppm']:.3f}")
    print(f"  convert / its time in the library, PPM: {sorted(layer)[len(layer) // 2]:.3f} (median of {len(layer)})")
    print(f"  tone_map(path) / command line, PPM:     {results['python_tone_map'] / results['cli_ppm']:.3f}")
    print(f"  tone_map(array) / command line, PFM:    {results['python_array'] / results['cli_pfm_ppm']:.3f}")
    print(f"  numpy / tone_map(array):                {results['numpy_array'] / results['python_array']:.2f}")
    print(f"  numpy's codes equal to wardtone's:      {agree * 100:.3f} %")
    if args.dask_workers > 0:
        dask_run(wardtone, srgb, codes, args)
    for path in scratch.iterdir():
        path.unlink()
    scratch.rmdir()


if __name__ == "__main__":
    main()
