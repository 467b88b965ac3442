"""Measure the hair: strand density and twist statistics over a groom's arrays.

Small pure functions in the manner of ``skimage.measure``:

* :mod:`hairvtk.stats.density`: strands per area overall and per cluster,
  density maps on the base, nearest-neighbour root spacing, Clark-Evans ratio;
* :mod:`hairvtk.stats.twist`: offset angles, twist per part, winding,
  lateral displacement, curvature, torsion, tortuosity, cluster coherence;
* :mod:`hairvtk.stats.image`: hair coverage and orientation coherence of renders;
* :mod:`hairvtk.stats.summary`: :func:`summarize` (JSON-ready dict),
  :func:`format_summary` and :func:`compare` (text tables).
"""

from .density import (base_perimeter, cell_counts, clark_evans, cluster_areas, cluster_density,
                      expected_nn_distance, nearest_neighbor_distances, root_spacing,
                      strands_per_area)
from .image import border_color, hair_mask, image_coverage, orientation_coherence
from .summary import DESCRIPTIONS, compare, format_summary, summarize
from .twist import (cluster_coherence, curvature, lateral_offsets, lateral_rms, offset_angles,
                    torsion, tortuosity, twist_per_part, winding)

__all__ = [
    "DESCRIPTIONS", "base_perimeter", "border_color", "cell_counts", "clark_evans", "cluster_areas",
    "cluster_coherence", "cluster_density", "compare", "curvature",
    "expected_nn_distance", "format_summary", "hair_mask", "image_coverage", "lateral_offsets",
    "lateral_rms", "nearest_neighbor_distances", "offset_angles", "orientation_coherence",
    "root_spacing", "strands_per_area", "summarize", "torsion", "tortuosity", "twist_per_part",
    "winding",
]
