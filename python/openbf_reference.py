"""openBF's stored reference runs (`test/ref_<model>.jls` of github.com/INSIGNEO/openBF).

openBF's test suite keeps, per model, the last cycle of every vessel as Julia's
`Serialization` of a `Dict{String, Dict{String, Matrix{Float64}}}`: vessel label →
quantity (`P` [Pa], `Q` [m³/s], `A` [m²], `u` [m/s]) → a matrix of 100 rows (the samples
of the cycle) and 6 columns: time [s], then the value at the cells 1, round(M/4),
round(M/2), round(3M/4) and M (openBF's `src/output.jl`, `src/vessel.jl`).

This reader decodes that one shape of file, written from the format's bytes (a short
string is tag 0x21, its length and its bytes; a Float64 matrix is tag 0x15, the element
type, a tuple of two integers, then its values column-major) and not from Julia's code.
It checks what it reads: every matrix has a rising time column, and the file is consumed
to its last byte, so a file of another shape is refused, not misread.
"""

import re
import struct
import sys

import numpy as np

# the bytes that open a quantity's matrix: its key (a one-letter String), the Array tag,
# the Float64 element type and a two-tuple of sizes
_FIELD = re.compile(rb"\x21\x01([PQAu])\x15\x00\x0e\x14\x02")
_STRING = re.compile(rb"\x21(.)", re.S)
_HEADER = b"7JL"


def _int(data, at):
    """A serialized Int64: tag 0x31 and an Int32, or a one-byte small integer."""
    if data[at] == 0x31:
        return struct.unpack_from("<i", data, at + 1)[0], at + 5
    value = data[at] - 0xDF  # the small-integer tags: 0xdf is 0
    if not 0 <= value < 32:
        raise ValueError(f"byte {at}: no integer (tag {data[at]:#x})")
    return value, at + 1


def _last_label(gap):
    """The last printable short string in the bytes between two matrices (the vessel's label)."""
    found = None
    for m in _STRING.finditer(gap):
        n = m.group(1)[0]
        text = gap[m.end() : m.end() + n]
        if n >= 2 and len(text) == n and re.fullmatch(rb"[ -~]+", text):
            found = text.decode()
    return found


def read(path):
    """{label: {quantity: array (100, 6)}} of an openBF reference file."""
    with open(path, "rb") as f:
        data = f.read()
    if not data.startswith(_HEADER):
        raise ValueError(f"{path}: not a Julia serialization (no 7JL header)")
    out, label, end = {}, None, 0
    for m in _FIELD.finditer(data):
        if m.start() < end:
            continue  # inside a matrix's values
        new = _last_label(data[end : m.start()])
        label = new or label
        if label is None:
            raise ValueError(f"{path}: byte {m.start()}: a matrix before any vessel label")
        rows, at = _int(data, m.end())
        cols, at = _int(data, at)
        count = rows * cols
        if at + 8 * count > len(data):
            raise ValueError(f"{path}: byte {at}: a {rows}×{cols} matrix runs past the end")
        values = np.frombuffer(data, "<f8", count, at).reshape(cols, rows).T.copy()
        if not np.all(np.diff(values[:, 0]) > 0):
            raise ValueError(f"{path}: {label} {m.group(1).decode()}: time does not rise")
        out.setdefault(label, {})[m.group(1).decode()] = values
        end = at + 8 * count
    if not out or end != len(data):
        raise ValueError(f"{path}: {len(data) - end} bytes after the last matrix: not read")
    return out


if __name__ == "__main__":
    for p in sys.argv[1:]:
        ref = read(p)
        first = next(iter(ref.values()))
        t = next(iter(first.values()))[:, 0]
        print(f"{p}: {len(ref)} vessels, {sorted(first)}, t {t[0]:.4f}…{t[-1]:.4f} s")
