# SPDX-License-Identifier: MIT
"""wardtone's Python calls against the command line: the same codes, the
same numbers, the same errors."""

import json
import pathlib

import numpy as np
import pytest

import wardtone
from conftest import SAMPLE, cli_error, generated_picture, png_picture, read_ppm, run_cli, write_pfm

CASES = [
    {},
    {"ldmax": 250, "lda": 40},
    {"adapt": "logmean", "bits": 16},
    {"region": (10, 20, 100, 80), "encode": "gamma=2.2", "clip": "hue"},
    {"exclude_above": 17900, "method": "mean"},
    {"fixation": [(100, 90), (300, 40)], "fovea": 5},
    {"adapt": "median", "method": "ferwerda"},
    {"method": "histogram", "ceiling": "linear", "ldmin": 2},
    {"method": "histogram", "fixation": [(100, 90)], "fixation_weight": 0.5},
]


def cli_arguments(options):
    arguments = []
    for name, value in options.items():
        arguments.append("--" + name.replace("_", "-"))
        arguments.append(wardtone._option_text(value))
    return arguments


@pytest.mark.parametrize("options", CASES, ids=lambda options: ",".join(options) or "defaults")
def test_tone_map_of_a_path_gives_the_command_lines_codes(tmp_path, options):
    out = tmp_path / "out.ppm"
    run_cli(SAMPLE, "-o", out, *cli_arguments(options))
    expected = read_ppm(out)
    codes = wardtone.tone_map(SAMPLE, **options)
    assert codes.dtype == (np.uint16 if options.get("bits") == 16 else np.uint8)
    assert codes.shape == expected.shape
    np.testing.assert_array_equal(codes, expected)


@pytest.mark.parametrize("options", CASES[:5], ids=lambda options: ",".join(options) or "defaults")
def test_an_array_gives_the_command_lines_codes_for_the_same_values(tmp_path, picture_file, options):
    pixels, path = picture_file
    out = tmp_path / "out.ppm"
    run_cli(path, "-o", out, "--scale", "1", *cli_arguments(options))
    np.testing.assert_array_equal(wardtone.tone_map(pixels, scale=1, **options), read_ppm(out))
    # float64 and non-contiguous arrays hold the same values (float32 exactly).
    np.testing.assert_array_equal(wardtone.tone_map(pixels.astype(np.float64), scale=1, **options), read_ppm(out))
    np.testing.assert_array_equal(wardtone.tone_map(np.asfortranarray(pixels), scale=1, **options), read_ppm(out))


def test_analyse_gives_the_reports_numbers(tmp_path):
    report = tmp_path / "report.json"
    run_cli(SAMPLE, "-o", tmp_path / "out.png", "--adapt", "logmean", "--ldmax", "200", "--report", report)
    expected = json.loads(report.read_text())
    mapping = wardtone.analyse(SAMPLE, adapt="logmean", ldmax=200)
    figures = mapping.to_dict()
    for key in ("Lwa", "Ldmax", "Lda", "m", "n", "method", "adapt", "lum_mean", "lum_logmean", "statistic_pixels",
                "warnings", "primaries", "units"):
        assert figures[key] == expected[key], key
    assert "seconds" not in figures and "input" not in figures
    assert (mapping.lwa, mapping.m, mapping.n) == (expected["Lwa"], expected["m"], expected["n"])
    # Ward's factor, computed here from the mapping's own Lwa (METHOD.md §1).
    m = ((1.219 + 100.0 ** 0.4) / (1.219 + mapping.lwa ** 0.4)) ** 2.5
    assert mapping.m == pytest.approx(m, rel=1e-12)
    assert mapping.n == pytest.approx(m / 200.0, rel=1e-12)


def test_convert_writes_the_command_lines_bytes(tmp_path):
    run_cli(SAMPLE, "-o", tmp_path / "cli.png", "--ldmax", "180")
    report = wardtone.convert(SAMPLE, tmp_path / "python.png", ldmax=180, report=tmp_path / "python.json")
    assert png_picture(tmp_path / "python.png") == png_picture(tmp_path / "cli.png")
    assert report["Ldmax"] == 180 and report["output"] == str(tmp_path / "python.png")
    assert json.loads((tmp_path / "python.json").read_text())["Lwa"] == report["Lwa"]


