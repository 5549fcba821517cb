"""Type stubs of the native module ``rowdyn._native`` (Rust, pyo3).

Use the documented API in ``rowdyn`` (``rowdyn/__init__.py``); these are the
functions it calls.
"""

from os import PathLike
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

_Path = Union[str, PathLike[str]]
_Json = Dict[str, Any]
_Swept = Tuple[_Json, Dict[str, Any], List[str]]
_Progress = Optional[Callable[[int, int], Any]]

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
    def source(self) -> str: ...
    @property
    def piece(self) -> Optional[int]: ...
    @property
    def drop_bad_strokes(self) -> bool: ...
    @property
    def assumed(self) -> List[_Json]: ...
    @property
    def crew(self) -> _Json: ...
    @property
    def constants(self) -> _Json: ...
    @property
    def sample_rate_hz(self) -> float: ...
    @property
    def rows(self) -> int: ...
    @property
    def time_s(self) -> npt.NDArray[np.float64]: ...
    @property
    def channels(self) -> List[str]: ...
    def channel(self, name: str) -> npt.NDArray[np.float64]: ...
    def analyze(
        self,
        variant: str = "measured",
        correction: Optional[Sequence[Tuple[int, float, float]]] = None,
        correction_profile: str = "Constant",
        slip_threshold_n: Optional[float] = None,
    ) -> Tuple[_Json, Dict[str, Any], str]: ...
    def coach(self, slip_threshold_n: Optional[float] = None) -> _Json: ...
    def strokes(self, calibrate: bool = False, segments: bool = False, slip_threshold_n: Optional[float] = None) -> _Json: ...
    def segments(self, variant: str = "measured", slip_threshold_n: Optional[float] = None) -> _Json: ...
    def fit_params(self, objective: str = "balanced") -> _Json: ...

def calibrate(
    sessions: Sequence[Session],
    objective: str = "balanced",
    variant: str = "measured",
    bootstrap: int = 1000,
    seed: int = 0,
    smart_compensation: bool = False,
    max_resamples: Optional[int] = None,
    progress: _Progress = None,
) -> _Json: ...
def match_sessions(sessions: Sequence[_Path], class_: Optional[str] = None, top: int = 5) -> _Json: ...
def sweep_file(
    path: _Path,
    threads: Optional[int] = None,
    refine: bool = False,
    max_threads: Optional[int] = None,
    max_table_bytes: Optional[int] = None,
    progress: _Progress = None,
) -> _Swept: ...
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
    max_threads: Optional[int] = None,
    max_table_bytes: Optional[int] = None,
    progress: _Progress = None,
) -> _Swept: ...
def synth(crew: _Path, out: _Path, format: str = "csv", gates_only: bool = False) -> Tuple[Session, _Json, str]: ...
def limits() -> Tuple[int, int, int, int]: ...
def lineup(
    sessions: Sequence[_Path],
    squads: Sequence[_Path],
    class_: str,
    rate_spm: Optional[float] = None,
    fixed: Sequence[Tuple[int, str]] = ...,
    keep_timing: bool = False,
    max_rate_difference_spm: float = 4.0,
    own_rigging: bool = False,
    top: int = 5,
    progress: _Progress = None,
) -> Tuple[_Json, List[str]]: ...
def optimise(
    path: Optional[_Path] = None,
    session: Optional[Session] = None,
    axes: Sequence[Tuple[str, Sequence[float]]] = ...,
    mode: Optional[str] = None,
    calibrate: bool = True,
    thesis_5_3: bool = False,
    blade_law: str = "Pope",
    max_configurations: Optional[int] = None,
    threads: Optional[int] = None,
    max_threads: Optional[int] = None,
    progress: _Progress = None,
) -> _Json: ...
