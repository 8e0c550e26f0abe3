"""Pictures of the IR: joint curves (:mod:`.curves`, :mod:`.plot`) and pose renders
(:mod:`.figure`, :mod:`.render`).

Like the back ends, this part reads the IR only (plus the seed's template bone from
:mod:`vhdsl.backends.scene`). The data (what is drawn: samples in display units,
keys, limits, projected and depth-sorted polygons) is computed with numpy in
:mod:`.curves` and :mod:`.figure`, without matplotlib, so that it can be tested on its
own; :mod:`.plot` and :mod:`.render` only draw it, with matplotlib (the optional extra
``vhdsl[plot]``), loaded by :mod:`.mpl` on the non-interactive Agg backend.
"""
