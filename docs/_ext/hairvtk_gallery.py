"""The gallery's image scraper: pyvista's, after dropping the plotters hairvtk closed unseen.

With ``pyvista.BUILDING_GALLERY`` set, a closed plotter stays in pyvista's list of plotters so
that its last shown image can be scraped; :func:`hairvtk.view.render` makes a plotter, takes
its picture and closes it without showing it, and pyvista's scraper would fail on it. A class
(not a function) so that Sphinx can keep the configuration between builds.
"""

from __future__ import annotations


class PyvistaScraper:
    """pyvista's ``Scraper`` for sphinx-gallery, without the plotters closed unseen."""

    def __repr__(self) -> str:
        return "hairvtk_gallery.PyvistaScraper()"

    def __call__(self, block, block_vars, gallery_conf):
        from pyvista.plotting import plotter as plotting
        from pyvista.plotting.utilities.sphinx_gallery import Scraper

        for key, pl in list(plotting._ALL_PLOTTERS.items()):
            if getattr(pl, "_closed", False) and getattr(pl, "last_image", None) is None:
                del plotting._ALL_PLOTTERS[key]
        return Scraper()(block, block_vars, gallery_conf)
