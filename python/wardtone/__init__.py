# SPDX-License-Identifier: MIT
"""Ward's contrast-based tone mapping of absolute-luminance HDR pictures.

Arrays are H×W×3 RGB values in cd/m² (sRGB/Rec. 709 primaries unless
``primaries=`` says otherwise). Options take the command line's names with
``_`` for ``-`` (``exclude_above=17900`` is ``--exclude-above 17900``) and
are parsed by the library exactly as the command line parses them, so a
bad value raises ``ValueError`` with the command line's message. Files that
cannot be read raise ``OSError``.

C-contiguous float32 and float64 arrays are read in place; any other array
is converted once. The GIL is released while pixels are processed.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

from . import _wardtone
from ._wardtone import Mapping

__all__ = ["Info", "Mapping", "Statistics", "analyse", "apply", "convert", "mapping_from", "read", "tone_map"]


# The keywords that say how a file is read (--part, --layer, --memory-budget,
# --max-pixels, --view, --units, --crop, --downsample, --resize) and those of
# the writers (--png-level, --quality, ...) and the false-colour picture
# (--range, --contours, ...): every other keyword is a setting
# of the mapping.
_READER_NAMES = frozenset(_wardtone._reader_names())
_OUTPUT_NAMES = frozenset(_wardtone._output_names())


def _taken(options: dict, names) -> tuple[dict, dict]:
    """The options whose command-line names are among ``names`` as that
    option's text, and the others as they were."""
    taken = {name.replace("_", "-"): _option_text(value) for name, value in options.items()
             if value is not None and name.replace("_", "-") in names}
    rest = {name: value for name, value in options.items() if name.replace("_", "-") not in names}
    return taken, rest


def _reader(part, layer, options=None) -> tuple[dict, dict]:
    """How a file is read: --part and --layer (which picture of it) and the
    reader's options among ``options``; and the options left."""
    reader, rest = _taken(dict(options or {}, part=part, layer=layer), _READER_NAMES)
    return reader, rest

def _option_text(value) -> str:
    """A keyword's value as the command line's text: tuples join with ','
    (region, fov), lists of points with ';' (fixation)."""
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple)):
        if value and all(isinstance(item, (list, tuple)) for item in value):
            return ";".join(_option_text(item) for item in value)
        return ",".join(_option_text(item) for item in value)
    return repr(value) if isinstance(value, float) else str(value)


def _settings(options: dict) -> list[tuple[str, str]]:
    return [(name.replace("_", "-"), _option_text(value)) for name, value in options.items() if value is not None]


def _primaries(primaries):
    return None if primaries is None else [float(value) for value in primaries]


@dataclass(frozen=True)
class Info:
    """What a file says about its picture."""

    width: int
    height: int
    format: str
    units: str  #: "absolute" (cd/m²) or "relative" (needs scale=)
    primaries: tuple  #: red, green, blue, white chromaticities: (xr, yr, xg, yg, xb, yb, xw, yw)
    view: str  #: Radiance VIEW options, "" when none
    exposure: float
    software: str
    warnings: tuple = field(default=())


def read(path, *, layer=None, part=None, **reader_options):
    """Reads an HDR picture: ``(pixels, info)``, pixels a float32 H×W×3 array
    in cd/m² (relative units times 1 when ``info.units == "relative"``) in
    the file's primaries (``info.primaries``; pass them as ``primaries=`` to
    analyse an array in them). ``layer`` reads an OpenEXR layer's NAME.R,
    NAME.G, NAME.B (Blender's "ViewLayer.Combined"), ``part`` a part of a
    multi-part file, by name or index. ``reader_options`` are the command
    line's for reading: memory_budget (MiB), max_pixels, view, units,
    crop, downsample, resize."""
    reader, rest = _reader(part, layer, reader_options)
    if rest:
        raise TypeError(f"read() takes no option {', '.join(sorted(rest))}")
    pixels, info = _wardtone._read(str(path), reader)
    info["primaries"] = tuple(info["primaries"])
    info["warnings"] = tuple(info["warnings"])
    return pixels, Info(**info)


def analyse(image_or_path, *, part=None, layer=None, primaries=None, **options) -> Mapping:
    """The mapping of a picture (a path or an array): ``lwa``, ``m``, ``n``,
    ``to_dict()``. Options as the command line's: ldmax, lda, adapt, region,
    fixation, fovea, fov, exclude_above, scale, calibrate, method, encode,
    bits, clip (and the rest of settings' names); for a path also
    read()'s."""
    if isinstance(image_or_path, (str, bytes)) or hasattr(image_or_path, "__fspath__"):
        reader, options = _reader(part, layer, options)
        return _wardtone._analyse_path(str(image_or_path), _settings(options), reader)
    return _wardtone._analyse_array(image_or_path, _settings(options), _primaries(primaries))


def apply(mapping: Mapping, image, *, encode=None, bits=None, clip=None, primaries=None):
    """The display image of ``image`` under ``mapping``: uint8 (bits 8) or
    uint16 (bits 16) codes in the mapping's encoding, or with ``bits=32``
    float32 linear display values (1 = Ldmax, unclipped, as the OpenEXR
    output holds). ``encode``, ``bits`` and ``clip`` override the mapping's."""
    return _wardtone._apply(mapping, image, encode, None if bits is None else int(bits), clip, _primaries(primaries))


