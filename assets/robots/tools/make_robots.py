#!/usr/bin/env python3
"""Writes teachbench's bundled robot URDFs and OBJ meshes (assets/robots/).

Our own simple models built from primitives, with the real robots' public
joint axes, offsets and limits. Masses are close to the real robots' link
masses; inertias are those of the primitive shapes at those masses.
Run from anywhere: python3 assets/robots/tools/make_robots.py
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)  # assets/robots
PI = math.pi
HALF_PI = math.pi / 2


def f(x):
    """Shortest round-trip text for a float (2.08567 stays 2.08567)."""
    if abs(x) < 1e-15:
        return "0"
    r = repr(float(x))
    return r[:-2] if r.endswith(".0") else r


def v3(v):
    return " ".join(f(x) for x in v)


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def norm(a):
    return math.sqrt(sum(x * x for x in a))


def seg_rpy(d):
    """rpy turning +z onto direction d: R = Rz(yaw) Ry(pitch)."""
    n = norm(d)
    pitch = math.acos(max(-1.0, min(1.0, d[2] / n)))
    yaw = math.atan2(d[1], d[0]) if abs(d[0]) + abs(d[1]) > 1e-12 else 0.0
    return [0.0, pitch, yaw]


def lerp(a, b, t):
    return [a[i] + (b[i] - a[i]) * t for i in range(3)]


# ---- shapes: each returns (urdf geometry xml, inertia about centre (ixx,iyy,izz)) per mass

def box(size):
    x, y, z = size
    return ('<box size="%s"/>' % v3(size),
            lambda m: (m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12))


def cyl(r, l):
    return ('<cylinder radius="%s" length="%s"/>' % (f(r), f(l)),
            lambda m: (m * (3 * r * r + l * l) / 12, m * (3 * r * r + l * l) / 12, m * r * r / 2))


def sph(r):
    return ('<sphere radius="%s"/>' % f(r),
            lambda m: (0.4 * m * r * r,) * 3)


def mesh(uri, scale, inertia_like):
    return ('<mesh filename="%s" scale="%s"/>' % (uri, v3(scale)), inertia_like[1])


class Part:
    """One primitive placed in a link frame."""

    def __init__(self, shape, xyz=(0, 0, 0), rpy=(0, 0, 0), material=None, collide=True,
                 collision_shape=None):
        self.shape, self.xyz, self.rpy = shape, list(xyz), list(rpy)
        self.material, self.collide = material, collide
        self.collision_shape = collision_shape or shape


def segment(a, b, r, material, shrink=0.0):
    """Cylinder from point a to point b (link frame); the collision cylinder
    is `shrink` m shorter at each end so it stays clear of the neighbours'."""
    d = sub(b, a)
    l = norm(d)
    cl = max(l - 2 * shrink, 0.2 * l)
    return Part(cyl(r, l), lerp(a, b, 0.5), seg_rpy(d), material,
                collision_shape=cyl(r * 0.9, cl))


def origin(xyz, rpy):
    return '<origin xyz="%s" rpy="%s"/>' % (v3(xyz), v3(rpy))


def link_xml(name, mass, parts, inertial_part=None, materials_inline=None):
    out = ['  <link name="%s">' % name]
    ip = inertial_part or (parts[0] if parts else None)
    if mass > 0 and ip is not None:
        ixx, iyy, izz = ip.shape[1](mass)
        out.append('    <inertial>')
        out.append('      ' + origin(ip.xyz, ip.rpy))
        out.append('      <mass value="%s"/>' % f(mass))
        out.append('      <inertia ixx="%s" ixy="0" ixz="0" iyy="%s" iyz="0" izz="%s"/>'
                   % (f(round(ixx, 9)), f(round(iyy, 9)), f(round(izz, 9))))
        out.append('    </inertial>')
    for p in parts:
        out.append('    <visual>')
        out.append('      ' + origin(p.xyz, p.rpy))
        out.append('      <geometry>%s</geometry>' % p.shape[0])
        if p.material:
            if p.material.startswith("rgba:"):
                out.append('      <material name="%s_color"><color rgba="%s"/></material>'
                           % (name, p.material[5:]))
            else:
                out.append('      <material name="%s"/>' % p.material)
        out.append('    </visual>')
    for p in parts:
        if not p.collide:
            continue
        out.append('    <collision>')
        out.append('      ' + origin(p.xyz, p.rpy))
        out.append('      <geometry>%s</geometry>' % p.collision_shape[0])
        out.append('    </collision>')
    out.append('  </link>')
    return "\n".join(out)


