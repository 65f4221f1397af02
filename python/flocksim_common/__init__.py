"""Code shared by the flocksim_plot and flocksim_view packages.

Standard library only (plus PyYAML, imported when a scenario file is read),
so that flocksim_view keeps running without numpy.

* :mod:`flocksim_common.jsonfile`: reading summary.json and mc_summary.json;
* :mod:`flocksim_common.scenario`: reading a run directory's scenario.yaml:
  the YAML document, number and point checks, and the obstacle list as plain
  Python lists.
"""

from typing import Callable

__all__ = ["ErrorType", "RunDirError"]


class RunDirError(Exception):
    """A run directory, or a file in it, is missing or malformed.

    The packages derive their own error types from it and hand those to the
    readers here (the ``error`` argument), so each command still catches,
    and reports, only its own type.  The message is ``PATH: WHAT``.
    """


#: Builds the exception to raise from its message (a package's error class).
ErrorType = Callable[[str], Exception]