def tone_map(image_or_path, *, part=None, layer=None, primaries=None, **options):
    """analyse() then apply(): the display image of a path or an array. For
    a path the result holds the same codes as the command line's output."""
    bits = options.get("bits")
    if bits is not None and int(bits) == 32:
        options = dict(options, bits=None)
    bits = None if bits is None else int(bits)
    if isinstance(image_or_path, (str, bytes)) or hasattr(image_or_path, "__fspath__"):
        reader, options = _reader(part, layer, options)
        return _wardtone._tone_map_path(str(image_or_path), _settings(options), reader, bits)
    return _wardtone._tone_map_array(image_or_path, _settings(options), _primaries(primaries), bits)


def convert(input, output, *, format=None, part=None, layer=None, report=None, visibility=None, falsecolor=None,
            html=None, viewer=None, **options) -> dict:
    """The command line's conversion: reads ``input``, writes ``output`` (its
    extension or ``format`` picks the format) and the extras asked for;
    returns the report as a dict (also written to ``report`` when given).
    Options as analyse()'s and read()'s, the writers' (png_level,
    quality, avif_quality, avif_speed, jxl_quality, jxl_effort) and the
    false-colour picture's (range, contours, steps, fc_scale, legend,
    legend_height, legend_width) and the viewer page's (viewer_size)."""
    extras = {name: str(path) for name, path in
              (("report", report), ("visibility", visibility), ("falsecolor", falsecolor), ("html", html),
               ("viewer", viewer))
              if path is not None}
    reader, options = _reader(part, layer, options)
    outputs, options = _taken(options, _OUTPUT_NAMES)
    text = _wardtone._convert(str(input), str(output), _settings(options), format or "", reader, extras, None, None,
                              outputs)
    return json.loads(text)


class Statistics:
    """A picture's statistics gathered block by block and merged: exact and
    order-independent (the same bits whichever way blocks are grouped). When
    every block spans whole rows the mapping equals analyse()'s of the whole
    picture, bit for bit. Pickles, so it travels between Dask workers."""

    __slots__ = ("_native",)

    def __init__(self, native):
        self._native = native

    @classmethod
    def of(cls, block, *, offset=(0, 0), shape=None, **options) -> "Statistics":
        """The statistics of ``block`` (H×W×3, cd/m²), whose top-left pixel is
        ``offset`` = (row, column) of a picture of ``shape`` = (height, width)
        (the block's own when not given). Options as analyse()'s; calibrate,
        several fixation points and method="ferwerda" need the whole picture
        and raise ValueError. adapt="median" takes a second pass: see
        second_pass_of()."""
        height, width = (0, 0) if shape is None else (int(shape[0]), int(shape[1]))
        return cls(_wardtone._statistics_of(block, int(offset[0]), int(offset[1]), height, width, _settings(options)))

    @property
    def needs_second_pass(self) -> bool:
        """True for adapt="median" until the second pass: mapping_from()
        needs the second pass's statistics then."""
        return self._native.needs_second_pass

    def second_pass_of(self, block, *, offset=(0, 0)) -> "Statistics":
        """The second pass (adapt="median") over ``block``, framed by these
        statistics, which hold the whole picture's first pass merged. The
        second passes of the same blocks merge as the first ones do."""
        return Statistics(self._native.second_pass_of(block, int(offset[0]), int(offset[1])))

    def merge(self, other: "Statistics") -> "Statistics":
        """The statistics of both (a new value; neither changes)."""
        return Statistics(self._native.merge(other._native))

    @property
    def pixels(self) -> int:
        """How many pixels the merged blocks hold (of the first pass)."""
        return self._native.pixels

    def __reduce__(self):
        height, width = self._native._size
        return (_from_state, (height, width, self._native._options, self._native._to_bytes()))


def _from_state(height, width, options, state):
    return Statistics(_wardtone.Statistics._from_bytes(height, width, options, state))


def mapping_from(statistics: Statistics, **options) -> Mapping:
    """The mapping of the merged statistics of a whole picture. Options, when
    given, must be those the statistics were gathered with."""
    if options and _settings(options) != statistics._native._options:
        raise ValueError("mapping_from: the options differ from those the statistics were gathered with")
    return _wardtone._mapping_from(statistics._native)


def _mapping_reduce(mapping: Mapping):
    statistics = mapping._statistics
    if statistics is None:
        raise TypeError("a Mapping from analyse() does not pickle; make it with mapping_from(Statistics) to send it")
    height, width = statistics._size
    return (_mapping_from_state, (height, width, statistics._options, statistics._to_bytes()))


def _mapping_from_state(height, width, options, state):
    return _wardtone._mapping_from(_wardtone.Statistics._from_bytes(height, width, options, state))


Mapping.__reduce__ = _mapping_reduce

# The report's keys that describe a run, not its mapping.
_RUN_KEYS = ("software", "input", "output", "output_format", "clipped_pixels", "clipped_fraction", "seconds")


def _mapping_to_dict(mapping: Mapping) -> dict:
    """The mapping's figures under the JSON report's names (Lwa, Ldmax, Lda,
    m, n, method, adapt, lum_mean, warnings, ...; README "Report")."""
    return {key: value for key, value in json.loads(mapping._report()).items() if key not in _RUN_KEYS}


Mapping.to_dict = _mapping_to_dict
