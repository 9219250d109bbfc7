# SPDX-License-Identifier: MIT
"""Real public HDR files (../shared/data, see its SOURCES.md): the Python
calls give the command line's codes and errors. Skipped without the folder."""

import os
import pathlib

import numpy as np
import pytest

import wardtone
from conftest import SOURCE, cli_error, read_ppm, run_cli

DATA = pathlib.Path(os.environ.get("WARDTONE_SHARED_DATA", SOURCE.parent / "shared" / "data"))

# A few of each kind: fisheye and old RLE Radiance, tiled and XYZ OpenEXR,
# LogLuv TIFF, big-endian PFM (relative: scale 1).
FILES = ["radiance_absolute/hdrgen_d700_sunset_fisheye.hdr", "radiance_absolute/lib_cabin_oldrle.hdr",
         "radiance_format/earth128_pixaspect.pic", "exr/v1.7.test.tiled.exr", "exr/XYZ.exr",
         "logluv_tiff/off_luv24.tif", "pfm/reference_be.pfm"]
MALFORMED = ["malformed/oiio_crash-res.hdr", "malformed/exr_comp_early_eof_piz.exr", "malformed/exr_invalid.exr"]


def need(name):
    path = DATA / name
    if not path.exists():
        pytest.skip(f"{path} is not there (the shared data folder)")
    return path


@pytest.mark.parametrize("name", FILES)
def test_public_files_give_the_command_lines_codes(tmp_path, name):
    path = need(name)
    run_cli(path, "-o", tmp_path / "out.ppm", "--scale", "1", "--adapt", "logmean")
    np.testing.assert_array_equal(wardtone.tone_map(path, scale=1, adapt="logmean"), read_ppm(tmp_path / "out.ppm"))


@pytest.mark.parametrize("name", MALFORMED)
def test_malformed_files_raise_the_command_lines_error(tmp_path, name):
    path = need(name)
    with pytest.raises(ValueError) as error:
        wardtone.tone_map(path)
    assert str(error.value) == cli_error(path, "-o", tmp_path / "out.png")


def test_a_layer_gives_the_command_lines_codes(tmp_path):
    # MultiView_Adjuster_b44a.exr holds its right view as right.R, right.G, right.B.
    path = need("exr/MultiView_Adjuster_b44a.exr")
    run_cli(path, "-o", tmp_path / "right.ppm", "--scale", "1", "--layer", "right")
    right = wardtone.tone_map(path, scale=1, layer="right")
    np.testing.assert_array_equal(right, read_ppm(tmp_path / "right.ppm"))
    assert not np.array_equal(right, wardtone.tone_map(path, scale=1))
    pixels, info = wardtone.read(path, layer="right")
    assert pixels.shape == (info.height, info.width, 3)
    with pytest.raises(ValueError) as error:
        wardtone.read(path, layer="middle")
    assert "its layers are \"left\", \"right\" (--layer NAME)" in str(error.value)


def test_the_memory_budget_reaches_the_reader_and_changes_no_code(tmp_path):
    # The median reads the picture twice: decoded once within the budget,
    # in each pass with 0; the codes are the same either way.
    path = need("exr/v1.7.test.tiled.exr")
    run_cli(path, "-o", tmp_path / "out.ppm", "--scale", "1", "--adapt", "median", "--memory-budget", "0")
    expected = read_ppm(tmp_path / "out.ppm")
    for budget in (0, 1, 64):
        np.testing.assert_array_equal(wardtone.tone_map(path, scale=1, adapt="median", memory_budget=budget), expected)
    report = wardtone.convert(path, tmp_path / "python.ppm", scale=1, adapt="median", memory_budget=0)
    assert (tmp_path / "python.ppm").read_bytes() == (tmp_path / "out.ppm").read_bytes()
    assert report["adapt"] == "median"
    pixels, _ = wardtone.read(path, memory_budget=0)
    np.testing.assert_array_equal(pixels, wardtone.read(path)[0])
