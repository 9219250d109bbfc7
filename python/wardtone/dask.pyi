# SPDX-License-Identifier: MIT
from os import PathLike
from typing import Any, Optional, Sequence, Union

import dask.array
from dask.delayed import Delayed

_Path = Union[str, PathLike[str]]

def statistics(darr: dask.array.Array, **options: Any) -> Delayed: ...
def tone_map(darr: dask.array.Array, **options: Any) -> dask.array.Array: ...
def tone_map_sequence(paths: Sequence[_Path], outputs: Sequence[_Path], client: Optional[Any] = ..., *,
                      temporal: str = ..., fps: Optional[float] = ..., adapt_rate: Optional[tuple[float, float]] = ...,
                      initial_adaptation: Optional[float] = ..., fixation_file: Optional[_Path] = ...,
                      part: Optional[str] = ..., layer: Optional[str] = ...,
                      **options: Any) -> list[dict[str, Any]]: ...