def joint_xml(name, jtype, parent, child, xyz, rpy=(0, 0, 0), axis=None, limit=None,
              damping=None):
    out = ['  <joint name="%s" type="%s">' % (name, jtype),
           '    <parent link="%s"/>' % parent,
           '    <child link="%s"/>' % child,
           '    ' + origin(xyz, rpy)]
    if axis is not None:
        out.append('    <axis xyz="%s"/>' % v3(axis))
    if limit is not None:
        lo, hi, effort, vel = limit
        out.append('    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>'
                   % (f(lo), f(hi), f(effort), f(vel)))
    if damping is not None:
        out.append('    <dynamics damping="%s"/>' % f(damping))
    out.append('  </joint>')
    return "\n".join(out)


def materials_xml(mats):
    return "\n".join('  <material name="%s"><color rgba="%s"/></material>' % (n, c)
                     for n, c in mats)


def write(path, robot, body, note):
    text = ('<?xml version="1.0"?>\n'
            '<!-- %s\n'
            '     Generated by assets/robots/tools/make_robots.py: edit that script and rerun. -->\n'
            '<robot name="%s">\n%s\n</robot>\n' % (note, robot, body))
    full = os.path.join(ROOT, path)
    os.makedirs(os.path.dirname(full), exist_ok=True)
    with open(full, "w") as fh:
        fh.write(text)


def write_ellipsoid_obj(path, radii, slices, stacks, comment):
    """UV ellipsoid centred at the origin, counter-clockwise faces seen from outside."""
    rx, ry, rz = radii
    verts = [(0, 0, rz)]
    for i in range(1, stacks):
        th = PI * i / stacks
        for j in range(slices):
            ph = 2 * PI * j / slices
            verts.append((rx * math.sin(th) * math.cos(ph), ry * math.sin(th) * math.sin(ph),
                          rz * math.cos(th)))
    verts.append((0, 0, -rz))
    faces = []
    bottom = len(verts)  # 1-based index of the last vertex

    def ring(i, j):
        return 2 + (i - 1) * slices + (j % slices)

    for j in range(slices):
        faces.append((1, ring(1, j), ring(1, j + 1)))
    for i in range(1, stacks - 1):
        for j in range(slices):
            a, b = ring(i, j), ring(i, j + 1)
            c, d = ring(i + 1, j), ring(i + 1, j + 1)
            faces.append((a, c, d))
            faces.append((a, d, b))
    for j in range(slices):
        faces.append((ring(stacks - 1, j), bottom, ring(stacks - 1, j + 1)))
    full = os.path.join(ROOT, path)
    os.makedirs(os.path.dirname(full), exist_ok=True)
    with open(full, "w") as fh:
        fh.write("# %s\n# generated by assets/robots/tools/make_robots.py\n" % comment)
        for v in verts:
            fh.write("v %s\n" % " ".join("%.6f" % x for x in v))
        for fc in faces:
            fh.write("f %d %d %d\n" % fc)
    return len(faces)


