"""Type stubs of the exodyn package."""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._exodyn import (
    Anfis as Anfis,
    ExodynDataError as ExodynDataError,
    ExodynError as ExodynError,
    ExodynUsageError as ExodynUsageError,
    Model as Model,
    Optimization as Optimization,
    Surfaces as Surfaces,
    Trial as Trial,
    __version__ as __version__,
    anfis_fit as anfis_fit,
    linkage_solve as linkage_solve,
    optimize as optimize,
    read_c3d as read_c3d,
    rsm_fit as rsm_fit,
)

_Path = Union[str, PathLike]

class Table:
    name: str
    time: NDArray[np.float64]
    data: NDArray[np.float64]
    columns: List[str]
    in_degrees: bool
    header: Dict[str, str]
    def __init__(self, d: Dict[str, Any]) -> None: ...
    def __getitem__(self, column: str) -> NDArray[np.float64]: ...
    def __contains__(self, column: object) -> bool: ...
    def __len__(self) -> int: ...
    def to_dict(self) -> Dict[str, NDArray[np.float64]]: ...

def read_sto(path: _Path) -> Table: ...
def write_sto(path: _Path, table: Optional[Table] = ..., *, time: Optional[ArrayLike] = ...,
              data: Optional[ArrayLike] = ..., columns: Optional[Sequence[str]] = ...,
              name: str = ..., in_degrees: bool = ..., force: bool = ...) -> None: ...
def analyze(trial: Union[_Path, Trial], mass: float, height: float, model: str = ...,
            **options: Any) -> Dict[str, Any]: ...
def id(model: _Path, coordinates: _Path, external_loads: Optional[_Path] = ...,
       **options: Any) -> Table: ...
def ik(model: _Path, trial: Union[_Path, Trial], setup: Optional[_Path] = ...,
       **options: Any) -> Table: ...
