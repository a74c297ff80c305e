"""Figures: DataFrame in, figure out, one style for every figure of the project.

The style is ``hydromount.mplstyle`` in the package (journal sizes: 3.5 in single column,
7.2 in double column, 8-9 pt fonts, Okabe-Ito colours each with its own line style, PDF fonts
embedded as TrueType). Every figure here is at most :data:`DOUBLE_COLUMN_IN` wide, labels every
axis with a quantity and its unit, and has one legend, placed below its panels where it covers no
data. :func:`save_figure` writes it as PDF (vector) and/or PNG (300 dpi) by extension.

The style and the shared helpers are in :mod:`.style`, the mode shapes in :mod:`.modes`, the rig's
figures in :mod:`.rig` and the vehicle's in :mod:`.spectra`; everything is importable from here.
"""

import matplotlib

matplotlib.use("Agg")  # no screen: figures are files

from hydromount.plots.modes import mode_shape_figure  # noqa: E402
from hydromount.plots.rig import (  # noqa: E402
    AMPLITUDE_COLOURS,
    AMPLITUDE_MARKERS,
    DIFFERENCE_BANDS,
    STIFFNESS_MODEL_WORDS,
    WAVEFORM_AXIS,
    stiffness_difference_figure,
    stiffness_figure,
    waveform_figure,
)
from hydromount.plots.spectra import (  # noqa: E402
    MOUNT_STYLES,
    QUANTITY_AXIS,
    VEHICLE_MODEL_STYLES,
    VEHICLE_QUANTITY_AXIS,
    frf_figure,
    spectra_figure,
    transmitted_force_figure,
    vehicle_spectra_figure,
)
from hydromount.plots.style import (  # noqa: E402
    COLOURS,
    DOF_WORDS,
    DOUBLE_COLUMN_IN,
    OKABE_ITO,
    PNG_DPI,
    SINGLE_COLUMN_IN,
    STYLE_FILE,
    apply_style,
    check_width,
    data_id,
    db_window,
    dof_words,
    figure_legend,
    parse_data_id,
    plt,
    save_figure,
    save_figure_as,
    set_frequency_view,
)

__all__ = [
    "AMPLITUDE_COLOURS",
    "AMPLITUDE_MARKERS",
    "COLOURS",
    "DIFFERENCE_BANDS",
    "DOF_WORDS",
    "DOUBLE_COLUMN_IN",
    "MOUNT_STYLES",
    "OKABE_ITO",
    "PNG_DPI",
    "QUANTITY_AXIS",
    "SINGLE_COLUMN_IN",
    "STIFFNESS_MODEL_WORDS",
    "STYLE_FILE",
    "VEHICLE_MODEL_STYLES",
    "VEHICLE_QUANTITY_AXIS",
    "WAVEFORM_AXIS",
    "apply_style",
    "check_width",
    "data_id",
    "db_window",
    "dof_words",
    "figure_legend",
    "frf_figure",
    "mode_shape_figure",
    "parse_data_id",
    "plt",
    "save_figure",
    "save_figure_as",
    "set_frequency_view",
    "spectra_figure",
    "stiffness_difference_figure",
    "stiffness_figure",
    "transmitted_force_figure",
    "vehicle_spectra_figure",
    "waveform_figure",
]