def test_apply_with_the_arrays_mapping_equals_tone_map(picture_file):
    pixels, _ = picture_file
    mapping = wardtone.analyse(pixels, scale=1)
    np.testing.assert_array_equal(wardtone.apply(mapping, pixels), wardtone.tone_map(pixels, scale=1))
    linear = wardtone.apply(mapping, pixels, bits=32)
    assert linear.dtype == np.float32
    # Linear display values are n · L (sRGB primaries, no matrix beyond n).
    np.testing.assert_allclose(linear, mapping.n * pixels.astype(np.float64), rtol=2e-6)


def test_read_gives_candelas_in_the_files_primaries():
    pixels, info = wardtone.read(SAMPLE)
    assert pixels.dtype == np.float32 and pixels.shape == (info.height, info.width, 3)
    assert info.units == "absolute" and info.format == "radiance-rgbe"
    mapping = wardtone.analyse(SAMPLE)
    weights = np.array([0.265106, 0.670106, 0.064788])  # METHOD.md §3, Radiance's default primaries
    assert float((pixels.astype(np.float64) @ weights).mean()) == pytest.approx(mapping.lwa, rel=1e-5)
    assert wardtone.analyse(pixels, primaries=info.primaries).lwa == pytest.approx(mapping.lwa, rel=1e-6)


def test_contiguous_float_arrays_are_used_in_place():
    pixels = generated_picture(40, 50)
    before = wardtone._wardtone._array_copies()
    wardtone.tone_map(pixels, scale=1)
    wardtone.tone_map(pixels.astype(np.float64), scale=1)
    wardtone.Statistics.of(pixels)
    assert wardtone._wardtone._array_copies() == before
    wardtone.tone_map(np.asfortranarray(pixels), scale=1)
    assert wardtone._wardtone._array_copies() == before + 1
    wardtone.tone_map(pixels[:, ::2], scale=1)
    assert wardtone._wardtone._array_copies() == before + 2
    assert wardtone.tone_map(pixels[:2, :2].tolist(), scale=1).shape == (2, 2, 3)
    assert wardtone._wardtone._array_copies() == before + 3


def test_statistics_merge_is_grouping_independent_and_whole_rows_equal_analyse():
    pixels = generated_picture(64, 48)
    shape = pixels.shape[:2]

    def blocks(rows, columns):
        return [wardtone.Statistics.of(pixels[y:y + rows, x:x + columns], offset=(y, x), shape=shape)
                for y in range(0, shape[0], rows) for x in range(0, shape[1], columns)]

    def merged(parts):
        total = parts[0]
        for part in parts[1:]:
            total = total.merge(part)
        return total

    def tree(parts):
        while len(parts) > 1:
            parts = [merged(parts[at:at + 3]) for at in range(0, len(parts), 3)]
        return parts[0]

    split = blocks(16, 12)
    values = {wardtone.mapping_from(total).n.hex() for total in
              (merged(split), merged(split[::-1]), tree(split), tree(split[5:] + split[:5]))}
    assert len(values) == 1
    rows = blocks(8, 48)
    whole = wardtone.analyse(pixels)
    for total in (merged(rows), tree(rows[::-1])):
        assert wardtone.mapping_from(total).n == whole.n
        assert wardtone.mapping_from(total).lwa == whole.lwa
    assert merged(split).pixels == pixels.shape[0] * pixels.shape[1]


