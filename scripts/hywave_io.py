"""Readers for hywave output folders.

probes.csv   -> read_probes(path)   : dict name -> numpy array (includes "t")
probes.json  -> read_probe_defs(path): list of dicts (name, kind, x, z)
summary.json -> read_summary(path)  : dict
particles.pvd-> read_pvd(path)      : list of (time, absolute path of the .vtu)
*.vtu        -> read_vtu(path)      : Frame with .time, .points (N x 3), .arrays (name -> array)

The VTU reader handles what hywave writes: VTK XML UnstructuredGrid, appended data with
encoding="raw", header_type UInt64 (or UInt32), little or big endian. Each appended block is
a byte-count header followed by the raw values; a DataArray's offset counts from the byte
after the '_' that starts the appended data. With compressor="vtkZLibDataCompressor"
(output.compression: zlib) each block is instead a header [number of chunks, chunk size,
size of the last chunk, compressed size of each chunk] followed by the zlib streams.

Only numpy and the standard library are used (run with /usr/bin/python3).
"""

import io
import json
import os
import re
import zlib
import xml.etree.ElementTree as ET

import numpy as np

VTK_TYPES = {
    "Int8": "i1", "UInt8": "u1", "Int16": "i2", "UInt16": "u2",
    "Int32": "i4", "UInt32": "u4", "Int64": "i8", "UInt64": "u8",
    "Float32": "f4", "Float64": "f8",
}


def _resolve(path, name):
    return os.path.join(path, name) if os.path.isdir(path) else path


def read_csv_table(path):
    """A hywave CSV -> (header names, 2-D float array of its rows). The file is appended to row
    by row, so a run killed during an append can leave a partial last row: only whole lines
    (ending in a newline) are read."""
    with open(path) as f:
        text = f.read()
    text = text[:text.rfind("\n") + 1]
    header, _, body = text.partition("\n")
    data = np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2) if body.strip() else np.zeros((0, 0))
    return header.strip().split(","), data


def read_probes(path):
    """probes.csv (or its folder) -> dict column name -> 1-D float array, in file order."""
    path = _resolve(path, "probes.csv")
    header, data = read_csv_table(path)
    if data.size == 0:
        return {name: np.zeros(0) for name in header}
    if data.shape[1] != len(header):
        raise ValueError(f"{path}: {data.shape[1]} columns but {len(header)} names in header")
    return {name: data[:, i].copy() for i, name in enumerate(header)}


def read_summary(path):
    with open(_resolve(path, "summary.json")) as f:
        return json.load(f)


def read_probe_defs(path):
    with open(_resolve(path, "probes.json")) as f:
        return json.load(f)


def read_pvd(path):
    """particles.pvd (or its folder) -> sorted list of (time, absolute .vtu path)."""
    path = _resolve(path, "particles.pvd")
    base = os.path.dirname(os.path.abspath(path))
    root = ET.parse(path).getroot()
    out = []
    for ds in root.iter("DataSet"):
        out.append((float(ds.get("timestep", "nan")), os.path.join(base, ds.get("file"))))
    out.sort(key=lambda tf: tf[0])
    return out


class Frame:
    """One particle snapshot: points (N x 3; columns x, z, 0), arrays by name, time."""

    def __init__(self, points, arrays, field_data, path):
        self.points = points
        self.arrays = arrays
        self.field_data = field_data
        self.path = path
        t = field_data.get("TIME")
        self.time = float(t[0]) if t is not None and len(t) else float("nan")

    @property
    def x(self):
        return self.points[:, 0]

    @property
    def z(self):
        return self.points[:, 1]

    def __getitem__(self, name):
        return self.arrays[name]

    def __contains__(self, name):
        return name in self.arrays

    def __repr__(self):
        return f"Frame({self.path!r}, t={self.time}, n={len(self.points)}, arrays={list(self.arrays)})"


_ATTR_RE = re.compile(r'([A-Za-z_:][A-Za-z0-9_.:-]*)\s*=\s*"([^"]*)"')


def _attrs(tag_text):
    return dict(_ATTR_RE.findall(tag_text))


def _inflate_block(blob, pos, hdr_dtype, path, name):
    """The uncompressed bytes of one vtkZLibDataCompressor block starting at `pos`."""
    n_chunks = int(np.frombuffer(blob, dtype=hdr_dtype, count=1, offset=pos)[0])
    head = np.frombuffer(blob, dtype=hdr_dtype, count=3 + n_chunks, offset=pos).astype(np.int64)
    chunk, last = int(head[1]), int(head[2])
    pos += (3 + n_chunks) * hdr_dtype.itemsize
    parts = []
    for k, csize in enumerate(head[3:]):
        end = pos + int(csize)
        if end > len(blob):
            raise ValueError(f"{path}: DataArray {name} runs past the end of the file")
        part = zlib.decompress(blob[pos:end])
        want = last if (k == n_chunks - 1 and last) else chunk
        if len(part) != want:
            raise ValueError(f"{path}: DataArray {name}: chunk {k} inflates to {len(part)} bytes, "
                             f"header says {want}")
        parts.append(part)
        pos = end
    return b"".join(parts)


