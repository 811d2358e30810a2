# SPDX-License-Identifier: Apache-2.0
"""The errors driftlab raises (the command line's exit 2 and exit 1, as exceptions)."""

__all__ = ["ConfigError", "EstimatorError"]


class ConfigError(ValueError):
    """Bad input: a scenario, world, robot or log that driftlab refuses (the command line's exit 2).

    `file`, `line` and `column` say where (line and column are 0 when unknown,
    an override's value for instance); `message` is what is wrong there, the
    field named. str() is the command line's one error line.
    """

    def __init__(self, text, file, line, column, message):
        super().__init__(text)
        self.file = file
        self.line = line
        self.column = column
        self.message = message


class EstimatorError(RuntimeError):
    """An estimator failed the run: it raised, answered a pose that is not finite,
    a covariance that is not one, or its program ended or hung (the command
    line's exit 1 with an error). `estimator` names it; `log` is its whole
    log (a Python estimator's traceback, a program's stderr). For an
    in-process Python estimator the exception it raised is __cause__.
    """

    def __init__(self, text, estimator, log):
        super().__init__(text)
        self.estimator = estimator
        self.log = log
