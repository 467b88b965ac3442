"""Measure the hair: lengths, curl, alignment, density and twist statistics over a groom's arrays.

Small pure functions in the manner of ``skimage.measure``:

* :mod:`hairvtk.stats.density`: strands per area overall and per cluster,
  density maps on the base, nearest-neighbour root spacing, Clark-Evans ratio;
* :mod:`hairvtk.stats.twist`: offset angles, twist per part, winding,
  lateral displacement, cluster coherence (ring centres), and the discrete
  curvature, torsion and tortuosity of polylines;
* :mod:`hairvtk.stats.curl`: length, curvature, torsion, curl diameter and
  tortuosity of every strand on its finely sampled centreline;
* :mod:`hairvtk.stats.alignment`: how parallel each strand is to its nearest
  neighbours by root;
* :mod:`hairvtk.stats.image`: hair coverage and orientation coherence of renders;
* :mod:`hairvtk.stats.matching`: :func:`precision_recall`, how close two grooms are
  (precision, recall, F1 and strand consistency of matched points, in millimetres);
* :mod:`hairvtk.stats.summary`: :func:`summarize` (JSON-ready dict),
  :func:`format_summary` and :func:`compare` (text tables).
"""

from .alignment import nearest_neighbors, neighbor_alignment, strand_directions
from .curl import curl_measures, polyline_angles, strand_measures
from .density import (
    base_perimeter,
    cell_counts,
    clark_evans,
    cluster_areas,
    cluster_density,
    expected_nn_distance,
    nearest_neighbor_distances,
    root_spacing,
    strands_per_area,
)
from .image import border_color, hair_mask, image_coverage, orientation_coherence
from .matching import DEFAULT_THRESHOLDS, SPACING, mm_per_unit, precision_recall
from .summary import DESCRIPTIONS, KEYS, UNITS, compare, format_summary, keys_help, summarize
from .twist import (
    cluster_coherence,
    curvature,
    lateral_offsets,
    lateral_rms,
    offset_angles,
    torsion,
    tortuosity,
    twist_per_part,
    winding,
)

__all__ = [
    "DEFAULT_THRESHOLDS", "DESCRIPTIONS", "KEYS", "SPACING", "UNITS", "base_perimeter",
    "border_color", "cell_counts", "clark_evans",
    "cluster_areas", "cluster_coherence", "cluster_density", "compare", "curl_measures",
    "curvature", "expected_nn_distance", "format_summary", "hair_mask", "image_coverage",
    "keys_help", "lateral_offsets", "lateral_rms", "mm_per_unit", "nearest_neighbor_distances",
    "nearest_neighbors", "neighbor_alignment", "offset_angles", "orientation_coherence",
    "polyline_angles", "precision_recall", "root_spacing", "strand_directions", "strand_measures",
    "strands_per_area", "summarize", "torsion", "tortuosity", "twist_per_part", "winding",
]
