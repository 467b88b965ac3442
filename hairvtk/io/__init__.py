"""Files: atomic writes, PNG with metadata, mesh export, hair formats, grooms for pipelines."""

from .alembic import write_groom_abc
from .alembic_read import read_abc_curves
from .arrays import HairArrays
from .atomic import (
    OutputError,
    atomic_path,
    check_output_path,
    read_png_metadata,
    save_png,
    write_bytes_atomic,
    write_text_atomic,
)
from .blender import write_groom_blend
from .check import check_groom, check_report
from .convert import convert, save_curves
from .errors import HairFormatError, HairFormatWarning
from .frames import AnimationFile, is_animation_file, read_animation
from .hair import read_hair, read_hair_arrays, write_hair
from .load import LOAD_SUFFIXES, SPAN_SUFFIXES, load, load_chunk, read_curves, strand_counts
from .meshes import EXPORT_SUFFIXES, export, write_mesh
from .pipeline import groom_attributes
from .stream import write_chunked

__all__ = ["EXPORT_SUFFIXES", "HairFormatError", "OutputError", "atomic_path", "check_output_path",
           "export", "read_hair", "read_hair_arrays", "read_png_metadata", "save_png",
           "write_bytes_atomic", "write_hair", "write_mesh", "write_text_atomic",
           "HairArrays", "HairFormatWarning", "LOAD_SUFFIXES", "convert", "load", "read_curves",
           "save_curves", "check_groom", "check_report", "groom_attributes", "read_abc_curves",
           "write_groom_abc", "write_groom_blend", "AnimationFile", "is_animation_file",
           "read_animation", "write_chunked", "SPAN_SUFFIXES", "load_chunk", "strand_counts"]
