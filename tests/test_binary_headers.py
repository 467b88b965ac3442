"""The binary readers' shared header reading (``BinaryReader.read_header``,
``salon.read_counted_strands``): the same one-line messages for every format, and the
trailing-bytes warning pointing at the reader's caller."""

import warnings

import numpy as np
import pytest

from hairvtk.io.ct2hair import read_ct2hair_arrays
from hairvtk.io.errors import HairFormatError, HairFormatWarning
from hairvtk.io.hair import read_hair_arrays
from hairvtk.io.salon import read_salon_arrays
from hairvtk.io.tressfx import read_tfx_arrays


@pytest.mark.parametrize("read, suffix, what", [
    (read_hair_arrays, ".hair", "128-byte header"),
    (read_tfx_arrays, ".tfx", "160-byte header"),
    (read_salon_arrays, ".data", "4-byte strand count"),
    (read_ct2hair_arrays, ".bin", "4-byte strand count"),
])
def test_a_short_header_names_the_file_its_size_and_the_header(tmp_path, read, suffix, what):
    path = tmp_path / f"short{suffix}"
    path.write_bytes(b"\1\2\3")
    with pytest.raises(HairFormatError) as info:
        read(path)
    assert str(info.value) == (f"{str(path)!r} is not a valid {suffix} file: truncated: 3 bytes, "
                               f"shorter than the {what}")


@pytest.mark.parametrize("read, suffix, width", [
    (read_salon_arrays, ".data", 3),
    (read_ct2hair_arrays, ".bin", 7),
])
def test_counted_strands_warn_of_trailing_bytes_at_the_callers_line(tmp_path, read, suffix,
                                                                    width):
    path = tmp_path / f"one{suffix}"
    path.write_bytes(np.array([1, 2], "<i4").tobytes() + np.ones((2, width), "<f4").tobytes()
                     + b"\0\0")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        arrays, info = read(path)
    assert [w.category for w in caught] == [HairFormatWarning]
    assert caught[0].filename == __file__  # this test's line, not the readers' module
    assert str(caught[0].message) == (f"{str(path)!r}: ignoring 2 trailing bytes after the 1 "
                                      f"strands")
    assert arrays["counts"].tolist() == [2] and info["trailing_bytes"] == 2
