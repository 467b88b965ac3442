"""Large fresh arrays are advised onto ordinary pages (hairvtk.groom._pages)."""

import sys
from types import SimpleNamespace

import numpy as np
import pytest

from hairvtk.groom._pages import SMALL_PAGES_ABOVE, empty


def vm_flags(array):
    """The VmFlags of the mapping holding ``array``'s first byte (from /proc/self/smaps)."""
    address = array.__array_interface__["data"][0]
    flags, inside = None, False
    with open("/proc/self/smaps") as smaps:
        for line in smaps:
            head = line.split()[0]
            if "-" in head and not head.endswith(":"):
                low, high = (int(x, 16) for x in head.split("-"))
                inside = low <= address < high
            elif inside and line.startswith("VmFlags:"):
                flags = line.split()[1:]
    return flags


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="madvise and /proc are Linux's")
def test_large_arrays_are_advised_no_huge_pages_small_ones_are_not(monkeypatch):
    import mmap

    import hairvtk.groom._pages as pages

    large = empty((SMALL_PAGES_ABOVE // 4 + 1024,), np.float32)
    assert large.shape == (SMALL_PAGES_ABOVE // 4 + 1024,) and large.dtype == np.float32
    assert "nh" in vm_flags(large) and "nh" in vm_flags(large[-1:])  # its first and last page
    large[:] = 1.0
    assert float(large.sum()) == large.size
    # what hairvtk asks of the kernel, and only that (which region glibc hands back, and the
    # advice it carries from before, is glibc's): one call for the array's own pages, over
    # the limit only
    calls = []
    monkeypatch.setattr(pages, "_libc", lambda: SimpleNamespace(
        madvise=lambda *args: calls.append([a.value for a in args]) or 0))
    small = empty((SMALL_PAGES_ABOVE // 4,), np.float32)  # at the limit: not over it
    assert small.nbytes == SMALL_PAGES_ABOVE and calls == []
    over = empty((SMALL_PAGES_ABOVE // 4 + 1,), np.float32)
    start = over.__array_interface__["data"][0]
    first = start // mmap.PAGESIZE * mmap.PAGESIZE
    assert calls == [[first, start + over.nbytes - first, pages.MADV_NOHUGEPAGE]]


def test_the_side_thread_changes_no_number(monkeypatch):
    """The topology built alongside the tessellation equals the one built after it."""
    import hairvtk.groom._pages as pages
    from hairvtk import HairParams, grow

    params = HairParams(base="torus", clusters=6, strands_per_cluster=7, parts=4)
    after = grow(params)
    monkeypatch.setattr(pages, "SIDE_THREAD_ABOVE", 0)
    beside = grow(params)
    np.testing.assert_array_equal(after.points, beside.points)
    for name, array in after.topology().items():
        np.testing.assert_array_equal(array, beside.topology()[name])
