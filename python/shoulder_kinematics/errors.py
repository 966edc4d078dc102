"""The package's exceptions: every error of the Rust library arrives as one of these, with the
library's message. Each also derives from the built-in class that says who is at fault, so
``except ValueError`` catches every bad input."""


class KinematicsError(Exception):
    """Base class of every error the library raises."""


class InputError(KinematicsError, ValueError):
    """The input is at fault: non-finite, out of range, the wrong shape, an invalid design."""


class UnreachableError(KinematicsError, ValueError):
    """No solution for this target or these lengths (outside the workspace or the strokes)."""


class SingularityError(KinematicsError, ArithmeticError):
    """A singular Jacobian or mass matrix."""


class ConvergenceError(KinematicsError, RuntimeError):
    """A numerical solver did not converge."""


class ComputationError(KinematicsError, ArithmeticError):
    """A result overflowed from valid input."""


class InternalError(KinematicsError, RuntimeError):
    """A panic inside the Rust library, caught at the boundary: a bug, please report it."""


__all__ = [
    "KinematicsError",
    "InputError",
    "UnreachableError",
    "SingularityError",
    "ConvergenceError",
    "ComputationError",
    "InternalError",
]
