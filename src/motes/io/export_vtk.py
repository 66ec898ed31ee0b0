"""VTK XML unstructured grids (``.vtu``), one per frame, and a ``.pvd`` time series."""

from __future__ import annotations

import base64
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from motes.io.runfile import FrameData

__all__ = ["write_pvd", "write_vtu"]

_TYPES = {np.dtype("<f8"): "Float64", np.dtype("<i8"): "Int64", np.dtype("u1"): "UInt8"}


def _data_array(name: str, values: np.ndarray, components: int = 1) -> str:
    values = np.ascontiguousarray(values)
    if values.dtype not in _TYPES:
        values = values.astype("<f8")
    raw = values.tobytes()
    # Inline binary: base64 of a UInt64 byte count followed by the data (header_type=UInt64).
    payload = base64.b64encode(np.uint64(len(raw)).tobytes() + raw).decode("ascii")
    return (f'<DataArray type="{_TYPES[values.dtype]}" Name={quoteattr(name)} '
            f'NumberOfComponents="{components}" format="binary">{payload}</DataArray>')


def write_vtu(path: Path, frame: FrameData) -> None:
    """One frame as vertex cells with every per-particle array as point data."""
    arrays = frame.arrays
    n = arrays["position"].shape[0]
    points = np.zeros((n, 3))
    points[:, : arrays["position"].shape[1]] = arrays["position"]
    point_data = []
    for name, values in arrays.items():
        if name == "position":
            continue
        if name == "velocity":
            padded = np.zeros((n, 3))
            padded[:, : values.shape[1]] = values
            values = padded
        components = 1 if values.ndim == 1 else int(values.shape[1])
        point_data.append(_data_array(name, values, components))
    cells = [
        _data_array("connectivity", np.arange(n, dtype="<i8")),
        _data_array("offsets", np.arange(1, n + 1, dtype="<i8")),
        _data_array("types", np.ones(n, dtype="u1")),  # VTK_VERTEX
    ]
    count = n
    if n == 0:
        # No particles yet (before an emitter starts): one empty VTK_POLY_VERTEX, as
        # readers (meshio) fail on a piece with no cells at all.
        cells[1] = _data_array("offsets", np.zeros(1, dtype="<i8"))
        cells[2] = _data_array("types", np.full(1, 2, dtype="u1"))
        count = 1
    text = "\n".join([
        '<?xml version="1.0"?>',
        '<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" '
        'header_type="UInt64">',
        "<UnstructuredGrid>",
        # TimeValue is the name ParaView reads a lone file's time from; TIME is kept for
        # the readers that look for it.
        "<FieldData>" + "".join(
            f'<DataArray type="Float64" Name="{name}" NumberOfTuples="1" '
            f'format="ascii">{frame.time!r}</DataArray>' for name in ("TimeValue", "TIME"))
        + "</FieldData>",
        f'<Piece NumberOfPoints="{n}" NumberOfCells="{count}">',
        f"<Points>{_data_array('Points', points, 3)}</Points>",
        f"<Cells>{''.join(cells)}</Cells>",
        f"<PointData>{''.join(point_data)}</PointData>",
        "</Piece>", "</UnstructuredGrid>", "</VTKFile>", "",
    ])
    Path(path).write_text(text, encoding="ascii")


def write_pvd(path: Path, entries: list[tuple[float, str]]) -> None:
    """A ParaView collection listing ``(time, relative file)`` pairs."""
    datasets = "\n".join(f'<DataSet timestep="{t!r}" part="0" file={quoteattr(name)}/>'
                         for t, name in entries)
    Path(path).write_text(
        '<?xml version="1.0"?>\n<VTKFile type="Collection" version="1.0" '
        f'byte_order="LittleEndian">\n<Collection>\n{datasets}\n</Collection>\n</VTKFile>\n',
        encoding="ascii")
