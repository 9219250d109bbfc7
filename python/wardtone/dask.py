# SPDX-License-Identifier: MIT
"""wardtone over Dask: pictures larger than one machine, and sequences of
pictures spread over a cluster. Every step is a call into the library; this
module only lays the calls out as Dask tasks."""

from __future__ import annotations

import itertools
import json

import dask
import dask.array as da
import numpy as np

import wardtone

__all__ = ["tone_map", "tone_map_sequence", "statistics"]

# How many statistics one merge task takes: a tree of this fan-in.
_MERGE_FAN_IN = 8


def _tree_merge(parts):
    """Merges delayed Statistics as a tree of merge tasks (the grouping does
    not change the result: Statistics.merge is exact)."""
    merge = dask.delayed(lambda *values: _merge_all(values), pure=True)
    while len(parts) > 1:
        parts = [merge(*parts[at:at + _MERGE_FAN_IN]) for at in range(0, len(parts), _MERGE_FAN_IN)]
    return parts[0]


def _merge_all(values):
    total = values[0]
    for value in values[1:]:
        total = total.merge(value)
    return total


def statistics(darr, **options):
    """A delayed Statistics of the dask array ``darr`` (H×W×3, cd/m²): one
    task per chunk, merged as a tree (and for adapt="median" a second round
    of the same, framed by the first's result)."""
    if darr.ndim != 3 or darr.shape[2] != 3:
        raise ValueError(f"image: expected an H×W×3 array of RGB values, not one of shape {darr.shape}")
    darr = darr.rechunk({2: 3})
    shape = darr.shape[:2]
    rows = np.cumsum((0,) + darr.chunks[0])
    columns = np.cumsum((0,) + darr.chunks[1])
    blocks = darr.to_delayed()
    places = [(i, j, (int(rows[i]), int(columns[j])))
              for i, j in itertools.product(range(len(darr.chunks[0])), range(len(darr.chunks[1])))]
    of = dask.delayed(wardtone.Statistics.of, pure=True)
    total = _tree_merge([of(blocks[i, j, 0], offset=offset, shape=shape, **options) for i, j, offset in places])
    if options.get("adapt") != "median":
        return total
    # The median's second pass: every chunk again, framed by the first
    # pass's merged statistics.
    second = dask.delayed(_second_pass_of, pure=True)
    return _tree_merge([second(total, blocks[i, j, 0], offset) for i, j, offset in places])


def _second_pass_of(total, block, offset):
    return total.second_pass_of(block, offset=offset)


def tone_map(darr, **options):
    """The display image of the dask array ``darr`` (H×W×3, cd/m²), as a
    dask array chunked like it: statistics per chunk, merged as a tree
    (computed now, on the current scheduler), then ``map_blocks`` with the
    one mapping those statistics give. When the chunks span whole rows the
    codes equal the command line's for the same pixels, byte for byte;
    otherwise they are the same for any chunking with the same column
    splits. Options as wardtone.tone_map()'s."""
    # bits=32 (linear floats) is apply()'s alone; the mapping keeps its codes' depth.
    floats = options.get("bits") is not None and int(options["bits"]) == 32
    if floats:
        options = {name: value for name, value in options.items() if name != "bits"}
    mapping = wardtone.mapping_from(statistics(darr, **options).compute())
    bits = 32 if floats else int(mapping.to_dict()["bits"])
    dtype = {8: np.uint8, 16: np.uint16, 32: np.float32}[bits]
    return darr.rechunk({2: 3}).map_blocks(_apply_block, mapping, dtype=dtype, bits=bits)


def _apply_block(block, mapping, bits):
    return wardtone.apply(mapping, block, bits=bits)


# The sequence, in three stages: the library's own (wardtone stats, plan and
# apply; METHOD.md §8), so a Dask run gives the command line's frames.