# ------------------------------------------------------------------ NAO
def nao():
    write_ellipsoid_obj("nao/meshes/head.obj", (0.055, 0.062, 0.06), 16, 10,
                        "NAO-type head: ellipsoid 0.11 x 0.124 x 0.12 m")
    # hand: flattened ellipsoid, long axis x (the pointing direction)
    write_ellipsoid_obj("nao/meshes/hand.obj", (0.035, 0.022, 0.015), 12, 8,
                        "NAO-type hand: ellipsoid 0.07 x 0.044 x 0.03 m")
    mats = [("nao_white", "0.95 0.95 0.93 1"), ("nao_grey", "0.35 0.36 0.38 1"),
            ("nao_orange", "0.95 0.55 0.15 1")]
    body = [materials_xml(mats)]
    torso_box = Part(box((0.09, 0.14, 0.17)), (-0.008, 0, 0.035), material="nao_white")
    body.append(link_xml("torso", 1.05, [torso_box]))
    head_mesh = mesh("package://teachbench_robots/nao/meshes/head.obj", (1, 1, 1),
                     sph(0.06))
    head = Part(head_mesh, (0, 0, 0.06), material="nao_white", collision_shape=sph(0.058))
    body.append(link_xml("Head", 0.605, [head]))
    body.append(joint_xml("HeadFixed", "fixed", "torso", "Head", (0, 0, 0.1265)))

    for side, s in (("L", 1.0), ("R", -1.0)):
        lo = side.lower()
        # left limits; the right arm mirrors the roll joints
        if side == "L":
            sroll = (-0.314159, 1.32645)
            eroll = (-1.54462, -0.0349066)
        else:
            sroll = (-1.32645, 0.314159)
            eroll = (0.0349066, 1.54462)
        elbow = (0.105, s * 0.015, 0)
        wrist = (0.05595, 0, 0)
        hand = (0.05775, 0, -0.01231)
        body.append(link_xml(side + "Shoulder", 0.09,
                             [Part(sph(0.022), material="nao_grey")]))
        body.append(link_xml(side + "Bicep", 0.157,
                             [segment((0, 0, 0), elbow, 0.024, "nao_white", shrink=0.026)]))
        body.append(link_xml(side + "Elbow", 0.065, [Part(sph(0.02), material="nao_grey")]))
        body.append(link_xml(side + "ForeArm", 0.077,
                             [segment((0, 0, 0), wrist, 0.021, "nao_white", shrink=0.012)]))
        body.append(link_xml(lo + "_wrist", 0.165,
                             [segment((0, 0, 0), lerp((0, 0, 0), hand, 0.5), 0.019,
                                      "nao_grey", shrink=0.006)]))
        # the hand mesh is symmetric in y, so both hands share it unmirrored
        # (a negative scale would flip the winding for renderers that apply
        # the scale in the model matrix)
        hand_mesh = mesh("package://teachbench_robots/nao/meshes/hand.obj", (1, 1, 1),
                         box((0.07, 0.044, 0.03)))
        body.append(link_xml(lo + "_gripper", 0.02,
                             [Part(hand_mesh, (0.01, 0, 0), material="nao_orange",
                                   collision_shape=box((0.06, 0.04, 0.028)))]))
        vel_s, vel_e = 8.26797, 8.26797  # rad/s, NAO V5 arm joints (approx.)
        body.append(joint_xml(side + "ShoulderPitch", "revolute", "torso", side + "Shoulder",
                              (0, s * 0.098, 0.100), axis=(0, 1, 0),
                              limit=(-2.08567, 2.08567, 1.329, vel_s), damping=0.1))
        body.append(joint_xml(side + "ShoulderRoll", "revolute", side + "Shoulder",
                              side + "Bicep", (0, 0, 0), axis=(0, 0, 1),
                              limit=(sroll[0], sroll[1], 1.7835, 7.19407), damping=0.1))
        body.append(joint_xml(side + "ElbowYaw", "revolute", side + "Bicep", side + "Elbow",
                              elbow, axis=(1, 0, 0),
                              limit=(-2.08567, 2.08567, 1.547, vel_e), damping=0.1))
        body.append(joint_xml(side + "ElbowRoll", "revolute", side + "Elbow",
                              side + "ForeArm", (0, 0, 0), axis=(0, 0, 1),
                              limit=(eroll[0], eroll[1], 1.532, 7.19407), damping=0.1))
        body.append(joint_xml(side + "WristYaw", "revolute", side + "ForeArm", lo + "_wrist",
                              wrist, axis=(1, 0, 0),
                              limit=(-1.82387, 1.82387, 0.4075, 24.6229), damping=0.05))
        body.append(joint_xml(side + "GripperFixed", "fixed", lo + "_wrist", lo + "_gripper",
                              hand))
    write("nao/nao_upper.urdf", "nao_upper", "\n".join(body),
          "NAO-type upper body: torso and head fixed, 10 arm joints. Joint axes, offsets "
          "(torso->shoulder (0, +-0.098, 0.100), shoulder->elbow (0.105, +-0.015, 0), "
          "elbow->wrist 0.05595, wrist->hand (0.05775, 0, -0.01231) m) and position limits "
          "as the real NAO's public data; arms point along +x at q = 0.")


