"""Closed-form theory of a granular flow at a flat, frictional wall (Louge 1994, sections III-IV).

Pure, vectorised numpy/scipy functions, independent of the simulation:

- :mod:`~granwall.theory.jenkins` -- Jenkins' no-sliding and all-sliding limits, Eqs. (19)-(24),
  (43)-(46);
- :mod:`~granwall.theory.fits` -- the paper's empirical fits, Eqs. (25)-(29), and their constants
  :data:`~granwall.theory.fits.PAPER`;
- :mod:`~granwall.theory.refit` -- the refits of those constants to simulation tables;
- :mod:`~granwall.theory.hab` -- exact Percus-Yevick g11 and the HAB wall distribution g12,
  Eqs. (34)-(36);
- :mod:`~granwall.theory.kinetic` -- collision integral at the wall and the 2-D transition of
  the wall layer, Eqs. (37)-(42);
- :mod:`~granwall.theory.table` -- every prediction for one wall as a table (printed by
  ``granwall theory``).
"""
from granwall.theory import fits, hab, jenkins, kinetic, refit, table

__all__ = ["fits", "hab", "jenkins", "kinetic", "refit", "table"]
