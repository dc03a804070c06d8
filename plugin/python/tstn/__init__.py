"""tstn in Python: shape transfer, body models, metrics and scan fitting on numpy arrays.

Meshes are tstn.Mesh (vertices [V, 3] float64 metres, faces [F, 3] int32), sequences tstn.Sequence
(frames [T, V, 3] over one face array). Arrays passed in may be float32 or float64; arrays handed
out are views of tstn's own buffers where the layout allows (docs/python.md).

Importing tstn does not load libtorch: the network methods ("tstn", "npt") load it the first time
one is used.
"""

import json as _json

# numpy is imported on the first array handed out (by pybind11), not here: it costs five times what
# the rest of the import does. Only whether it is there is checked, so that its absence is said now.
if __import__("importlib.util").util.find_spec("numpy") is None:
    raise ImportError("tstn needs numpy for this Python (" + __import__("sys").executable + "): "
                      "apt install python3-numpy, or use /usr/bin/python3, for which it was built")

from . import _core
from ._core import (Body, Error, InvalidInput, IoError, Mesh, ModelError, Sequence, __version__, compare,
                    contact_score, edge_error, fit, load_motion, read_mesh, read_sequence, rmsd,
                    surface_hausdorff, velocity_error, vertex_hausdorff, write_mesh, write_sequence)

__all__ = ["Body", "Error", "InvalidInput", "IoError", "Mesh", "ModelError", "Sequence", "__version__",
           "compare", "contact_score", "edge_error", "evaluate", "fit", "load_motion", "methods", "read_mesh",
           "read_sequence", "rmsd", "surface_hausdorff", "transfer", "velocity_error", "vertex_hausdorff",
           "write_mesh", "write_sequence"]


# Installed as PREFIX/lib/python3.X/dist-packages/tstn, the shipped models are in PREFIX/share/tstn/models,
# which tstn's own lookup (beside its executable, here python3) does not find.
_INSTALLED_MODELS = str(__import__("pathlib").Path(__file__).resolve().parents[4] / "share" / "tstn" / "models")
_core.add_model_folder(_INSTALLED_MODELS)


def _load_network():
    from . import _network as module  # loads libtorch
    if _INSTALLED_MODELS not in module.model_folders():
        module.add_model_folder(_INSTALLED_MODELS)
    return module


def methods():
    """Every registered method and its metadata (name, summary, is_network, ...), in registry order."""
    return _core.methods()


def _backend(method):
    for info in _core.methods():
        if info["name"] == method and info["is_network"]:
            return _load_network()
    return _core  # an unknown name is refused there, listing the known ones


def transfer(identity, motion, method="dt", **options):
    """The identity's shape performing the motion, by a registered method; returns a tstn.Sequence.

    identity: a tstn.Mesh, a mesh file, or a [V, 3] array (with the motion's faces). dt and cpst
    want it at rest; the networks take any pose.
    motion: a tstn.Sequence, a [T, V, 3] array (with the identity's faces), a sequence on disk, or
    a clip, random:SEED, .bvh or AMASS .npz posed on `body` with shape `source_beta`.
    A motion given by name is made as `tstn transfer` makes it: seconds=3.0 for a clip, frames=0
    (all), fps=30, keep_reference_frame=False; fps is also the rate of an array motion.
    Options (keywords): body (a tstn.Body or a description), source_rest, source_beta, model,
    device, stride, smoothing, per_frame_rest, estimate_rest, threads, decimate, and progress
    (called with the frames or windows done and in all). A network trained on the source's true
    rest takes source_rest, or the body's for a motion posed here, and fits it otherwise or with
    estimate_rest=True. The GIL is released while it runs; Ctrl-C stops it with KeyboardInterrupt.
    """
    return _backend(method).transfer(identity, motion, method, **options)


def evaluate(dataset, methods=None, *, splits=("train", "val"), pairs=6, frames=0, seed=1, contacts=True,
             heat_maps=None, heat_map_triples=1, heat_max=0.05, title="Table 1: shape and motion transfer",
             device="cpu", stride=0, smoothing=0.0, per_frame_rest=False, estimate_rest=False, threads=0,
             progress=None, dataframe=False):
    """Table 1 of the evaluation protocol on a dataset folder (what `tstn evaluate` prints).

    methods: columns "[LABEL=]NAME[:MODEL]", one string or a list (None: the default table); the
    yardsticks are added. The defaults are `tstn evaluate`'s. A column that fails raises tstn.Error
    with the table's notes, as the command exits 1.
    Returns the table as a dict {"title", "methods", "splits", "rows": [{"metric", "unit",
    "values": {method: {split: value}}}], "notes"}, values None where a column has none; with
    dataframe=True a pandas DataFrame with one row per (metric, unit, method, split, value).
    """
    if isinstance(splits, str):
        splits = [s.strip() for s in splits.split(",")]
    specs = [methods] if isinstance(methods, str) else list(methods or [])
    backend = _load_network() if _core.uses_network(specs) else _core
    text, failed = backend.evaluate_json(str(dataset), specs, list(splits), pairs, frames, seed, contacts,
                                         "" if heat_maps is None else str(heat_maps), heat_map_triples, heat_max,
                                         title, device, stride, smoothing, per_frame_rest, estimate_rest, threads,
                                         progress)
    table = _json.loads(text)
    if failed:
        error = Error("a column of the evaluation failed: " + "; ".join(table["notes"]))
        error.reason, error.file, error.line, error.frame, error.hint = str(error), str(dataset), None, None, ""
        error.table = table
        raise error
    if not dataframe:
        return table
    import pandas  # raises ImportError where pandas is not installed
    records = [(row["metric"], row["unit"], method, split, value)
               for row in table["rows"] for method, by_split in row["values"].items()
               for split, value in by_split.items()]
    return pandas.DataFrame.from_records(records, columns=["metric", "unit", "method", "split", "value"])