# ------------------------------------------------------------------ Sawyer
def sawyer():
    mats = [("sawyer_red", "0.75 0.08 0.08 1"), ("sawyer_grey", "0.25 0.25 0.27 1"),
            ("pedestal_grey", "0.55 0.56 0.58 1"), ("tool_dark", "0.15 0.15 0.17 1"),
            ("tool_blue", "0.20 0.45 0.85 1"), ("cloth_white", "0.92 0.95 1.0 1")]
    body = [materials_xml(mats)]
    pedestal_height = 0.75
    body.append(link_xml("base", 30.0, [
        Part(cyl(0.11, pedestal_height), (0, 0, pedestal_height / 2), material="pedestal_grey"),
        Part(box((0.6, 0.6, 0.04)), (0, 0, 0.02), material="pedestal_grey")]))
    body.append(joint_xml("pedestal_mount", "fixed", "base", "right_arm_base_link",
                          (0, 0, pedestal_height)))
    # (xyz, rpy) of right_j0..right_j6, then the hand
    joints = [((0, 0, 0.08), (0, 0, 0)),
              ((0.081, 0.05, 0.237), (-HALF_PI, HALF_PI, 0)),
              ((0, -0.14, 0.1425), (HALF_PI, 0, 0)),
              ((0, -0.042, 0.26), (-HALF_PI, 0, 0)),
              ((0, -0.125, -0.1265), (HALF_PI, 0, 0)),
              ((0, 0.031, 0.275), (-HALF_PI, 0, 0)),
              ((0, -0.11, 0.1053), (-HALF_PI, -0.17453, PI))]
    hand = ((0, 0, 0.0245), (0, 0, HALF_PI))  # as the real right_hand frame
    limits = [(-3.0503, 3.0503), (-3.8095, 2.2736), (-3.0426, 3.0426), (-3.0439, 3.0439),
              (-2.9761, 2.9761), (-2.9761, 2.9761), (-4.7124, 4.7124)]
    efforts = [80, 80, 40, 40, 9, 9, 9]
    vels = [1.74, 1.328, 1.957, 1.957, 3.485, 3.485, 4.545]
    masses = [5.3213, 4.505, 1.745, 2.5097, 1.1136, 1.5625, 0.3292]
    radii = [0.075, 0.07, 0.06, 0.06, 0.05, 0.05, 0.04]
    body.append(link_xml("right_arm_base_link", 2.0687, [
        Part(cyl(0.09, 0.08), (0, 0, 0.04), material="sawyer_grey")]))
    names = ["right_l%d" % i for i in range(7)]
    for i in range(7):
        nxt = joints[i + 1][0] if i + 1 < 7 else hand[0]
        r = radii[i]
        housing = Part(cyl(r, 2 * r), (0, 0, 0), material="sawyer_grey", collide=False)
        parts = [segment((0, 0, 0), nxt, r * 0.8, "sawyer_red", shrink=r), housing]
        if i == 6:
            parts = [Part(cyl(r, 0.0245), (0, 0, 0.0245 / 2), material="sawyer_grey")]
        body.append(link_xml(names[i], masses[i], parts, inertial_part=parts[0]))
    for i in range(7):
        parent = "right_arm_base_link" if i == 0 else names[i - 1]
        body.append(joint_xml("right_j%d" % i, "revolute", parent, names[i], joints[i][0],
                              joints[i][1], axis=(0, 0, 1),
                              limit=(limits[i][0], limits[i][1], efforts[i], vels[i]),
                              damping=0.5 if i < 4 else 0.1))
    body.append(link_xml("right_hand", 0.1, [
        Part(cyl(0.038, 0.01), (0, 0, -0.005), material="sawyer_grey", collide=False)]))
    body.append(joint_xml("right_hand", "fixed", names[6], "right_hand", hand[0], hand[1]))
    # the washcloth tool, stacked along the hand's +z; link frames at each piece's centre
    body.append(link_xml("tool_handle", 0.08,
                         [Part(box((0.04, 0.04, 0.06)), material="tool_dark")]))
    body.append(link_xml("tool_pad", 0.03,
                         [Part(box((0.10, 0.05, 0.01)), material="tool_blue")]))
    body.append(link_xml("tool_cloth", 0.01,
                         [Part(box((0.09, 0.04, 0.005)), material="cloth_white")]))
    body.append(joint_xml("tool_handle_mount", "fixed", "right_hand", "tool_handle",
                          (0, 0, 0.03)))
    body.append(joint_xml("tool_pad_mount", "fixed", "tool_handle", "tool_pad",
                          (0, 0, 0.03 + 0.005)))
    body.append(joint_xml("tool_cloth_mount", "fixed", "tool_pad", "tool_cloth",
                          (0, 0, 0.005 + 0.0025)))
    write("sawyer/sawyer_arm.urdf", "sawyer_arm", "\n".join(body),
          "Sawyer-type 7-DOF arm on a 0.75 m pedestal, holding a washcloth tool (handle "
          "0.04x0.04x0.06 m, pad 0.10x0.05x0.01 m, contact cloth 0.09x0.04x0.005 m at the "
          "far end, stacked along right_hand +z). Joint origins, axes (local z), limits, "
          "efforts and velocities as the real Sawyer's public data.")


