"""Bloch quantum genetic algorithm (Li & Li, 2008), the small displacement of Sec. 4.2.4.

Each chromosome is a string of n qubits, qubit j having Bloch angles (phi_j, theta_j).  Its
Bloch coordinates (cos phi sin theta, sin phi sin theta, cos theta) are three points of
[-1, 1]^n, so every chromosome carries three candidate solutions, mapped linearly to the
search box.  Following the paper's steps (1)-(9):

(1) initialise phi ~ U(0, 2 pi), theta ~ U(0, pi); (2) map to solutions; (3) evaluate the
fitness, noting the generation's best solution BX and chromosome BC; (4) the first BX, BC
are the global GX, GC; (5) rotate every qubit towards GC's qubits by a fixed angle step and
mutate; (6) map again; (7) keep the global best monotone: GX <- BX only when BX is better
(the paper's step 7 reads the assignment the other way round, which would let the global
best get worse); (8) stop after the last generation; (9) the caller applies GX.

Mutation is Li & Li's quantum NOT on the Bloch sphere: (phi, theta) -> (pi/2 - phi,
pi/2 - theta), applied to each qubit with the mutation probability.

Steps (2)/(6) and (5) run compiled (:func:`repro.kernels.jump.bloch_solutions`,
:func:`repro.kernels.jump.rotate_and_mutate`); :func:`bloch_reference` and
:func:`rotate_reference` are the numpy forms they are tested against.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ...kernels.jump import bloch_solutions, rotate_and_mutate

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class BQGAResult:
    """Every solution evaluated, best first: ``solutions`` (k, n) and ``fitness`` (k,)."""

    solutions: Array
    fitness: Array
    generations: int

    @property
    def best(self) -> Array:
        return self.solutions[0]


def bqga_minimise(
    fitness: Callable[[Array], Array],
    lower: Array,
    upper: Array,
    population: int,
    generations: int,
    rotation: float,
    mutation: float,
    rng: np.random.Generator,
) -> BQGAResult:
    """Minimise ``fitness`` (batched: (k, n) -> (k,), inf for infeasible) over the box."""
    lower = np.asarray(lower, dtype=float)
    upper = np.asarray(upper, dtype=float)
    n = len(lower)
    phi = rng.uniform(0.0, 2.0 * np.pi, (population, n))  # step (1)
    theta = rng.uniform(0.0, np.pi, (population, n))
    g_phi = g_theta = None
    g_fit = np.inf
    seen_x, seen_f = [], []
    for _ in range(generations + 1):
        # step (2)/(6): Bloch coordinates -> three solutions per chromosome
        x = bloch_solutions(phi, theta, lower, upper)
        f = np.asarray(fitness(x), dtype=float)  # step (3)
        seen_x.append(x)
        seen_f.append(f)
        b = int(np.argmin(f))
        if f[b] < g_fit or g_phi is None:  # steps (4) and (7), monotone
            g_fit = float(f[b])
            c = b % population
            g_phi, g_theta = phi[c].copy(), theta[c].copy()
        # step (5): rotate towards the global best chromosome, then mutate
        flip = rng.random((population, n)) < mutation
        phi, theta = rotate_and_mutate(phi, theta, g_phi, g_theta, rotation, flip)
    X = np.concatenate(seen_x)
    F = np.concatenate(seen_f)
    order = np.lexsort((np.arange(len(F)), F))
    return BQGAResult(X[order], F[order], generations)


def bloch_reference(phi: Array, theta: Array, lower: Array, upper: Array) -> Array:
    """Steps (2)/(6) in numpy: the three solutions (3P, n) of each chromosome."""
    u = np.concatenate([np.cos(phi) * np.sin(theta), np.sin(phi) * np.sin(theta), np.cos(theta)])
    return lower + 0.5 * (u + 1.0) * (upper - lower)


def rotate_reference(
    phi: Array, theta: Array, g_phi: Array, g_theta: Array, rotation: float, flip: Array
) -> tuple[Array, Array]:
    """Step (5) in numpy: rotate towards the global best chromosome, then mutate."""
    dphi = np.angle(np.exp(1j * (g_phi - phi)))  # shortest signed angle
    phi = phi + rotation * np.sign(dphi)
    theta = theta + rotation * np.sign(g_theta - theta)
    return np.where(flip, 0.5 * np.pi - phi, phi), np.where(flip, 0.5 * np.pi - theta, theta)
