"""The sample strokes file: named arrays in one little-endian binary file, the format that
tests/bench/sample_strokes_file.h reads in C++ (its header describes the layout and the
entries a painting needs). Pure numpy: importable inside and outside Blender.

    magic "IMPSTRK1" (8 bytes), uint32 entry count, then per entry:
    uint32 name length, name (UTF-8), uint8 type code, uint8 dimension count n,
    n x uint64 extents, the values in C order.
"""
import struct

import numpy as np

MAGIC = b"IMPSTRK1"
# Type codes and the numpy dtypes they stand for; 's' is a UTF-8 string (a 1-D byte array).
TYPES = {b"f": np.dtype("<f4"), b"d": np.dtype("<f8"), b"i": np.dtype("<i4"),
         b"u": np.dtype("<u4"), b"s": np.dtype("u1")}
_CODES = {dtype: code for code, dtype in TYPES.items() if code != b"s"}


def write(path, entries):
    """Writes `entries` (dict name -> numpy array, Python scalar or str) to `path`. Arrays must
    be float32, float64, int32 or uint32 (ValueError otherwise); Python floats are written as
    float64, ints and bools as int32."""
    with open(path, "wb") as out:
        out.write(MAGIC + struct.pack("<I", len(entries)))
        for name, value in entries.items():
            if isinstance(value, str):
                code, array = b"s", np.frombuffer(value.encode("utf-8"), np.uint8)
            else:
                if isinstance(value, (bool, int, np.bool_)):
                    value = np.int32(value)
                elif isinstance(value, float):
                    value = np.float64(value)
                array = np.asarray(value)
                code = _CODES.get(array.dtype.newbyteorder("<"))
                if code is None:
                    raise ValueError(f"entry '{name}': arrays of {array.dtype} cannot be written")
            encoded = name.encode("utf-8")
            out.write(struct.pack("<I", len(encoded)) + encoded + code +
                      struct.pack("<B", array.ndim) +
                      struct.pack(f"<{array.ndim}Q", *array.shape))
            out.write(array.astype(TYPES[code], copy=False).tobytes())


def read(path):
    """The entries of a file written by `write`: numpy arrays (0-D for scalars), str for
    strings. ValueError naming the path on a bad magic, a truncated file or trailing bytes."""
    data = open(path, "rb").read()
    offset = 0

    def take(size, what):
        nonlocal offset
        if offset + size > len(data):
            raise ValueError(f"sample strokes file '{path}' is truncated in {what}")
        chunk = data[offset:offset + size]
        offset += size
        return chunk

    if take(len(MAGIC), "the header") != MAGIC:
        raise ValueError(f"'{path}' is not a sample strokes file (bad magic)")
    (count,) = struct.unpack("<I", take(4, "the header"))
    entries = {}
    for index in range(count):
        (length,) = struct.unpack("<I", take(4, f"entry {index}"))
        name = take(length, f"entry {index}").decode("utf-8")
        code, ndim = struct.unpack("<cB", take(2, f"entry '{name}'"))
        if code not in TYPES:
            raise ValueError(f"sample strokes file '{path}': entry '{name}' has unknown type {code!r}")
        shape = struct.unpack(f"<{ndim}Q", take(8 * ndim, f"entry '{name}'"))
        dtype = TYPES[code]
        size = int(np.prod(shape, dtype=np.int64)) * dtype.itemsize
        array = np.frombuffer(take(size, f"entry '{name}'"), dtype).reshape(shape)
        entries[name] = bytes(array).decode("utf-8") if code == b"s" else array.copy()
    if offset != len(data):
        raise ValueError(f"sample strokes file '{path}' has {len(data) - offset} bytes after its "
                         "last entry")
    return entries