# ------------------------------------------------------------------ Baxter
def baxter():
    mats = [("baxter_red", "0.70 0.10 0.10 1"), ("baxter_black", "0.12 0.12 0.13 1"),
            ("baxter_grey", "0.50 0.50 0.52 1")]
    body = [materials_xml(mats)]
    body.append(link_xml("base", 20.0, [
        Part(box((0.30, 0.36, 0.60)), (-0.06, 0, -0.22), material="baxter_grey")]))
    body.append(link_xml("left_arm_mount", 0.1, [], inertial_part=Part(sph(0.02))))
    body.append(joint_xml("left_torso_arm_mount", "fixed", "base", "left_arm_mount",
                          (0.024645, 0.219645, 0.118588), (0, 0, 0.7854)))
    # Real Baxter convention: every joint rotates about its local z; the rpy of
    # each origin turns the previous link's frame so that the shoulder/elbow/
    # wrist "roll" joints (s0, e0, w0, w2) and "pitch" joints (s1, e1, w1)
    # alternate: s1, e1, w1 origins carry rpy (-pi/2, 0, 0) or (-pi/2, -pi/2, 0),
    # e0, w0, w2 carry (pi/2, 0, pi/2).
    joints = [("left_s0", (0.055695, 0, 0.011038), (0, 0, 0), (-1.70168, 1.70168), 50, 1.5),
              ("left_s1", (0.069, 0, 0.27035), (-HALF_PI, 0, 0), (-2.147, 1.047), 50, 1.5),
              ("left_e0", (0.102, 0, 0), (HALF_PI, 0, HALF_PI), (-3.05418, 3.05418), 50, 1.5),
              ("left_e1", (0.069, 0, 0.26242), (-HALF_PI, -HALF_PI, 0), (-0.05, 2.618), 50, 1.5),
              ("left_w0", (0.10359, 0, 0), (HALF_PI, 0, HALF_PI), (-3.059, 3.059), 15, 4.0),
              ("left_w1", (0.01, 0, 0.2707), (-HALF_PI, -HALF_PI, 0), (-1.5708, 2.094), 15, 4.0),
              ("left_w2", (0.115975, 0, 0), (HALF_PI, 0, HALF_PI), (-3.059, 3.059), 15, 4.0)]
    links = ["left_upper_shoulder", "left_lower_shoulder", "left_upper_elbow",
             "left_lower_elbow", "left_upper_forearm", "left_lower_forearm", "left_wrist"]
    masses = [5.70044, 3.22698, 4.31272, 2.07206, 2.24665, 1.60979, 0.35093]
    radii = [0.07, 0.065, 0.06, 0.055, 0.05, 0.045, 0.04]
    hand = (0, 0, 0.11355)
    for i in range(7):
        nxt = joints[i + 1][1] if i + 1 < 7 else hand
        r = radii[i]
        mat = "baxter_red" if i % 2 == 0 else "baxter_black"
        parts = [segment((0, 0, 0), nxt, r * 0.8, mat, shrink=r),
                 Part(cyl(r, 1.6 * r), material="baxter_black", collide=False)]
        body.append(link_xml(links[i], masses[i], parts))
    for i, (name, xyz, rpy, lim, effort, vel) in enumerate(joints):
        parent = "left_arm_mount" if i == 0 else links[i - 1]
        body.append(joint_xml(name, "revolute", parent, links[i], xyz, rpy, axis=(0, 0, 1),
                              limit=(lim[0], lim[1], effort, vel), damping=0.7 if i < 4 else 0.1))
    body.append(link_xml("left_hand", 0.19135, [
        Part(cyl(0.04, 0.03), (0, 0, -0.015), material="baxter_black")]))
    body.append(joint_xml("left_hand", "fixed", "left_wrist", "left_hand", hand))
    write("baxter/baxter_arm.urdf", "baxter_arm", "\n".join(body),
          "Baxter-type 7-DOF arm (left arm on a torso block). Joint names, offsets, "
          "rpy/axis convention (all joints about local z), limits, efforts and velocities "
          "as the real Baxter's public data.")


