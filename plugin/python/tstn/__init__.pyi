# Type hints for tstn (docs/python.md). Arrays are numpy; vertices float64 or float32, faces any
# integer type. Paths may be str or os.PathLike.
import os
from typing import Any, Callable, Dict, List, Optional, Sequence as Seq, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

__version__: str

Path = Union[str, os.PathLike]
Array = npt.ArrayLike
MeshLike = Union["Mesh", Path, np.ndarray]          # a [V, 3] array borrows the other argument's faces
SequenceLike = Union["Sequence", Path, np.ndarray]  # a [T, V, 3] array borrows the identity's faces
Progress = Optional[Callable[[int, int], None]]     # (done, total)
BodyLike = Union["Body", str, None]                  # a Body, a description ("procedural:1000"), or the default

class Error(Exception):
    """An error a caller can fix: what is wrong, where, and what to do."""
    reason: str
    file: Optional[str]
    line: Optional[int]
    frame: Optional[int]
    hint: str

class InvalidInput(Error, ValueError):
    """The input (a file, an array, an argument) is malformed or inconsistent."""

class IoError(Error, OSError):
    """A file could not be opened, read or written."""

class ModelError(Error):
    """A body model or network checkpoint is missing, corrupt or does not match the data."""

class Mesh:
    """A triangle mesh: vertices [V, 3] float64 (metres), faces [F, 3] int32."""
    def __init__(self, vertices: Array, faces: Optional[Array] = None) -> None: ...
    @property
    def vertices(self) -> npt.NDArray[np.float64]:
        """A writable view of the mesh's buffer (no copy)."""
    @vertices.setter
    def vertices(self, value: Array) -> None: ...
    @property
    def faces(self) -> npt.NDArray[np.int32]:
        """A read-only view (no copy)."""
    @property
    def num_vertices(self) -> int: ...
    @property
    def num_faces(self) -> int: ...

class Sequence:
    """T frames of vertex positions over one face array, at a frame rate."""
    fps: float
    def __init__(self, vertices: Array, faces: Optional[Array] = None, fps: float = 30.0) -> None: ...
    @property
    def vertices(self) -> npt.NDArray[np.float64]:
        """[T, V, 3]: a new array (the frames are stored apart)."""
    @property
    def faces(self) -> npt.NDArray[np.int32]: ...
    @property
    def num_frames(self) -> int: ...
    @property
    def num_vertices(self) -> int: ...
    def __len__(self) -> int: ...
    def __getitem__(self, t: int) -> npt.NDArray[np.float64]:
        """Frame t [V, 3], a writable view (no copy)."""
    def mesh(self, t: int) -> Mesh:
        """Frame t as a Mesh (a copy)."""

class Body:
    """A body model: "procedural[:VERTICES]", "makehuman:FOLDER" or "smpl:FILE.npz"."""
    spec: str
    decimate: int
    def __init__(self, spec: str = "procedural:1000", decimate: int = 0) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def num_vertices(self) -> int: ...
    @property
    def faces(self) -> npt.NDArray[np.int32]: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def parents(self) -> List[int]: ...
    @property
    def shape_parameter_names(self) -> List[str]: ...
    @property
    def part_labels(self) -> List[int]: ...
    def rest(self, beta: Optional[Array] = None) -> Mesh: ...
    def joints(self, beta: Optional[Array] = None) -> npt.NDArray[np.float64]: ...
    def pose(self, rotations: Array, translation: Optional[Array] = None, beta: Optional[Array] = None) -> Mesh:
        """rotations [J, 3] axis-angle or [J, 4] quaternions (w, x, y, z), relative to the rest, in the parent's frame."""

class MethodInfo(TypedDict):
    name: str
    summary: str
    is_network: bool
    has_default_model: bool
    needs_body_parts: bool
    needs_source_rest: bool
    needs_rest_identity: bool
    in_default_table: bool
    is_yardstick: bool

class FrameSeries(TypedDict):
    mean: float
    max: float
    worst_frame: int
    per_frame: npt.NDArray[np.float64]