def read_vtu(path):
    """Read a hywave .vtu (appended, raw or zlib-compressed) -> Frame."""
    with open(path, "rb") as f:
        blob = f.read()
    marker = blob.find(b"<AppendedData")
    if marker < 0:
        raise ValueError(f"{path}: no <AppendedData> (only appended raw VTU files are supported)")
    tag_end = blob.find(b">", marker)
    app_attrs = _attrs(blob[marker:tag_end + 1].decode("ascii"))
    if app_attrs.get("encoding", "raw") != "raw":
        raise ValueError(f"{path}: AppendedData encoding {app_attrs.get('encoding')!r} not supported")
    underscore = blob.find(b"_", tag_end)
    if underscore < 0:
        raise ValueError(f"{path}: appended data has no '_' marker")
    data_start = underscore + 1
    header = blob[:marker].decode("utf-8", errors="replace")

    file_tag = re.search(r"<VTKFile\b[^>]*>", header)
    fattrs = _attrs(file_tag.group(0)) if file_tag else {}
    compressor = fattrs.get("compressor")
    if compressor not in (None, "vtkZLibDataCompressor"):
        raise ValueError(f"{path}: compressor {compressor!r} not supported")
    endian = ">" if fattrs.get("byte_order", "LittleEndian") == "BigEndian" else "<"
    hdr_dtype = np.dtype(endian + VTK_TYPES[fattrs.get("header_type", "UInt32")])

    # Which section each DataArray belongs to: FieldData / PointData / Points / Cells / CellData.
    section = None
    field_data, point_data, points = {}, {}, None
    n_points = None
    for m in re.finditer(r"<(/?)(FieldData|PointData|CellData|Points|Cells|Piece|DataArray)\b([^>]*)>",
                         header):
        closing, tag, rest = m.group(1), m.group(2), m.group(3)
        if tag == "Piece" and not closing:
            n_points = int(_attrs(rest).get("NumberOfPoints", "0"))
            continue
        if tag != "DataArray":
            section = None if closing else tag
            continue
        a = _attrs(rest)
        if a.get("format") != "appended":
            raise ValueError(f"{path}: DataArray {a.get('Name')} has format {a.get('format')!r}")
        dtype = np.dtype(endian + VTK_TYPES[a["type"]])
        ncomp = int(a.get("NumberOfComponents", "1"))
        pos = data_start + int(a["offset"])
        if compressor:
            raw = _inflate_block(blob, pos, hdr_dtype, path, a.get("Name"))
            values = np.frombuffer(raw, dtype=dtype, count=len(raw) // dtype.itemsize)
        else:
            nbytes = int(np.frombuffer(blob, dtype=hdr_dtype, count=1, offset=pos)[0])
            pos += hdr_dtype.itemsize
            if pos + nbytes > len(blob):
                raise ValueError(f"{path}: DataArray {a.get('Name')} runs past the end of the file")
            values = np.frombuffer(blob, dtype=dtype, count=nbytes // dtype.itemsize, offset=pos)
        values = values.astype(dtype.newbyteorder("="))
        if ncomp > 1:
            values = values.reshape(-1, ncomp)
        name = a.get("Name", "")
        if section == "FieldData":
            field_data[name] = values
        elif section == "PointData":
            point_data[name] = values
        elif section == "Points":
            points = values
    if points is None:
        raise ValueError(f"{path}: no Points")
    if n_points is not None and len(points) != n_points:
        raise ValueError(f"{path}: {len(points)} points, header says {n_points}")
    return Frame(points, point_data, field_data, path)


def frame_at(outdir, time=None, frame=None):
    """Pick a frame of an output folder: by index, or the one nearest a time (default: last)."""
    frames = read_pvd(outdir)
    if not frames:
        raise ValueError(f"{outdir}: particles.pvd lists no frames")
    if frame is not None:
        if not -len(frames) <= frame < len(frames):
            raise ValueError(f"{outdir}: frame {frame} out of range (0..{len(frames) - 1})")
        return read_vtu(frames[frame][1])
    if time is None:
        return read_vtu(frames[-1][1])
    i = int(np.argmin([abs(t - time) for t, _ in frames]))
    return read_vtu(frames[i][1])


def read_case_value(outdir, dotted, default=None):
    """A scalar from the resolved case.yaml (no YAML library needed: hywave writes a simple
    block layout, two-space indents). Returns default when not found."""
    path = _resolve(outdir, "case.yaml")
    try:
        with open(path) as f:
            lines = f.read().splitlines()
    except OSError:
        return default
    want = dotted.split(".")
    stack = []  # (indent, key)
    for line in lines:
        s = line.split("#", 1)[0].rstrip() if not line.lstrip().startswith('"') else line.rstrip()
        if not s.strip() or s.strip().startswith("-"):
            continue
        indent = len(s) - len(s.lstrip())
        m = re.match(r"\s*([A-Za-z_][A-Za-z0-9_]*):\s*(.*)$", s)
        if not m:
            continue
        while stack and stack[-1][0] >= indent:
            stack.pop()
        stack.append((indent, m.group(1)))
        if [k for _, k in stack] == want and m.group(2):
            v = m.group(2).strip().strip('"')
            try:
                return float(v)
            except ValueError:
                return v
    return default
