# SPDX-License-Identifier: MIT
from os import PathLike
from typing import Any, Optional, Sequence, Union

import dask.array
from dask.delayed import Delayed
from typing_extensions import Unpack

from wardtone import _ConvertOptions, _Settings

_Path = Union[str, PathLike[str]]

def statistics(darr: dask.array.Array, **options: Unpack[_Settings]) -> Delayed: ...
def tone_map(darr: dask.array.Array, **options: Unpack[_Settings]) -> dask.array.Array: ...
def tone_map_sequence(paths: Sequence[_Path], outputs: Sequence[_Path], client: Optional[Any] = ..., *,
                      temporal: str = ..., fps: Optional[float] = ..., adapt_rate: Optional[tuple[float, float]] = ...,
                      initial_adaptation: Optional[float] = ..., fixation_file: Optional[_Path] = ...,
                      numbers: Optional[Sequence[int]] = ...,
                      part: Optional[str] = ..., layer: Optional[str] = ...,
                      **options: Unpack[_ConvertOptions]) -> list[dict[str, Any]]: ...
