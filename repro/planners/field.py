"""The artificial potential field in 3-D, Sec. 4.1 (Eqs. 6-17) with Sec. 4.2.2's rho0_i.

The module functions are the reference implementation, one per equation; they take points X
of shape (3,) or (n, 3) (m) and broadcast over them.  :class:`Field` is the copy the planners
run (batched for the 27 candidates, plain floats for one point), tested against them.

* Attraction, Eqs. (6)-(8): U_att = k rho^2 / 2 and F_att = k rho, directed from X at the
  target.  Eq. (8) says the angles are those of the line from X to "the obstacle centre";
  that is a copy of the repulsion's wording (Eq. 14) and is read as the target.
* Repulsion, Eqs. (9)-(14): from the closest point X_ij of each ball's surface (Eq. 10),
  U_rep = eta (1/rho - 1/rho0)^2 / 2 and F_rep = eta (1/rho - 1/rho0) / rho^2 within the
  influence distance rho0_i (Sec. 4.2.2: b r_i from the surface, or (b - 1) r_i when b r_i
  is read from the centre), measured from the surface, else 0.  The
  direction is e_i (Eq. 9), from the centre through X, so inside a ball it points outwards.
* Resultant, Eqs. (15)-(16): F is the vector sum and |F| its magnitude (Eq. 15 writes the
  scalar sum of the components, which is not a magnitude and can vanish for a large force).
* Eq. (17): the point step X + l F / |F|.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from ..kernels.field import FieldArrays
from ..world.obstacles import Ball, ball_arrays
from .params import PlannerParams

Array = npt.NDArray[np.float64]
EPS = 1e-12


def attraction(X: Array, Xg: Array, k_att: float) -> Array:
    """Eqs. (7)-(8): k rho towards the target, i.e. k (Xg - X), shape like X."""
    return k_att * (np.asarray(Xg, dtype=float) - np.asarray(X, dtype=float))


def repulsion(X: Array, centers: Array, radii: Array, rho0: Array, eta: float) -> Array:
    """Eqs. (9)-(14) summed over the balls, shape like X.

    ``centers`` (m, 3), ``radii`` (m,), ``rho0`` (m,) influence distances from the surface.
    """
    X = np.asarray(X, dtype=float)
    if len(radii) == 0:
        return np.zeros_like(X)
    diff = X[..., None, :] - centers  # (..., m, 3)
    dist = np.sqrt(np.sum(diff * diff, axis=-1))  # distance to the centres
    e = diff / np.maximum(dist, EPS)[..., None]  # Eq. (9)
    rho = np.maximum(np.abs(dist - radii), EPS)  # |X - X_ij| with X_ij of Eq. (10)
    mag = np.where(rho <= rho0, eta * (1.0 / rho - 1.0 / rho0) / rho**2, 0.0)  # Eq. (13)
    return np.sum(mag[..., None] * e, axis=-2)  # Eqs. (14), (16)


def resultant(
    X: Array, Xg: Array, centers: Array, radii: Array, rho0: Array, k_att: float, eta: float
) -> Array:
    """Eq. (16): the resultant force vector at X, shape like X."""
    return attraction(X, Xg, k_att) + repulsion(X, centers, radii, rho0, eta)


def magnitude(F: Array) -> Array:
    """|F|, the magnitude of the resultant (our reading of Eq. 15), shape X.shape[:-1]."""
    return np.sqrt(np.sum(np.asarray(F) ** 2, axis=-1))


def potential(
    X: Array, Xg: Array, centers: Array, radii: Array, rho0: Array, k_att: float, eta: float
) -> Array:
    """U_att + sum_i U_rep (Eqs. 6, 12), shape X.shape[:-1].  Its negative gradient is F
    outside the balls."""
    X = np.asarray(X, dtype=float)
    rho_g = np.linalg.norm(X - np.asarray(Xg, dtype=float), axis=-1)
    U = 0.5 * k_att * rho_g**2
    if len(radii):
        dist = np.linalg.norm(X[..., None, :] - centers, axis=-1)
        rho = np.maximum(np.abs(dist - radii), EPS)
        U = U + np.sum(np.where(rho <= rho0, 0.5 * eta * (1 / rho - 1 / rho0) ** 2, 0.0), axis=-1)
    return U


def eq17_step(X: Array, F: Array, l: float) -> Array:
    """Eq. (17): the next point X + l F / |F| (X itself where F = 0)."""
    mag = magnitude(F)[..., None]
    return np.asarray(X) + l * np.where(mag > EPS, F / np.maximum(mag, EPS), 0.0)


def influence_distances(radii: Array, b: float, rho0_from: str = "surface") -> Array:
    """Sec. 4.2.2: the rho0_i of Eqs. (12)-(13), measured from the ball's surface, m.

    ``rho0_from = "surface"``: rho0_i = b r_i beyond the surface.  ``"centre"``: the zone is
    the points within b r_i of the centre, so beyond the surface it reaches (b - 1) r_i.
    The one place where rho0_i is computed; every user calls it.
    """
    if rho0_from == "surface":
        return b * np.asarray(radii, dtype=float)
    if rho0_from == "centre":
        return (b - 1.0) * np.asarray(radii, dtype=float)
    raise ValueError(f"rho0_from must be 'surface' or 'centre', got {rho0_from!r}")


def inside_influence(X: Array, centers: Array, radii: Array, rho0: Array) -> Array:
    """Which balls have X within their influence zone (distance to surface <= rho0_i)."""
    dist = np.linalg.norm(np.asarray(X, dtype=float) - centers, axis=-1)
    return dist - radii <= rho0


class Field:
    """The obstacles as the potential sees them: balls plus any invisible obstacle, with
    their influence distances rho0_i (Sec. 4.2.2, :func:`influence_distances`)."""

    def __init__(self, balls: tuple[Ball, ...], params: PlannerParams, invisible: Ball | None):
        extra = (invisible,) if invisible is not None else ()
        self.centers, self.radii = ball_arrays(tuple(balls) + extra)
        self.rho0 = influence_distances(self.radii, params.b, params.rho0_from)
        n = len(balls)
        if not params.rho0_variable and n:  # Sec. 4.2.2's "normal case": one rho0 for all
            mean = float(np.mean(self.radii[:n]))
            self.rho0[:] = influence_distances([mean], params.b, params.rho0_from)[0]
        if params.repulse_inflated:  # Sec. 3.2's inflated balls repel from their surface
            self.radii[:n] += params.link_radius
        if invisible is not None and params.invisible_rho0 > 0:  # its own reach (Sec. 4.2.3)
            self.rho0[-1] = params.invisible_rho0
        self.inv_rho0 = 1.0 / self.rho0
        self.k_att = params.k_att
        self.eta = params.eta
        self.arrays = FieldArrays(
            self.centers, self.radii, self.rho0, float(self.k_att), float(self.eta)
        )
        """The field as the compiled kernels take it."""
        # plain-float copies for the one-point-at-a-time path of Sec. 4.2.1
        self._py = [
            (float(c[0]), float(c[1]), float(c[2]), float(r), float(r0))
            for c, r, r0 in zip(self.centers, self.radii, self.rho0, strict=True)
        ]

    def forces(self, X: Array, Xg: Array) -> Array:
        """Resultant force vectors at points X (n, 3) for target Xg (3,), Eq. (16)."""
        F = self.k_att * (Xg - X)
        if len(self.radii):
            diff = X[:, None, :] - self.centers  # (n, m, 3)
            dist = np.sqrt((diff * diff).sum(axis=2))
            rho = np.maximum(np.abs(dist - self.radii), 1e-12)
            w = (self.eta * (1.0 / rho - self.inv_rho0) / (rho * rho)) / np.maximum(dist, 1e-12)
            w[rho > self.rho0] = 0.0
            F += (w[:, None, :] @ diff)[:, 0, :]
        return F

    def force_py(self, x: float, y: float, z: float, g: tuple[float, float, float]):
        """The same resultant at one point in plain floats (fast for one point)."""
        k = self.k_att
        fx, fy, fz = k * (g[0] - x), k * (g[1] - y), k * (g[2] - z)
        eta = self.eta
        for cx, cy, cz, r, r0 in self._py:
            dx, dy, dz = x - cx, y - cy, z - cz
            dist = math.sqrt(dx * dx + dy * dy + dz * dz)
            rho = max(abs(dist - r), 1e-12)
            if rho <= r0:
                mag = eta * (1.0 / rho - 1.0 / r0) / (rho * rho) / max(dist, 1e-12)
                fx += mag * dx
                fy += mag * dy
                fz += mag * dz
        return fx, fy, fz


def goal_warnings(balls: tuple[Ball, ...], goal: Array, params: PlannerParams) -> list[str]:
    """Sec. 4.2.2 check: a goal inside an influence zone is no longer the potential's minimum."""
    out = []
    rho0s = influence_distances([b.radius for b in balls], params.b, params.rho0_from)
    label = "b*r" if params.rho0_from == "surface" else "(b-1)*r"
    for i, b in enumerate(balls):
        gap = float(np.linalg.norm(goal - b.c)) - b.radius
        rho0 = float(rho0s[i])
        if gap <= rho0:
            out.append(
                f"goal lies inside the influence zone of ball {i} ({gap:.3f} m from its surface, "
                f"rho0 = {label} = {rho0:.3f} m): the goal is not the potential's minimum there"
            )
    return out