def test_the_median_takes_a_second_pass_over_the_same_blocks():
    pixels = generated_picture(64, 48)
    shape = pixels.shape[:2]
    places = [(y, x) for y in range(0, 64, 16) for x in range(0, 48, 20)]
    parts = [wardtone.Statistics.of(pixels[y:y + 16, x:x + 20], offset=(y, x), shape=shape, adapt="median")
             for y, x in places]
    first = parts[0]
    for part in parts[1:]:
        first = first.merge(part)
    assert first.needs_second_pass
    with pytest.raises(Exception):
        wardtone.mapping_from(first)
    seconds = [first.second_pass_of(pixels[y:y + 16, x:x + 20], offset=(y, x)) for y, x in places]
    second = seconds[-1]
    for part in seconds[-2::-1]:
        second = second.merge(part)
    mapping = wardtone.mapping_from(second)
    assert mapping.lwa == wardtone.analyse(pixels, adapt="median").lwa
    # The median of the luminances rounded to float, as METHOD.md §1 and the
    # statistic define it, computed here.
    weights = np.array([0.2126390, 0.7151687, 0.0721923])
    luminance = np.sort((pixels.astype(np.float64) @ weights).astype(np.float32).ravel()).astype(np.float64)
    assert mapping.lwa == pytest.approx(0.5 * (luminance[1535] + luminance[1536]), rel=1e-6)


def test_errors_carry_the_command_lines_messages(tmp_path):
    missing = tmp_path / "missing.hdr"
    with pytest.raises(OSError) as error:
        wardtone.tone_map(missing)
    assert str(error.value) == cli_error(missing, "-o", tmp_path / "out.png")
    broken = tmp_path / "broken.hdr"
    broken.write_bytes(SAMPLE.read_bytes()[:300])
    with pytest.raises(ValueError) as error:
        wardtone.tone_map(broken)
    assert str(error.value) == cli_error(broken, "-o", tmp_path / "out.png")
    for options in ({"ldmax": -1}, {"adapt": "brightest"}, {"region": "0,0,5000,10"}, {"bits": 14}):
        with pytest.raises(ValueError) as error:
            wardtone.analyse(SAMPLE, **options)
        assert str(error.value) == cli_error(SAMPLE, "-o", tmp_path / "out.png", *cli_arguments(options))
    for budget in (-1, "x", 1 << 21):
        with pytest.raises(ValueError) as error:
            wardtone.tone_map(SAMPLE, memory_budget=budget)
        assert str(error.value) == cli_error(SAMPLE, "-o", tmp_path / "out.png", "--memory-budget", budget)
    with pytest.raises(ValueError):
        wardtone.tone_map(np.zeros((4, 4)))
    with pytest.raises(ValueError):
        wardtone.Statistics.of(generated_picture(8, 8), calibrate="0,0,2,2=100")


def test_a_mapping_from_statistics_pickles_and_one_from_analyse_says_why_not():
    import pickle

    pixels = generated_picture(16, 16)
    mapping = wardtone.mapping_from(wardtone.Statistics.of(pixels))
    assert pickle.loads(pickle.dumps(mapping)).n == mapping.n
    with pytest.raises(TypeError):
        pickle.dumps(wardtone.analyse(pixels))


def test_the_gil_is_released_while_pixels_are_processed(tmp_path, picture_file):
    pixels, path = picture_file
    native = wardtone._wardtone
    calls = [lambda: wardtone.read(SAMPLE), lambda: wardtone.analyse(SAMPLE), lambda: wardtone.tone_map(pixels),
             lambda: wardtone.apply(wardtone.analyse(pixels), pixels), lambda: wardtone.Statistics.of(pixels),
             lambda: wardtone.convert(path, tmp_path / "out.png", scale=1)]
    for call in calls:
        call()
        assert native._gil_held_in_pixel_work() is False


def test_statistics_merged_from_blocks_refuse_what_needs_the_foveal_samples():
    # The histogram's curve and the veil need the whole picture's one-degree
    # samples, which blocks merged elsewhere do not carry.
    pixels = generated_picture(16, 16)
    for options in ({"method": "histogram"}, {"glare": True}):
        statistics = wardtone.Statistics.of(pixels, **options)
        with pytest.raises(ValueError) as error:
            wardtone.mapping_from(statistics, **options)
        assert "foveal samples" in str(error.value)


