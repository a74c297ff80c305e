"""Design sweeps: a parameter file defines the points (:mod:`.spec`), each point's outputs are
computed by :mod:`.evaluate`, chunks of points are run, checked and gathered by :mod:`.chunks`, and
:mod:`.figures` draws the maps and the trade-off."""
