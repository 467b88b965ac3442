#!/usr/bin/env python
"""Regenerate the paper's figures: the same as ``hairvtk figures --outdir DIR``.

Usage: python scripts/paper_figures.py [--outdir DIR] [--force] [--only fig01 ...]
                                       [--window-size W H]
"""

import sys

from hairvtk.cli import main

if __name__ == "__main__":
    argv = sys.argv[1:]
    if not any(a == "--outdir" or a.startswith("--outdir=") for a in argv) and not (
            {"-h", "--help"} & set(argv)):
        argv = ["--outdir", "figures", *argv]
    sys.exit(main(["figures", *argv]))
