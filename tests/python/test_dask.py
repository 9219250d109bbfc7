# SPDX-License-Identifier: MIT
"""wardtone.dask on a LocalCluster of two worker processes: a chunked
picture and a small sequence, byte for byte the command line's."""

import numpy as np
import pytest

dask_array = pytest.importorskip("dask.array")
distributed = pytest.importorskip("distributed")

import wardtone  # noqa: E402
import wardtone.dask  # noqa: E402
from conftest import SAMPLE, cli_error, generated_picture, png_picture, read_ppm, run_cli, write_pfm  # noqa: E402


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  silence_logs=40) as cluster, distributed.Client(cluster) as client:
        yield client


def test_a_row_chunked_picture_gives_the_command_lines_codes(client, tmp_path):
    pixels = generated_picture(150, 97, seed=11)
    write_pfm(tmp_path / "picture.pfm", pixels)
    for options in ({}, {"adapt": "logmean", "bits": 16, "exclude_above": 1e5}, {"adapt": "median"}):
        arguments = [f"--{name.replace('_', '-')}" if i % 2 == 0 else str(value)
                     for name, value in options.items() for i, value in enumerate((name, value))]
        run_cli(tmp_path / "picture.pfm", "-o", tmp_path / "out.ppm", "--scale", "1", *arguments)
        chunked = dask_array.from_array(pixels, chunks=(40, 97, 3))
        codes = wardtone.dask.tone_map(chunked, scale=1, **options).compute()
        np.testing.assert_array_equal(codes, read_ppm(tmp_path / "out.ppm"))
    linear = wardtone.dask.tone_map(chunked, bits=32).compute()
    assert linear.dtype == np.float32
    np.testing.assert_array_equal(linear, wardtone.tone_map(pixels, bits=32))


def test_column_chunks_give_the_same_codes_whatever_the_grouping(client):
    pixels = generated_picture(120, 90, seed=5)
    first = wardtone.dask.tone_map(dask_array.from_array(pixels, chunks=(30, 45, 3))).compute()
    second = wardtone.dask.tone_map(dask_array.from_array(pixels, chunks=(60, 45, 3))).compute()
    np.testing.assert_array_equal(first, second)
    assert first.shape == pixels.shape and first.dtype == np.uint8


def sample_frames(directory, factors):
    """PFM frames of the sample, each its cd/m² times one of ``factors``."""
    pixels, _ = wardtone.read(SAMPLE)
    frames = []
    for k, factor in enumerate(factors):
        frames.append(directory / f"frame{k}.pfm")
        write_pfm(frames[-1], pixels * factor)
    return pixels, frames


def test_a_sequence_gives_the_command_lines_files(client, tmp_path):
    _, frames = sample_frames(tmp_path, (1.0, 0.05, 20.0))
    outputs = [tmp_path / f"python{k}.png" for k in range(len(frames))]
    # Without a temporal model every frame is the picture a run of its own gives.
    reports = wardtone.dask.tone_map_sequence(frames, outputs, client=client, temporal="none", scale=1,
                                              adapt="logmean")
    assert len(reports) == len(frames)
    for k, frame in enumerate(frames):
        run_cli(frame, "-o", tmp_path / f"cli{k}.png", "--scale", "1", "--adapt", "logmean")
        assert png_picture(outputs[k]) == png_picture(tmp_path / f"cli{k}.png")
    # With the eye's adaptation over time: the frames of wardtone --sequence.
    adapted = [tmp_path / f"adapted{k}.png" for k in range(len(frames))]
    reports = wardtone.dask.tone_map_sequence(frames, adapted, client=client, fps=10, scale=1, adapt="logmean")
    run_cli("--sequence", *frames, "-o", tmp_path / "sequence%d.png", "--fps", "10", "--scale", "1", "--adapt",
            "logmean")
    for k in range(len(frames)):
        assert png_picture(adapted[k]) == png_picture(tmp_path / f"sequence{k}.png")
    # Darkening by 20 times in 0.1 s leaves the eye far above frame 1's target.
    assert reports[1]["Lwa"] > 5 * reports[1]["method_factors"]["target_lwa"]
    with pytest.raises(ValueError):
        wardtone.dask.tone_map_sequence(frames, outputs[:1])


