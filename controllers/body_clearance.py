"""The arm's links kept off the robot's own body (neoDavid's torso and head): one inequality
row of the IK's QP per (arm link, body link) pair of collision geometries, a velocity damper
(Faverjon and Tournassoud, 1987; the form of mink's ``CollisionAvoidanceLimit``):

    ḋ = nᵀ J_p q̇ ≥ -ξ max(d - d_s, 0) / (d_i - d_s)   for a pair at distance d < d_i,

with ``d`` [m] the pair's distance (Pinocchio's ``computeDistance``, coal), ``p`` the arm link's
nearest point, ``n`` the unit vector from the body's nearest point to it (world axes), ``J_p
= J_v - [p - o]× J_ω`` the Jacobian of the arm-fixed point at ``p`` (``o`` its joint's origin),
``ξ`` [m/s] the approach speed allowed at ``d_i`` [m] (the influence distance), falling to 0
at ``d_s`` [m] (the clearance kept). A pair already closer than ``d_s`` may not get closer
(the bound is 0, never positive: the QP stays feasible at ``q̇ = 0``). A pair farther than
``d_i`` leaves its row free (``h = +inf``). The body's links do not move (no active joint
carries them). In ``G q̇ ≤ h`` form: ``G = -nᵀ J_p``, ``h = ξ max(d - d_s, 0) / (d_i - d_s)``.

The arm's links are those whose geometry hangs on an arm joint (upper arm to palm); the
fingers are left out (the hand's palm stands for them), and so is a pair whose distance no
joint changes (a sphere at the shoulder's centre).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
import pinocchio as pin
from fingerflow.controllers.params import IKParams

from fingerflow._checks import FloatArray
from fingerflow._jit import jit

GJK_TOLERANCE = 1e-9  # [m]: the pairs' distances to this, so that their derivatives are smooth
IntArray = npt.NDArray[np.intp]
BoolArray = npt.NDArray[np.bool_]


class BodyClearance:
    """The rows ``G q̇ ≤ h`` that keep the arm's links ``clearance`` [m] off the body's
    (module docstring), for a reduced Pinocchio model of the active joints.

    Args:
        model: the reduced model (the IK's); ``geometry`` its collision geometry.
        full_model: the robot's whole model, where each link still hangs on its own joint.
        arm_joints: names of the joints that carry the arm's links (active or locked).
        body_links: URDF link names of the body to keep clear of.
        order: the model's velocity index of each active joint, in the IK's order.
        params: the IK's ``body_clearance``, ``body_influence``, ``body_approach_speed``:
            ``d_s`` [m], ``d_i`` [m], ``ξ`` [m/s] (checked there).
    """

    def __init__(
        self,
        model: pin.Model,
        geometry: pin.GeometryModel,
        full_model: pin.Model,
        arm_joints: tuple[str, ...],
        body_links: tuple[str, ...],
        order: IntArray,
        params: IKParams,
    ) -> None:
        self.model, self.geometry = model, geometry
        self.data = model.createData()
        self.clearance, self.influence = params.body_clearance, params.body_influence
        self.approach_speed = params.body_approach_speed
        self._order = np.asarray(order, dtype=np.intp)
        links = [model.frames[g.parentFrame].name for g in geometry.geometryObjects]
        known = set(links)
        missing = [name for name in body_links if name not in known]
        if missing:
            raise ValueError(
                f"robot.frames.body: link {missing[0]!r} has no collision geometry; links: {sorted(known)}"
            )
        arm_links = {full_model.frames[i].name for i in range(full_model.nframes)
                     if full_model.frames[i].type == pin.FrameType.BODY
                     and full_model.names[full_model.frames[i].parentJoint] in arm_joints}  # fmt: skip
        arm = [i for i, link in enumerate(links) if link in arm_links and link not in body_links]
        body = [i for i, link in enumerate(links) if link in body_links]
        pairs = [(a, b) for a in arm for b in body if _moves(model, geometry, a, b)]
        for a, b in pairs:
            geometry.addCollisionPair(pin.CollisionPair(a, b))
        self.pairs = tuple((geometry.geometryObjects[a].name, geometry.geometryObjects[b].name) for a, b in pairs)
        self.geometry_data = pin.GeometryData(geometry)
        for request in self.geometry_data.distanceRequests:  # GJK's default 1e-6 m makes ḋ noisy
            request.gjk_tolerance = GJK_TOLERANCE
        self._results = list(self.geometry_data.distanceResults)  # live views of the pairs' results
        self._moved = np.zeros((len(pairs), model.nv), dtype=np.bool_)  # joints that move each arm link
        for k, (a, _) in enumerate(pairs):
            for joint in model.supports[geometry.geometryObjects[a].parentJoint]:
                if joint > 0:
                    self._moved[k, model.joints[joint].idx_v] = True
        self._points = np.zeros((len(pairs), 3, 3))  # nearest points on the arm, on the body, the normal
        self.k = len(pairs)
        self.distances = np.full(self.k, np.inf)  # of the last call [m]

    def rows(self, q: FloatArray, G: FloatArray, h: FloatArray) -> None:
        """Fill ``G`` (k, n) and ``h`` (k,) at the model configuration ``q`` [rad]; the pairs'
        distances [m] are left in :attr:`distances`."""
        G[:] = 0.0
        h[:] = np.inf
        if not self.k:
            return
        model, data = self.model, self.data
        pin.computeJointJacobians(model, data, q)  # the one forward pass: placements and data.J
        pin.updateGeometryPlacements(model, data, self.geometry, self.geometry_data)
        pin.computeDistances(self.geometry, self.geometry_data)
        results, distances = self._results, self.distances
        for k, result in enumerate(results):
            distances[k] = result.min_distance
        near = np.flatnonzero(distances < self.influence).tolist()
        if not near:
            return
        points = self._points
        for k in near:
            result = results[k]
            points[k, 0], points[k, 1] = result.getNearestPoint1(), result.getNearestPoint2()
            points[k, 2] = result.normal
        clearance_rows(np.asarray(near, dtype=np.intp), distances, points, data.J, self._moved, self._order,
                       self.clearance, self.influence, self.approach_speed, G, h)  # fmt: skip


@jit
def clearance_rows(
    near: IntArray,
    distances: FloatArray,
    points: FloatArray,
    jacobian: FloatArray,
    moved: BoolArray,
    order: IntArray,
    clearance: float,
    influence: float,
    speed: float,
    G: FloatArray,
    h: FloatArray,
) -> None:
    """The rows of the pairs ``near`` (module docstring): ``points[k]`` holds the arm's and the
    body's nearest points and the solver's normal (arm to body) [m, world axes], ``jacobian``
    Pinocchio's ``data.J`` (WORLD: the twist at the world's origin), ``moved[k, j]`` whether
    model joint ``j`` moves pair ``k``'s arm link; ``G[k] = -nᵀ J_p`` with ``J_p = J_v -
    [p]× J_ω`` (columns in the IK's ``order``), ``h[k] = ξ max(d - d_s, 0) / (d_i - d_s)``."""
    span = influence - clearance
    for k in near:
        p = points[k, 0]
        g1, g2, g3 = p[0] - points[k, 1, 0], p[1] - points[k, 1, 1], p[2] - points[k, 1, 2]
        size = math.sqrt(g1 * g1 + g2 * g2 + g3 * g3)
        if size > 1e-9:
            n1, n2, n3 = g1 / size, g2 / size, g3 / size
        else:  # touching: the solver's normal points from the arm to the body
            n1, n2, n3 = -points[k, 2, 0], -points[k, 2, 1], -points[k, 2, 2]
        for i in range(order.shape[0]):
            j = order[i]
            if not moved[k, j]:
                G[k, i] = 0.0
                continue
            w1, w2, w3 = jacobian[3, j], jacobian[4, j], jacobian[5, j]
            v1 = jacobian[0, j] + w2 * p[2] - w3 * p[1]  # v_O + ω × p
            v2 = jacobian[1, j] + w3 * p[0] - w1 * p[2]
            v3 = jacobian[2, j] + w1 * p[1] - w2 * p[0]
            G[k, i] = -(n1 * v1 + n2 * v2 + n3 * v3)
        h[k] = speed * max(distances[k] - clearance, 0.0) / span


def _moves(model: pin.Model, geometry: pin.GeometryModel, arm: int, body: int, samples: int = 8) -> bool:
    """Whether the pair's distance changes with the joints (a sphere at the shoulder's centre
    keeps its distance: its row would be zero), over a few fixed configurations in the limits."""
    probe = pin.GeometryModel()
    probe.addGeometryObject(geometry.geometryObjects[arm])
    probe.addGeometryObject(geometry.geometryObjects[body])
    probe.addCollisionPair(pin.CollisionPair(0, 1))
    data, gdata = model.createData(), pin.GeometryData(probe)
    lower, upper = np.maximum(model.lowerPositionLimit, -3.0), np.minimum(model.upperPositionLimit, 3.0)
    seen = []
    for q in np.random.default_rng(0).uniform(lower, upper, (samples, model.nq)):
        pin.computeDistances(model, data, probe, gdata, q)
        seen.append(gdata.distanceResults[0].min_distance)
    return float(np.ptp(seen)) > 1e-9
