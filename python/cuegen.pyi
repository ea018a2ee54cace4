"""Kinematic chains of driving-simulator motion systems and MPC motion
cueing (Rust, through PyO3), with numpy arrays in and out.

Outputs y = [f_x, f_y, f_z, omega_x, omega_y, omega_z]: specific force at
the driver's head (m/s², gravity included, f_z = +9.81 at rest) and body
rates (rad/s), body frame x forward, y left, z up. Bad input raises
ValueError, a failure inside the library RuntimeError, with the messages
of the command-line tool.
"""

from os import PathLike
from typing import Any, Literal, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[npt.ArrayLike, Sequence[float]]
Mode = Literal["rti", "sqp", "lti", "mrp"]

MAX_DOF: int
"""Most DoF of a chain the MPC runs (the length of the C command arrays)."""

class Chain:
    """A kinematic chain in its exact variant: a preset's generated code or
    a configuration file's chain through the tape interpreter."""

    @staticmethod
    def preset(name: str) -> "Chain":
        """A built-in preset: hexapod, ruby-space, sapphire-space, moog-class."""
    @staticmethod
    def from_config(path: Union[str, PathLike[str]]) -> "Chain":
        """A TOML configuration file; its [mpc] table sets Mpc(chain)'s defaults."""
    @property
    def name(self) -> str:
        """The chain's name."""
    @property
    def dof(self) -> int:
        """Number of degrees of freedom."""
    @property
    def dof_names(self) -> list[str]:
        """DoF names in chain order."""
    def eval(
        self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """y (6,) and the dense Jacobian dy/d[q, qd, qdd] (6, 3*dof)."""

class Command:
    """One MPC step's command."""

    @property
    def qdd(self) -> npt.NDArray[np.float64]:
        """Accelerations to apply for dt (dof,), within the limits."""
    @property
    def q_next(self) -> npt.NDArray[np.float64]:
        """Positions after dt under qdd (dof,)."""
    @property
    def qd_next(self) -> npt.NDArray[np.float64]:
        """Velocities after dt under qdd (dof,)."""
    @property
    def status(self) -> Literal["solved", "reduced-accuracy", "fallback"]:
        """How the command was obtained."""
    @property
    def fallback(self) -> Optional[str]:
        """Why the step fell back (non-finite-reference, solver-failed, ...), or None."""

class Mpc:
    """Model-predictive motion cueing on a chain.

    Keyword arguments are the fields of a configuration file's [mpc] table
    in its units: horizon, dt, blocking, weights (a dict of weight names to
    a number or three), false_rotation_limit (°/s), false_rotation_penalty,
    sqp_max_iterations, sqp_tolerance, solver_max_iterations,
    solver_tolerance, iterative_refinement. Each goes over the chain's own
    settings (its configuration's [mpc] table) key by key, a weights key
    over that weight alone, as the command line's flags do; without any:
    the chain's own settings.
    """

    def __init__(self, chain: Chain, *, mode: Mode = "rti", **settings: Any) -> None: ...
    @property
    def horizon(self) -> int:
        """Horizon in steps: the rows of a full reference window."""
    @property
    def dt(self) -> float:
        """Controller step, s."""
    def step(self, q: ArrayLike, qd: ArrayLike, reference: ArrayLike) -> Command:
        """One step from the measured state on the reference window (rows, 6)."""

def cue(
    preset: Optional[str] = None,
    scenario: Optional[str] = None,
    mode: Literal["rti", "sqp", "lti", "mrp", "washout", "washout-oracle"] = "rti",
    *,
    config: Optional[Union[str, PathLike[str]]] = None,
    input: Optional[Union[str, PathLike[str]]] = None,
    **settings: Any,
) -> dict[str, Any]:
    """A closed-loop run as `cuegen cue`: arrays t, q, qd, qdd, f,
    f_reference, omega, omega_reference, the dof_names and the summary
    (the object `cuegen cue --json` prints). Keyword settings go over the
    chain's own key by key, as for Mpc and the command line's flags."""