def test_a_gaze_track_moves_each_frames_adaptation_as_the_command_lines(client, tmp_path):
    pixels, frames = sample_frames(tmp_path, (1.0, 0.2, 3.0))
    gaze = tmp_path / "gaze.txt"
    # Frame 1 has no line: it keeps frame 0's point, as on the command line.
    gaze.write_text("# frame x y\n0 20.5 30\n2 150 60\n2 10 10\n")
    outputs = [tmp_path / f"python{k}.png" for k in range(len(frames))]
    reports = wardtone.dask.tone_map_sequence(frames, outputs, client=client, fps=10, scale=1, fixation_file=gaze)
    run_cli("--sequence", *frames, "-o", tmp_path / "cli%d.png", "--fps", "10", "--scale", "1",
            "--fixation-file", gaze, "--report", tmp_path / "cli.json")
    for k in range(len(frames)):
        assert png_picture(outputs[k]) == png_picture(tmp_path / f"cli{k}.png")
    assert [report["fixation"] for report in reports] == [[[20.5, 30]], [[20.5, 30]], [[150, 60], [10, 10]]]
    # Each frame's target is the foveal statistic around its points, not the
    # whole picture's.
    whole = wardtone.analyse(pixels * 3.0, scale=1).lwa
    foveal = wardtone.analyse(pixels * 3.0, scale=1, fixation=[(150, 60), (10, 10)]).lwa
    assert foveal != pytest.approx(whole, rel=1e-3)
    assert reports[2]["method_factors"]["target_lwa"] == foveal


def test_gaze_track_mistakes_carry_the_command_lines_messages(tmp_path):
    frame = tmp_path / "frame0.pfm"
    write_pfm(frame, generated_picture(8, 8))
    broken, missing = tmp_path / "gaze.txt", tmp_path / "none.txt"
    broken.write_text("0 8\n")

    def cli_error_of(*extra):
        return cli_error("--sequence", frame, "-o", tmp_path / "cli%d.png", *extra)

    for gaze, error, extra in ((broken, ValueError, {}), (missing, OSError, {}),
                               (broken, ValueError, {"fixation": (1, 1)})):
        with pytest.raises(error) as raised:
            wardtone.dask.tone_map_sequence([frame], [tmp_path / "out.png"], fixation_file=gaze, **extra)
        arguments = [] if not extra else ["--fixation", "1,1"]
        assert str(raised.value) == cli_error_of("--fixation-file", gaze, *arguments)
    assert not (tmp_path / "out.png").exists()


def test_frame_numbers_place_the_frames_as_a_patterns_numbers_do(client, tmp_path):
    # Frames 1, 2 and 5 of a pattern: the gap is time, and the gaze track
    # names the frames by these numbers.
    pixels, _ = wardtone.read(SAMPLE)
    numbers = (1, 2, 5)
    frames = []
    for number, factor in zip(numbers, (1.0, 0.1, 4.0)):
        frames.append(tmp_path / f"frame_{number}.pfm")
        write_pfm(frames[-1], pixels * factor)
    gaze = tmp_path / "gaze.txt"
    gaze.write_text("1 30 40\n5 200 100\n")
    outputs = [tmp_path / f"python_{number}.png" for number in numbers]
    reports = wardtone.dask.tone_map_sequence(frames, outputs, client=client, numbers=numbers, fps=8, scale=1,
                                              fixation_file=gaze)
    run_cli("--sequence", tmp_path / "frame_%d.pfm", "-o", tmp_path / "cli_%d.png", "--fps", "8", "--scale", "1",
            "--fixation-file", gaze)
    for number, output in zip(numbers, outputs):
        assert png_picture(output) == png_picture(tmp_path / f"cli_{number}.png")
    # Numbered 0, 1, 2 instead, frame 2 would come 3/8 s sooner and keep frame 1's gaze.
    packed = [tmp_path / f"packed_{number}.png" for number in numbers]
    packed_reports = wardtone.dask.tone_map_sequence(frames, packed, client=client, fps=8, scale=1,
                                                     fixation_file=gaze)
    assert packed_reports[2]["fixation"] != reports[2]["fixation"]
    assert packed_reports[2]["Lwa"] != reports[2]["Lwa"]
    with pytest.raises(ValueError):
        wardtone.dask.tone_map_sequence(frames, outputs, numbers=numbers[:2])
