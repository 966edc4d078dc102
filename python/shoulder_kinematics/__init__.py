"""shoulder_kinematics: the humanoid-shoulder toolkit from Python.

The three mechanisms (``ParallelShoulder``: Lenarčič et al.; ``ActuatedArm``: Suh et al.;
Korayem's arm as ``Chain.korayem()`` and ``Dynamics.korayem()``), the general DH chain
(``Chain``, ``Dynamics``) and batch design evaluation (``evaluate``, ``Space``), all computed by
the Rust crates of this repository. Arrays are numpy float64; lengths are in each mechanism's
unit (the chain: metres; Lenarčič: units of h; Suh: mm), angles in radians.

>>> import numpy as np, shoulder_kinematics as sk
>>> arm = sk.Chain.korayem()
>>> arm.fk(np.zeros(6)).shape
(4, 4)
"""

from __future__ import annotations

import json as _json
import os as _os
from typing import Any, Mapping, Sequence, Union

import numpy as _np

from . import errors
from ._native import (
    MAX_BATCH,
    MAX_DOF,
    ActuatedArm,
    Chain,
    Dynamics as _Dynamics,
    ParallelShoulder,
    Space,
    __version__,
    evaluate,
    korayem_mjcf,
    mechanisms,
    metric_specs,
    paper_design,
)
from ._native import korayem_urdf as _korayem_urdf
from .errors import (
    ComputationError,
    ConvergenceError,
    InputError,
    InternalError,
    KinematicsError,
    SingularityError,
    UnreachableError,
)

PathLike = Union[str, "_os.PathLike[str]"]

def dynamics(
    chain: Chain,
    links: Sequence[Mapping[str, Any]],
    gravity: Sequence[float] = (0.0, 0.0, -9.80665),
) -> "_Dynamics":
    """A chain's dynamics from a list of link dicts: mass (kg), com (3,) in the link's DH frame
    (m) and inertia (3, 3) about the centre of mass (kg m²)."""
    masses = _np.array([l["mass"] for l in links], dtype=float)
    coms = _np.array([l["com"] for l in links], dtype=float).reshape(len(links), 3)
    inertias = _np.array([l["inertia"] for l in links], dtype=float).reshape(len(links), 3, 3)
    return _Dynamics(chain, masses, coms, inertias, _np.asarray(gravity, dtype=float))


Dynamics = _Dynamics


def korayem_dynamics(body: Mapping[str, Any] | None = None) -> "_Dynamics":
    """Korayem's arm with de Leva's inertias; ``body`` overrides mass_kg, height_m, sex
    ('male' or 'female') and include_hand."""
    return _Dynamics.korayem(None if body is None else _json.dumps(dict(body)))


def korayem_urdf(body: Mapping[str, Any] | None = None) -> str:
    """Korayem's arm as URDF text (as ``cargo xtask urdf korayem``)."""
    return _korayem_urdf(None if body is None else _json.dumps(dict(body)))


def mechanism(name: str, design: Any = None) -> Any:
    """The kinematics object of a mechanism by name or alias: 'parallel-shoulder'
    ('lenarcic'), 'actuated-arm' ('suh') or 'serial-arm-dh' ('korayem', the chain)."""
    if name in ("parallel-shoulder", "lenarcic"):
        return ParallelShoulder(design)
    if name in ("actuated-arm", "suh"):
        return ActuatedArm(design)
    if name in ("serial-arm-dh", "korayem"):
        if design is not None:
            raise InputError("serial-arm-dh: the Korayem chain takes no design here; use Chain.from_file")
        return Chain.korayem()
    raise InputError(f"unknown mechanism {name!r}; known: {', '.join(mechanisms())} (lenarcic, korayem, suh)")


def run_space(path: PathLike) -> dict:
    """Runs a space file as ``cargo xtask explore`` does, writing nothing: designs_csv,
    pareto_csv and summary."""
    return Space(path).run()


__all__ = [
    "MAX_BATCH",
    "MAX_DOF",
    "ActuatedArm",
    "Chain",
    "ComputationError",
    "ConvergenceError",
    "Dynamics",
    "InputError",
    "InternalError",
    "KinematicsError",
    "ParallelShoulder",
    "SingularityError",
    "Space",
    "UnreachableError",
    "__version__",
    "dynamics",
    "errors",
    "evaluate",
    "korayem_dynamics",
    "korayem_mjcf",
    "korayem_urdf",
    "mechanism",
    "mechanisms",
    "metric_specs",
    "paper_design",
    "run_space",
]
