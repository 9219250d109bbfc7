# SPDX-License-Identifier: MIT
"""wardtone over Dask: pictures larger than one machine, and sequences of
pictures spread over a cluster. Every step is a call into the library; this
module only lays the calls out as Dask tasks."""

from __future__ import annotations

import itertools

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


# The sequence, in three stages. The plan stage is where a temporal
# adaptation model (METHOD.md §5) slots in: it sees every frame's statistics
# in order and returns each frame's mapping. Until the sequence issue gives
# the library one, each frame keeps its own mapping ("none").

def _frame_statistics(path, options):
    """Stage 1, one task per frame, in parallel: the frame's mapping, which
    carries its statistics (to_dict()'s lum_mean, lum_logmean, ...)."""
    return wardtone.analyse(path, **options).to_dict()


def _plan(frame_statistics, temporal):
    """Stage 2, one task over all frames in order: the settings of each
    frame's mapping. With temporal model "none" each frame is mapped with
    its own statistics, so its settings stay as given."""
    if temporal != "none":
        raise ValueError(f"temporal: only 'none' is available until the library has a temporal model, not '{temporal}'")
    return [{} for _ in frame_statistics]


def _apply_frame(path, output, options, planned):
    """Stage 3, one task per frame, in parallel: the command line's
    conversion of the frame with its planned mapping."""
    return wardtone.convert(path, output, **dict(options, **planned))


def tone_map_sequence(paths, outputs, client=None, *, temporal="none", **options):
    """Tone-maps the frames ``paths`` into ``outputs`` as Dask tasks in three
    stages: statistics of every frame in parallel, one plan step that turns
    them, in frame order, into each frame's mapping, and the conversion of
    every frame in parallel. Returns the frames' reports (dicts), in order.

    ``client`` is a dask.distributed Client (None: the current scheduler).
    ``temporal`` names the adaptation model of the plan step; today only
    "none" (each frame its own mapping, as the command line maps it). The
    plan step is where the sequence issue's models (METHOD.md §5) will go.
    The outputs are byte for byte those of ``wardtone FRAME -o OUTPUT``
    with the same options."""
    paths = [str(path) for path in paths]
    outputs = [str(output) for output in outputs]
    if len(paths) != len(outputs):
        raise ValueError(f"tone_map_sequence: {len(paths)} inputs but {len(outputs)} outputs")
    frame = dask.delayed(_frame_statistics, pure=True)
    stats = [frame(path, options) for path in paths]
    plan = dask.delayed(_plan, pure=True, nout=len(paths))(stats, temporal)
    apply = dask.delayed(_apply_frame, pure=True)
    reports = [apply(path, output, options, plan[i]) for i, (path, output) in enumerate(zip(paths, outputs))]
    if client is not None:
        return client.gather(client.compute(reports))
    return list(dask.compute(*reports))