def test_numpy_sees_no_copy_of_an_array_used_in_place():
    # numpy reports its allocations to tracemalloc: a converted copy of the
    # input shows in the peak, the codes (a quarter of a float32 input, an
    # eighth of a float64 one) are all an in-place call allocates.
    import tracemalloc

    pixels = generated_picture(300, 400)
    for array in (pixels, pixels.astype(np.float64)):
        tracemalloc.start()
        try:
            codes = wardtone.tone_map(array, scale=1)
            in_place = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        assert codes.nbytes <= in_place < codes.nbytes + array.nbytes // 4
    tracemalloc.start()
    try:
        wardtone.tone_map(np.asfortranarray(pixels), scale=1)
        converted = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert converted >= pixels.nbytes


def test_another_python_thread_runs_while_pixels_are_processed():
    # A thread that notes the time as fast as it can: with the GIL held for
    # the whole call it could note none inside the call.
    import threading
    import time

    pixels = np.ascontiguousarray(np.tile(generated_picture(256, 256), (8, 8, 1)))
    stop, ticks = threading.Event(), []

    def tick():
        while not stop.is_set():
            ticks.append(time.perf_counter())

    thread = threading.Thread(target=tick)
    thread.start()
    try:
        time.sleep(0.01)
        inside = []
        for _ in range(3):
            start = time.perf_counter()
            wardtone.tone_map(pixels, scale=1, adapt="median")
            end = time.perf_counter()
            margin = 0.2 * (end - start)
            inside.append(sum(start + margin < t < end - margin for t in ticks))
    finally:
        stop.set()
        thread.join()
    assert max(inside) > 0


READER_CASES = [
    {"crop": (10, 20, 200, 100)},
    {"downsample": 3, "adapt": "logmean"},
    {"resize": "100x60", "bits": 16},
    {"view": "-vta -vh 180 -vv 180", "fixation": [(190, 100)]},
    {"units": "relative", "scale": 0.5},
    {"memory_budget": 0, "max_pixels": 98304},
]


@pytest.mark.parametrize("options", READER_CASES, ids=lambda options: ",".join(options))
def test_the_readers_options_give_the_command_lines_codes(tmp_path, options):
    out = tmp_path / "out.ppm"
    run_cli(SAMPLE, "-o", out, *cli_arguments(options))
    expected = read_ppm(out)
    np.testing.assert_array_equal(wardtone.tone_map(SAMPLE, **options), expected)
    report = wardtone.convert(SAMPLE, tmp_path / "python.ppm", **options)
    assert (tmp_path / "python.ppm").read_bytes() == out.read_bytes()
    assert report["Lwa"] == wardtone.analyse(SAMPLE, **options).lwa


def test_read_takes_the_readers_options():
    pixels, info = wardtone.read(SAMPLE, crop=(10, 20, 200, 100), downsample=2)
    assert pixels.shape == (50, 100, 3) and (info.width, info.height) == (100, 50)
    whole, _ = wardtone.read(SAMPLE)
    # Box filter of 2×2 pixels of the crop (pfilt -1 -x /2 -y /2), in cd/m².
    box = whole[20:120, 10:210].astype(np.float64).reshape(50, 2, 100, 2, 3).mean(axis=(1, 3))
    np.testing.assert_allclose(pixels, box, rtol=1e-5)
    with pytest.raises(TypeError):
        wardtone.read(SAMPLE, ldmax=100)


def test_convert_takes_the_writers_options(tmp_path):
    run_cli(SAMPLE, "-o", tmp_path / "cli.png", "--png-level", "0")
    wardtone.convert(SAMPLE, tmp_path / "python.png", png_level=0)
    wardtone.convert(SAMPLE, tmp_path / "default.png")
    assert (tmp_path / "python.png").read_bytes() == (tmp_path / "cli.png").read_bytes()
    assert len((tmp_path / "python.png").read_bytes()) > len((tmp_path / "default.png").read_bytes())


