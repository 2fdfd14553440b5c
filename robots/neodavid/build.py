"""Build ``neodavid.urdf`` from ``design.yaml``: the one source of the neoDavid model.

    python -m fingerflow.robots.neodavid.build     # rewrite neodavid.urdf

Every link frame is aligned with the world frame at the zero configuration (arm hanging,
palm facing +y), except the hand frame ``{H}`` (``hand``), the finger bases and the camera.
Collision and visual geometry are primitives: cylinders and spheres (capsule-like
phalanges of radius ``finger_radius``), a disc-shaped palm and a box torso.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from fingerflow.robots.urdf import Shape, UrdfWriter, cylinder_inertia, rot_axis, rot_z, rpy_of

from fingerflow._yaml import Fields, load_mapping

HERE = Path(__file__).resolve().parent
DESIGN = HERE / "design.yaml"
URDF = HERE / "neodavid.urdf"
FINGERS = ("thumb", "index", "middle", "ring", "little")
FLEXION = ("mcp", "pip", "dip")
COLOURS = {"body": "0.75 0.75 0.78 1", "hand": "0.25 0.25 0.28 1", "camera": "0.1 0.1 0.1 1"}


ALONG_X = (0.0, math.pi / 2, 0.0)  # turns a cylinder's z axis onto the link's x axis


def _arm(w: UrdfWriter, d: Fields) -> None:
    torso = Fields(d.raw("torso"), "design.torso")
    size, centre, mass = torso.vector("size", 3), torso.vector("centre", 3), torso.number("mass", minimum=0.0)
    torso.done()
    box_inertia = tuple(mass * (size[(i + 1) % 3] ** 2 + size[(i + 2) % 3] ** 2) / 12 for i in range(3))
    w.link("base", mass, centre, box_inertia, shapes=(Shape("box", tuple(size), tuple(centre)),))

    head = Fields(d.raw("head"), "design.head")
    h_centre, h_radius, h_mass = head.vector("centre", 3), head.number("radius", minimum=0.0), head.number("mass")
    head.done()
    w.link("head", h_mass, inertia=(0.4 * h_mass * h_radius**2,) * 3, shapes=(Shape("sphere", (h_radius,)),))
    w.joint("head_joint", "fixed", "base", "head", xyz=h_centre)

    camera = Fields(d.raw("camera"), "design.camera")
    c_pos, pitch = camera.vector("position", 3), math.radians(camera.number("pitch_deg"))
    camera.done()
    z_c = np.array([math.cos(pitch), 0.0, -math.sin(pitch)])
    x_c = np.array([0.0, -1.0, 0.0])
    r_c = np.column_stack([x_c, np.cross(z_c, x_c), z_c])
    w.link("camera", 0.05, shapes=(Shape("box", (0.03, 0.1, 0.03)),), colour="camera")
    w.joint("camera_joint", "fixed", "head", "camera", xyz=c_pos - h_centre, rpy=rpy_of(r_c))

    shoulder = d.vector("shoulder", 3)
    upper, forearm, wrist = (Fields(d.raw(k), f"design.{k}") for k in ("upper_arm", "forearm", "wrist"))
    l_u, r_u, m_u = upper.number("length"), upper.number("radius"), upper.number("mass")
    l_f, r_f, m_f = forearm.number("length"), forearm.number("radius"), forearm.number("mass")
    r_w, m_w = wrist.number("radius"), wrist.number("mass")
    for f in (upper, forearm, wrist):
        f.done()
    m_s = d.number("shoulder_links_mass", minimum=0.0)
    joints = d.raw("arm_joints")
    spec = {}
    for i, raw in enumerate(joints):
        j = Fields(raw, f"design.arm_joints[{i}]")
        name = j.raw("name")
        spec[name] = (
            j.vector("axis", 3),
            (j.number("lower"), j.number("upper"), j.number("velocity", minimum=0.0), j.number("effort", minimum=0.0)),
        )
        j.done()
    chain = [  # joint, parent, child, origin in parent, child mass, com, inertia, shapes
        ("shoulder_1", "base", "shoulder_link_1", shoulder, m_s, (0, 0, 0), (1e-3,) * 3, ()),
        ("shoulder_2", "shoulder_link_1", "shoulder_link_2", (0, 0, 0), m_s, (0, 0, 0), (1e-3,) * 3, ()),
        (
            "shoulder_3",
            "shoulder_link_2",
            "upper_arm",
            (0, 0, 0),
            m_u,
            (0, 0, -l_u / 2),
            cylinder_inertia(m_u, r_u, l_u),
            (Shape("sphere", (r_u * 1.1,)), Shape("cylinder", (r_u, l_u), (0, 0, -l_u / 2))),
        ),
        ("elbow", "upper_arm", "elbow_link", (0, 0, -l_u), 0.2, (0, 0, 0), (1e-4,) * 3, (Shape("sphere", (r_u,)),)),
        (
            "forearm",
            "elbow_link",
            "forearm_link",
            (0, 0, 0),
            m_f,
            (0, 0, -l_f / 2),
            cylinder_inertia(m_f, r_f, l_f),
            (Shape("cylinder", (r_f, l_f - r_w), (0, 0, -(l_f - r_w) / 2)),),
        ),
        (
            "wrist_1",
            "forearm_link",
            "wrist_link",
            (0, 0, -l_f),
            m_w,
            (0, 0, 0),
            (0.4 * m_w * r_w**2,) * 3,
            (Shape("sphere", (r_w,)),),
        ),
        ("wrist_2", "wrist_link", "wrist_2_link", (0, 0, 0), 0.05, (0, 0, 0), (1e-5,) * 3, ()),
    ]
    if [c[0] for c in chain] != list(spec):
        raise ValueError(f"design.arm_joints: names must be {[c[0] for c in chain]}, got {list(spec)}")
    for name, parent, child, origin, mass_c, com, inertia, shapes in chain:
        w.link(child, mass_c, com, inertia, shapes=shapes)
        axis, limits = spec[name]
        w.joint(name, "revolute", parent, child, xyz=origin, axis=axis, limits=limits, damping=0.5)


def _hand(w: UrdfWriter, d: Fields) -> None:
    hand = Fields(d.raw("hand"), "design.hand")
    offset = hand.number("wrist_offset")
    palm = Fields(hand.raw("palm"), "design.hand.palm")
    p_radius, p_thick = palm.number("radius", minimum=0.0), palm.number("thickness", minimum=0.0)
    p_height, p_mass = palm.number("height"), palm.number("mass", minimum=0.0)
    palm.done()
    # {H} in the wrist frame at the zero configuration: x1 = -z, x2 = -x, x3 = +y.
    r_h = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]])
    origin_h = r_h @ np.array([offset, 0.0, -p_height])
    w.link(
        "hand",
        p_mass,
        (0, 0, p_height),
        cylinder_inertia(p_mass, p_radius, p_thick),
        shapes=(Shape("cylinder", (p_radius, p_thick), (0, 0, p_height)),),
        colour="hand",
    )
    w.joint("hand_joint", "fixed", "wrist_2_link", "hand", xyz=origin_h, rpy=rpy_of(r_h))

    radius = hand.number("finger_radius", minimum=0.0, exclusive=True)
    density = hand.number("phalanx_density", minimum=0.0, exclusive=True)
    velocity = hand.number("finger_velocity", minimum=0.0)
    effort = Fields(hand.raw("finger_effort"), "design.hand.finger_effort")
    e_ab, e_flex = effort.number("abduction"), effort.number("flexion")
    effort.done()
    flexion = Fields(hand.raw("flexion"), "design.hand.flexion")
    flex_limits = {k: flexion.vector(k, 2) for k in FLEXION}
    flexion.done()
    fingers = Fields(hand.raw("fingers"), "design.hand.fingers")
    for finger in FINGERS:
        f = Fields(fingers.raw(finger), f"design.hand.fingers.{finger}")
        alpha = math.radians(f.number("alpha_deg"))
        lengths = f.vector("lengths", 3)
        ab = f.vector("abduction", 2)
        on_knot = f.number("on_knot")
        axis = f.vector("abduction_axis", 3)
        axis = axis / np.linalg.norm(axis)
        f.done()
        base = (p_radius * math.cos(alpha), p_radius * math.sin(alpha), p_height)
        # Joint frame at zero abduction: the frame on the knot turned by -on_knot about the
        # axis, so that the joint at `on_knot` puts the finger back on its knot.
        on_frame = rot_z(alpha) @ rot_axis(axis, -on_knot)
        w.link(f"{finger}_metacarpal", 0.005, colour="hand")
        w.joint(
            f"{finger}_abduction",
            "revolute",
            "hand",
            f"{finger}_metacarpal",
            xyz=base,
            rpy=rpy_of(on_frame),
            axis=axis,
            limits=(ab[0], ab[1], velocity, e_ab),
            damping=0.01,
        )
        parent = f"{finger}_metacarpal"
        for j, (segment, length) in enumerate(zip(("proximal", "middle", "distal"), lengths, strict=True)):
            child = f"{finger}_{segment}"
            reach = length / 2 if segment == "distal" else length  # the tip is the hull's ellipse
            shapes = [Shape("sphere", (radius,)), Shape("cylinder", (radius, reach), (reach / 2, 0, 0), ALONG_X)]
            if segment == "distal":
                # Ellipse of the hull tip (semi-axes length/2, radius): a sphere at its centre
                # and its osculating sphere at the vertex, so the tip stays inside it.
                tip = min(radius, radius**2 / reach)
                shapes += [Shape("sphere", (radius,), (reach, 0, 0)), Shape("sphere", (tip,), (length - tip, 0, 0))]
            mass = density * math.pi * radius**2 * length
            w.link(
                child,
                mass,
                (length / 2, 0, 0),
                cylinder_inertia(mass, radius, length),
                ALONG_X,
                shapes=tuple(shapes),
                colour="hand",
            )
            joint = FLEXION[j]
            w.joint(
                f"{finger}_{joint}",
                "revolute",
                parent,
                child,
                xyz=(0, 0, 0) if j == 0 else (lengths[j - 1], 0, 0),
                axis=(0, -1, 0),
                limits=(flex_limits[joint][0], flex_limits[joint][1], velocity, e_flex),
                damping=0.01,
            )
            parent = child
        w.link(f"{finger}_tip", 0.001, inertia=(1e-8,) * 3)
        w.joint(f"{finger}_tip_joint", "fixed", parent, f"{finger}_tip", xyz=(lengths[2], 0, 0))
    fingers.done()
    hand.done()


def build_urdf(design: Path = DESIGN) -> str:
    """The URDF text for ``design.yaml`` (deterministic, so the committed file can be checked)."""
    d = Fields(load_mapping(design), "design")
    w = UrdfWriter("neodavid", COLOURS)
    _arm(w, d)
    _hand(w, d)
    d.done()
    return w.text()


def main() -> None:
    URDF.write_text(build_urdf())
    print(f"wrote {URDF}")


if __name__ == "__main__":
    main()
