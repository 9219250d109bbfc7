# SPDX-License-Identifier: MIT
from dataclasses import dataclass
from os import PathLike
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt
from typing_extensions import TypedDict, Unpack  # for type checkers only: stubs are never imported

_Path = Union[str, PathLike[str]]
_Image = npt.ArrayLike

# The keyword options under the command line's names ("_" for "-"); a value
# may also be given as the command line's text.
class _Settings(TypedDict, total=False):
    display: str
    icc: _Path
    intent: str
    ldmax: float
    lda: float
    adapt: Union[str, float]
    region: Union[str, Sequence[int]]
    fixation: Union[str, Sequence[Sequence[float]]]
    fovea: float
    fov: Union[str, float, Sequence[float]]
    exclude_above: float
    scale: float
    calibrate: str
    encode: str
    bits: int
    clip: str
    method: str
    ceiling: str
    ldmin: float
    glare: bool
    fixation_weight: float
    mesopic_colour: bool
    acuity: bool
    human: bool

class _ReaderOptions(TypedDict, total=False):
    memory_budget: int
    max_pixels: int
    view: str
    units: str
    crop: Union[str, Sequence[int]]
    downsample: int
    resize: str

class _PathOptions(_Settings, _ReaderOptions, total=False): ...

class _ConvertOptions(_PathOptions, total=False):
    png_level: int
    quality: int
    avif_quality: int
    avif_speed: int
    jxl_quality: int
    jxl_effort: int
    range: Union[str, Sequence[float]]
    contours: int
    steps: int
    fc_scale: str
    legend: str
    legend_height: int
    legend_width: int
    viewer_size: Union[int, str]

@dataclass(frozen=True)
class Info:
    width: int
    height: int
    format: str
    units: str
    primaries: tuple[float, float, float, float, float, float, float, float]
    view: str
    exposure: float
    software: str
    warnings: tuple[str, ...] = ...

class Mapping:
    @property
    def lwa(self) -> float: ...
    @property
    def m(self) -> float: ...
    @property
    def n(self) -> float: ...
    @property
    def ldmax(self) -> float: ...
    @property
    def lda(self) -> float: ...
    @property
    def method(self) -> str: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def description(self) -> str: ...
    def to_dict(self) -> dict[str, Any]: ...

class Statistics:
    @classmethod
    def of(cls, block: _Image, *, offset: tuple[int, int] = ..., shape: Optional[tuple[int, int]] = ...,
           **options: Unpack[_Settings]) -> Statistics: ...
    def merge(self, other: Statistics) -> Statistics: ...
    @property
    def needs_second_pass(self) -> bool: ...
    def second_pass_of(self, block: _Image, *, offset: tuple[int, int] = ...) -> Statistics: ...
    @property
    def pixels(self) -> int: ...

def read(path: _Path, *, layer: Optional[str] = ..., part: Union[str, int, None] = ...,
         **reader_options: Unpack[_ReaderOptions]) -> tuple[npt.NDArray[np.float32], Info]: ...
def analyse(image_or_path: Union[_Path, _Image], *, part: Union[str, int, None] = ..., layer: Optional[str] = ...,
            primaries: Optional[Sequence[float]] = ..., **options: Unpack[_PathOptions]) -> Mapping: ...
def apply(mapping: Mapping, image: _Image, *, encode: Optional[str] = ..., bits: Optional[int] = ...,
          clip: Optional[str] = ..., primaries: Optional[Sequence[float]] = ...) -> npt.NDArray[Any]: ...
def tone_map(image_or_path: Union[_Path, _Image], *, part: Union[str, int, None] = ..., layer: Optional[str] = ...,
             primaries: Optional[Sequence[float]] = ...,
             **options: Unpack[_PathOptions]) -> npt.NDArray[Any]: ...
def convert(input: _Path, output: _Path, *, format: Optional[str] = ..., part: Union[str, int, None] = ...,
            layer: Optional[str] = ...,
            report: Optional[_Path] = ..., visibility: Optional[_Path] = ..., falsecolor: Optional[_Path] = ...,
            html: Optional[_Path] = ..., viewer: Optional[_Path] = ...,
            **options: Unpack[_ConvertOptions]) -> dict[str, Any]: ...
def mapping_from(statistics: Statistics, **options: Unpack[_Settings]) -> Mapping: ...