def test_reader_and_writer_mistakes_carry_the_command_lines_messages(tmp_path):
    cases = [{"max_pixels": 0}, {"max_pixels": "x"}, {"downsample": 1.5}, {"downsample": 2, "resize": "10x10"},
             {"units": "candelas"}, {"crop": "0,0,5000,10"}, {"resize": "0x5"}, {"max_pixels": 1000},
             {"memory_budget": 1 << 21}]
    for options in cases:
        with pytest.raises(ValueError) as error:
            wardtone.tone_map(SAMPLE, **options)
        assert str(error.value) == cli_error(SAMPLE, "-o", tmp_path / "out.png", *cli_arguments(options)), options
    for options in ({"png_level": 10}, {"quality": "high"}, {"fc_scale": "sqrt"}, {"legend": "top"},
                    {"range": "5,1"}, {"steps": 0}, {"legend": "right", "legend_height": 20}, {"legend_width": 20},
                    {"legend_width": 2, "legend": "right"}):
        with pytest.raises(ValueError) as error:
            wardtone.convert(SAMPLE, tmp_path / "out.png", **options)
        assert str(error.value) == cli_error(SAMPLE, "-o", tmp_path / "out.png", *cli_arguments(options)), options


@pytest.mark.parametrize("options", [{"range": "1,10000", "contours": 3}, {"fc_scale": "linear", "steps": 4},
                                     {"legend": "right", "legend_width": 40}, {"legend": "none"}],
                         ids=lambda options: ",".join(options))
def test_convert_draws_the_false_colour_picture_as_the_command_line(tmp_path, options):
    run_cli(SAMPLE, "-o", tmp_path / "cli.png", "--falsecolor", tmp_path / "cli_fc.png", *cli_arguments(options))
    wardtone.convert(SAMPLE, tmp_path / "python.png", falsecolor=tmp_path / "python_fc.png", **options)
    wardtone.convert(SAMPLE, tmp_path / "default.png", falsecolor=tmp_path / "default_fc.png")
    assert png_picture(tmp_path / "python_fc.png") == png_picture(tmp_path / "cli_fc.png")
    assert png_picture(tmp_path / "python_fc.png") != png_picture(tmp_path / "default_fc.png")


def test_convert_writes_the_command_lines_viewer_page(tmp_path):
    run_cli(SAMPLE, "-o", tmp_path / "cli.png", "--viewer", tmp_path / "cli.html", "--viewer-size", "64")
    wardtone.convert(SAMPLE, tmp_path / "python.png", viewer=tmp_path / "python.html", viewer_size=64)
    assert (tmp_path / "python.html").read_bytes() == (tmp_path / "cli.html").read_bytes()
    wardtone.convert(SAMPLE, tmp_path / "full.png", viewer=tmp_path / "full.html", viewer_size="full")
    assert len((tmp_path / "full.html").read_bytes()) > len((tmp_path / "python.html").read_bytes())
    with pytest.raises(ValueError) as error:
        wardtone.convert(SAMPLE, tmp_path / "out.png", viewer=tmp_path / "x.html", viewer_size="x")
    assert str(error.value) == cli_error(SAMPLE, "-o", tmp_path / "out.png", "--viewer", tmp_path / "x.html",
                                         "--viewer-size", "x")


def test_acuity_blurs_a_dim_checkerboard_as_the_command_line(tmp_path):
    # 10 degrees over 512 pixels at 0.001 cd/m²: a half cycle of the eye's
    # 3 cycles a degree spans 8.5 pixels, so the squares merge.
    y, x = np.mgrid[0:128, 0:512]
    luminance = 0.001 * np.where((x + y) % 2 == 0, 0.5, 1.5)
    picture = tmp_path / "dim.pfm"
    write_pfm(picture, np.repeat(luminance[..., None], 3, axis=2))
    run_cli(picture, "-o", tmp_path / "cli.ppm", "--scale", "1", "--fov", "10", "--acuity", "--bits", "16")
    blurred = wardtone.tone_map(picture, scale=1, fov=10, acuity=True, bits=16)
    sharp = wardtone.tone_map(picture, scale=1, fov=10, bits=16)
    np.testing.assert_array_equal(blurred, read_ppm(tmp_path / "cli.ppm"))
    inner = (slice(16, -16), slice(16, -16))
    assert blurred[inner].std() < 0.01 * blurred[inner].mean()
    assert sharp[inner].std() > 0.2 * sharp[inner].mean()
