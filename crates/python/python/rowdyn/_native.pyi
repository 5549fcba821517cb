"""Type stubs of the native module ``rowdyn._native`` (Rust, pyo3).

Use the documented API in ``rowdyn`` (``rowdyn/__init__.py``); these are the
functions it calls.
"""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

__version__: str

_Path = Union[str, PathLike[str]]
_Json = Dict[str, Any]
_Swept = Tuple[_Json, Dict[str, np.ndarray], List[str]]

class Session:
    @staticmethod
    def load(path: _Path, piece: Optional[int] = None, drop_bad_strokes: bool = False) -> Session: ...
    @property
    def is_export(self) -> bool: ...
    @property
    def name(self) -> str: ...
    @property
    def path(self) -> str: ...
    @property
    def data_path(self) -> str: ...
    @property
    def crew(self) -> _Json: ...
    @property
    def constants(self) -> _Json: ...
    @property
    def sample_rate_hz(self) -> float: ...
    @property
    def rows(self) -> int: ...
    @property
    def time_s(self) -> np.ndarray: ...
    @property
    def channels(self) -> List[str]: ...
    def channel(self, name: str) -> np.ndarray: ...
    def analyze(
        self,
        variant: str = "measured",
        correction: Optional[Sequence[Tuple[int, float, float]]] = None,
        correction_profile: str = "Constant",
        slip_threshold_n: Optional[float] = None,
    ) -> Tuple[_Json, Dict[str, Any]]: ...
    def coach(self, slip_threshold_n: Optional[float] = None) -> _Json: ...

def calibrate(
    sessions: Sequence[Session],
    objective: str = "balanced",
    variant: str = "measured",
    bootstrap: int = 1000,
    seed: int = 0,
    smart_compensation: bool = False,
) -> _Json: ...
def sweep_file(path: _Path, threads: Optional[int] = None, refine: bool = False) -> _Swept: ...
def sweep_session(
    session: Session,
    axes: Sequence[Tuple[str, Sequence[float]]],
    mode: Optional[str] = None,
    calibrate: bool = True,
    thesis_5_3: bool = False,
    blade_law: str = "Pope",
    max_configurations: Optional[int] = None,
    threads: Optional[int] = None,
    refine: bool = False,
) -> _Swept: ...
def synth(crew: _Path, out: _Path, format: str = "csv", gates_only: bool = False) -> Tuple[Session, _Json, str]: ...
