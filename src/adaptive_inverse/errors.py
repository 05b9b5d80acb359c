"""Expected failures: each message says what went wrong and what to do, so no traceback is shown.

Every exception the package raises on purpose is here, under :class:`StudyError` (a job that
hits one logs its message and exits; :func:`.io.log_to`), with the builtin it also is, so that
``except ValueError`` keeps working where it did.  Each module that raises one imports it from
here under the same name (``adaptive_inverse.method.inversion.InversionError`` is this one).
"""

__all__ = [
    "BatchError",
    "ClaimFailed",
    "ConfigError",
    "CorruptFileError",
    "FitError",
    "FixedPointError",
    "InversionError",
    "LoopFileError",
    "PaperBuildError",
    "RunError",
    "StudyError",
    "SuiteError",
]


class StudyError(Exception):
    """A step cannot go on; the message names the file or key and the remedy."""


class ConfigError(StudyError, ValueError):
    """The configuration is invalid; the message lists every problem
    (:mod:`~adaptive_inverse.pipeline.validation`)."""


class CorruptFileError(StudyError, ValueError):
    """An input file cannot be read; the message names it and says how to rebuild it."""


class LoopFileError(StudyError, ValueError):
    """The closed-loop file cannot be used; the message names the file and the problem."""


class SuiteError(StudyError, ValueError):
    """The loop-suite file is unusable."""


class FitError(StudyError, RuntimeError):
    """The frequency-domain fit failed (diverged or did not converge)."""


class InversionError(StudyError, ValueError):
    """The model cannot be inverted by eq. (7)-(8)."""


class RunError(StudyError, FloatingPointError):
    """A seek run went numerically wrong; its numbers would not describe the method."""


class BatchError(StudyError, ValueError):
    """The drives cannot be simulated together (different structure or settings)."""


class FixedPointError(StudyError, ValueError):
    """A fixed-point format or scaling that cannot represent what it is asked to."""


class PaperBuildError(StudyError, RuntimeError):
    """A step of the paper build failed (message says which and why)."""


class ClaimFailed(StudyError, AssertionError):
    """An asserted claim of the paper is false on the results it is built from
    (:class:`~adaptive_inverse.pipeline.claims.Claim`: its name, the numbers it rests on, the
    sentence).

    Parameters
    ----------
    claim : Claim
        The claim that does not hold (:class:`~adaptive_inverse.pipeline.claims.Claim`); kept as
        ``self.claim``. The
        message quotes its ``claim`` (name), ``evidence`` and ``printed`` (the sentence the
        paper would print).
    """

    def __init__(self, claim):
        self.claim = claim
        super().__init__(
            f"claim {claim.claim!r} does not hold on these results ({claim.evidence}); "
            f"the paper would say: {claim.printed!r}. Change the sentence or find out why "
            "the result moved"
        )
