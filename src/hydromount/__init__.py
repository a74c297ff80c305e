"""hydromount: He & Singh (2007) half-vehicle with rubber, quasi-linear and non-linear hydraulic
engine mounts. See README.md for the library and the ``hydromount`` command."""

__version__ = "0.1.0"