# ------------------------------------------------------------------ Zeno
def zeno():
    mats = [("zeno_body", "0.85 0.87 0.90 1"), ("zeno_joint", "0.20 0.35 0.60 1")]
    body = [materials_xml(mats)]
    upper, fore = 0.12, 0.11
    body.append(link_xml("torso", 1.2, [
        Part(box((0.10, 0.16, 0.22)), (0, 0, 0.11), material="zeno_body")]))
    body.append(link_xml("shoulder_link", 0.05, [Part(sph(0.025), material="zeno_joint")]))
    body.append(link_xml("upper_arm", 0.15, [
        segment((0, 0, 0), (0, 0, -upper), 0.022, "zeno_body", shrink=0.025)]))
    body.append(link_xml("elbow_link", 0.03, [Part(sph(0.02), material="zeno_joint")]))
    body.append(link_xml("forearm", 0.12, [
        segment((0, 0, 0), (0, 0, -fore), 0.019, "zeno_body", shrink=0.02)]))
    body.append(link_xml("hand", 0.04, [Part(sph(0.022), material="zeno_joint")]))
    # right arm hanging down (-z) at q = 0; the axes are chosen so that
    # positive values flex forward / abduct outward / flex the elbow
    body.append(joint_xml("shoulder_alpha", "revolute", "torso", "shoulder_link",
                          (0, -0.105, 0.2), axis=(0, -1, 0),
                          limit=(-0.785, 2.617, 2.0, 3.0), damping=0.05))
    body.append(joint_xml("shoulder_beta", "revolute", "shoulder_link", "upper_arm",
                          (0, 0, 0), axis=(-1, 0, 0),
                          limit=(-0.175, 1.745, 2.0, 3.0), damping=0.05))
    body.append(joint_xml("elbow_theta", "revolute", "upper_arm", "elbow_link",
                          (0, 0, -upper), axis=(0, 0, 1),
                          limit=(-1.571, 1.571, 1.0, 3.0), damping=0.05))
    body.append(joint_xml("elbow_gamma", "revolute", "elbow_link", "forearm",
                          (0, 0, 0), axis=(0, -1, 0),
                          limit=(0.0, 2.094, 1.0, 3.0), damping=0.05))
    body.append(joint_xml("hand_fixed", "fixed", "forearm", "hand", (0, 0, -fore)))
    write("zeno/zeno_arm.urdf", "zeno_arm", "\n".join(body),
          "Zeno-type 4-DOF child-sized right arm (upper arm 0.12 m, forearm 0.11 m): "
          "shoulder_alpha (flexion), shoulder_beta (abduction), elbow_theta (upper-arm "
          "rotation), elbow_gamma (elbow flexion). Limits are plausible for a child-sized "
          "humanoid, not vendor data.")


def package_xml():
    with open(os.path.join(ROOT, "package.xml"), "w") as fh:
        fh.write('<?xml version="1.0"?>\n<package format="2">\n'
                 '  <name>teachbench_robots</name>\n  <version>0.1.0</version>\n'
                 '  <description>teachbench bundled robot models (our own simple URDFs and '
                 'meshes)</description>\n'
                 '  <maintainer email="teachbench@example.org">teachbench</maintainer>\n'
                 '  <license>BSD</license>\n</package>\n')


if __name__ == "__main__":
    package_xml()
    nao()
    sawyer()
    baxter()
    zeno()
    print("wrote robots under", ROOT)