class Comparison(TypedDict):
    within: Optional[bool]  # None when no tolerance was given
    exceeded: List[str]
    frames: int
    vertices_a: int
    vertices_b: int
    corresponding: bool
    hausdorff: float
    hausdorff_frame: int
    rmsd: float
    rmsd_mean: float
    rmsd_frame: int
    edge_error: float
    edge_frame: int
    summary: str

class FitResult(TypedDict):
    fitted: Mesh
    rest: Mesh
    body_fit: Mesh
    beta: npt.NDArray[np.float64]
    residual: npt.NDArray[np.float64]
    report: Dict[str, Any]

def read_mesh(path: Path, group: str = "", allow_point_cloud: bool = False) -> Mesh: ...
def write_mesh(path: Path, mesh: MeshLike, ply: str = "binary") -> None: ...
def read_sequence(source: Path, fps: float = 30.0) -> Sequence: ...
def write_sequence(target: Path, sequence: Sequence, frame_pattern: str = "frame_%04d.ply") -> List[str]: ...
def load_motion(source: Path, body: BodyLike = None, beta: Optional[Array] = None, *, fps: float = 30.0,
                seconds: float = 2.0, speed: float = 1.0, max_frames: int = 0, first_frame: int = 0,
                keep_reference_frame: bool = False, joint_map: Optional[str] = None,
                bvh_unit: float = 0.0) -> Sequence: ...
def methods() -> List[MethodInfo]: ...
def transfer(identity: MeshLike, motion: SequenceLike, method: str = "dt", *, body: Union[Body, str, None] = None,
             source_rest: Optional[MeshLike] = None, source_beta: Optional[Array] = None, model: str = "",
             device: str = "cpu", stride: int = 0, smoothing: Optional[float] = None, per_frame_rest: bool = False,
             estimate_rest: bool = False, threads: int = 0, decimate: int = 0, seconds: float = 3.0, frames: int = 0, fps: float = 30.0,
             keep_reference_frame: bool = False, joint_map: Optional[str] = None, bvh_unit: float = 0.0,
             progress: Progress = None) -> Sequence: ...
def fit(scan: Union[Path, Mesh, np.ndarray], body: BodyLike = None, *, normals: Optional[Array] = None,
        up: Union[str, Array] = "auto", refine: bool = True, partial_scan: bool = False, scale: float = 1.0,
        progress: Progress = None) -> FitResult: ...
def rmsd(a: Union[MeshLike, SequenceLike], b: Union[MeshLike, SequenceLike]) -> Union[float, FrameSeries]: ...
def vertex_hausdorff(a: Union[MeshLike, SequenceLike], b: Union[MeshLike, SequenceLike]) -> Dict[str, Any]: ...
def surface_hausdorff(a: MeshLike, b: MeshLike, error_bound: float = 1e-4) -> Dict[str, float]: ...
def velocity_error(truth: SequenceLike, prediction: SequenceLike, still_threshold: float = 1e-4) -> Dict[str, Any]: ...
def edge_error(reference: MeshLike, prediction: Union[MeshLike, SequenceLike]) -> Dict[str, Any]: ...
def contact_score(truth: SequenceLike, prediction: SequenceLike, body: BodyLike, epsilon: float = 0.01,
                  max_depth: float = 0.03) -> Dict[str, Any]: ...
def compare(a: Union[MeshLike, SequenceLike], b: Union[MeshLike, SequenceLike], *,
            max_hausdorff: Optional[float] = None, max_rmsd: Optional[float] = None,
            max_edge_error: Optional[float] = None) -> Comparison: ...
def evaluate(dataset: Path, methods: Union[str, Seq[str], None] = None, *,
             splits: Union[str, Seq[str]] = ("train", "val"), pairs: int = 6, frames: int = 0, seed: int = 1,
             contacts: bool = True, heat_maps: Optional[Path] = None, heat_map_triples: int = 1,
             heat_max: float = 0.05, title: str = "Table 1: shape and motion transfer", device: str = "cpu",
             stride: int = 0, smoothing: Optional[float] = 0.0, per_frame_rest: bool = False,
             estimate_rest: bool = False, threads: int = 0,
             progress: Progress = None, dataframe: bool = False) -> Any:
    """The table as a dict; raises Error (with .table) when a column failed."""