def _frame_statistics(path, number, options, reader, gaze):
    """Stage 1, one task per frame, in parallel: the frame's target, as one
    line of `wardtone stats` (adapted to the gaze track's points for it)."""
    return wardtone._wardtone._frame_statistics(path, number, wardtone._settings(options), reader, gaze)


def _plan(lines, temporal, fps, adapt_rate, initial_adaptation):
    """Stage 2, one task over all frames: the temporal model in frame
    order, as `wardtone plan` writes it (JSON)."""
    rate = None if adapt_rate is None else (float(adapt_rate[0]), float(adapt_rate[1]))
    return wardtone._wardtone._plan_sequence("".join(lines), temporal, None if fps is None else float(fps), rate,
                                             None if initial_adaptation is None else float(initial_adaptation))


def _apply_frame(path, output, options, reader, writing, plan, gaze):
    """Stage 3, one task per frame, in parallel: the frame mapped with its
    planned state, as `wardtone apply` maps it; its report."""
    return json.loads(wardtone._wardtone._convert(path, output, wardtone._settings(options), "", reader, {}, plan,
                                                  gaze, writing))


def tone_map_sequence(paths, outputs, client=None, *, temporal="pattanaik", fps=None, adapt_rate=None,
                      initial_adaptation=None, fixation_file=None, numbers=None, part=None, layer=None, **options):
    """Tone-maps the frames ``paths`` (in time order) into ``outputs`` as Dask
    tasks in three stages: every frame's statistics in parallel, one plan step
    that runs the eye's adaptation over time through them, and every frame's
    mapping with its adapted state in parallel. Returns the frames' reports
    (dicts), in order.

    ``client`` is a dask.distributed Client (None: the current scheduler).
    ``temporal`` is "pattanaik" (default), "rate" (with ``adapt_rate=(UP,
    DOWN)`` stops a second) or "none"; ``fps`` frames a second (None: the first
    frame's OpenEXR framesPerSecond, else 24);
    ``initial_adaptation`` the viewer's state before the first frame;
    ``fixation_file`` a gaze track, lines ``FRAME X Y``, read once here, as
    ``--fixation-file`` (not with ``fixation``); ``numbers`` the frames'
    numbers, which place them in time (frame n at (n - first) / fps
    seconds) and in the gaze track: None numbers them 0, 1, 2, ... as
    ``wardtone --sequence`` numbers a list of files, and the numbers in
    their names give what ``--sequence PATTERN`` gives. The
    outputs are byte for byte those of ``wardtone --sequence`` with the same
    options (and, with temporal "none", those of ``wardtone FRAME -o OUTPUT``)."""
    paths = [str(path) for path in paths]
    outputs = [str(output) for output in outputs]
    if len(paths) != len(outputs):
        raise ValueError(f"tone_map_sequence: {len(paths)} inputs but {len(outputs)} outputs")
    reader, options = wardtone._reader(part, layer, options)
    writing, options = wardtone._taken(options, wardtone._OUTPUT_NAMES)
    gaze = None
    if fixation_file is not None:
        gaze = (wardtone._wardtone._read_gaze_track(str(fixation_file), wardtone._settings(options)),
                str(fixation_file))
    frame = dask.delayed(_frame_statistics, pure=True)
    numbers = list(range(len(paths))) if numbers is None else [int(number) for number in numbers]
    if len(numbers) != len(paths):
        raise ValueError(f"tone_map_sequence: {len(paths)} inputs but {len(numbers)} frame numbers")
    lines = [frame(path, number, options, reader, gaze) for number, path in zip(numbers, paths)]
    plan = dask.delayed(_plan, pure=True)(lines, temporal, fps, adapt_rate, initial_adaptation)
    apply = dask.delayed(_apply_frame, pure=True)
    reports = [apply(path, output, options, reader, writing, plan, gaze) for path, output in zip(paths, outputs)]
    if client is not None:
        return client.gather(client.compute(reports))
    return list(dask.compute(*reports))
