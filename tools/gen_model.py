#!/usr/bin/env python3
"""Generate models/hase2002.xml (MJCF) from the anatomy CSVs in ../shared/data/anatomy.

Standard library only.  Usage: gen_model.py ANATOMY_DIR OUT.xml

Frames.  The model frame is the paper's (A.1): X forward, Y to the left, Z up.  The source
models (gait2392 pelvis frame, MyoTorso sacrum frame) use x forward, y up, z to the right, so a
source point (x, y, z) becomes (x, -z, y).  Every body frame is parallel to the world frame in
the standing posture (all joint angles zero), and each body's origin is its proximal joint
centre, so the rotations act like the paper's chain of 1-DOF pins.

Everything the C library needs is in the file it writes:
  joint  user = [paper_index, A1, B1, C1, A2, B2, C2, D]   passive moment (A2), canonical form
  tendon user = [pcsa_m2, group]                            group: 0 right leg, 1 left leg,
                                                            2 trunk, 3 right arm, 4 left arm
  sites  contact_*  : the 4 ground-contact points per foot (A4)
         fallcheck_*: points that end the run as fallen when they reach the ground
See docs/model.md for sources and choices.
"""
import csv, math, os, sys

# ---------------------------------------------------------------- geometry (source frame)
# Joint centres in the gait2392 pelvis frame at the neutral pose (SOURCES.md section 3).
HIP_R = (-0.0707, -0.0661, 0.0835)
KNEE_FROM_HIP = (-0.0045, -0.39582, 0.0)
ANKLE_FROM_KNEE = (0.0, -0.43, 0.0)
L5S1 = (-0.108, 0.061, 0.0)
L3L4 = (-0.0954, 0.1207, 0.0)
T12L1 = (-0.119, 0.209, 0.0)
GH_R = (-0.0975, 0.453, 0.17)
ELBOW_FROM_GH = (0.0061, -0.2904, -0.0123)
FOOT_SOLE_BELOW_ANKLE = 0.07      # m, ankle centre height above the sole (our choice)
# Contact points relative to the ankle centre, model frame (x fwd, y left), right foot.
CONTACT = [("heel_med", -0.05, 0.025), ("heel_lat", -0.05, -0.025),
           ("toe_med", 0.15, 0.045), ("toe_lat", 0.15, -0.045)]
HAND_LENGTH = 0.3569               # elbow to MET3 (segments.csv forearm_hand length)
HEAD_TOP = 0.5958                  # T12/L1 to vertex (segments.csv thorax_head_neck length)

def conv(p, mirror=False):
    """source (x fwd, y up, z right) -> model (X fwd, Y left, Z up); mirror = left side."""
    x, y, z = p
    if mirror:
        z = -z
    return (x, -z, y)

def add(a, b): return tuple(x + y for x, y in zip(a, b))
def sub(a, b): return tuple(x - y for x, y in zip(a, b))
def scale(a, s): return tuple(x * s for x in a)
def fmt(v): return " ".join(("%.6g" % x) if abs(x) > 1e-12 else "0" for x in v)

# ---------------------------------------------------------------- coordinates (A.1)
# (paper index, name, axis in model frame for the RIGHT side / unsided, passive row, flip)
# Positive directions are anatomical (docs/model.md).  'flip' converts a passive row whose
# positive direction is the opposite of ours (q -> -q, n -> -n).
# Left-side joints mirror the axis: x and z components change sign for ab/adduction and
# rotation; flexion axes (about y) are the same on both sides.
def passive_rows(path):
    rows = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            rows.setdefault(r["joint"] + "|" + r["our_joint"], r)
            rows.setdefault(r["joint"], r)
    return rows

def passive_coeffs(rows, key, flip):
    r = rows[key]
    A1, B1, C1, A2, B2, C2, D = (float(r[k]) for k in
        ("A1_Nm", "B1_per_rad", "C1_rad", "A2_Nm", "B2_per_rad", "C2_rad", "D_Nms_per_rad"))
    if flip:   # n' = -n(q = -q'): swap the two exponentials and negate the limits
        A1, B1, C1, A2, B2, C2 = A2, B2, -C2, A1, B1, -C1
    return [A1, B1, C1, A2, B2, C2, D]

# ---------------------------------------------------------------- segments (de Leva)
def segments(path):
    seg = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            seg[(r["segment"], r["side"])] = r
    return seg

def inertial(seg, name, side, com, long_axis="z"):
    r = seg[(name, side)]
    m = float(r["mass_kg"])
    iap, iml, ilong = float(r["I_AP_kgm2"]), float(r["I_ML_kgm2"]), float(r["I_long_kgm2"])
    if long_axis == "z":
        diag = (iap, iml, ilong)
    else:   # foot: long axis is the heel-toe (x) axis, I_AP is about the vertical
        diag = (ilong, iml, iap)
    return '<inertial pos="%s" mass="%.6g" diaginertia="%s"/>' % (fmt(com), m, fmt(diag))

# ---------------------------------------------------------------- muscles
GROUP = {("leg", "R"): 0, ("leg", "L"): 1, ("trunk", "R"): 2, ("trunk", "L"): 2,
         ("arm", "R"): 3, ("arm", "L"): 4}
SEGBODY = {"pelvis": "pelvis", "lower_lumbar": "lumbar_lower", "upper_lumbar": "lumbar_upper",
           "thorax_head_neck": "thorax", "thigh": "thigh", "shank": "shank", "foot": "foot",
           "upper_arm": "upper_arm", "forearm_hand": "forearm"}
SIDED = {"thigh", "shank", "foot", "upper_arm", "forearm"}
ETA = 5e5   # N/m^2 (A5)

def body_name(seg, side):
    b = SEGBODY[seg]
    return b + "_" + side.lower() if b in SIDED else b

def load_muscles(anat):
    props, paths = {}, {}
    with open(os.path.join(anat, "muscles60_proposal.csv")) as f:
        for r in csv.DictReader(f):
            props[r["id"]] = r
    with open(os.path.join(anat, "muscles60_paths.csv")) as f:
        for r in csv.DictReader(f):
            # Ours: the proposal's derived via points on the lower lumbar segment (T01-T05) are
            # dropped.  They sit 2-15 cm above the pelvis attachments, just above L5/S1, the one
            # joint that carries all of the trunk's axial rotation (q5), so those short first
            # segments swing as the spine twists and every trunk muscle's arm turns restoring:
            # at 20 deg of lumbar rotation the group had no pure moment in 8 of its 10
            # directions, at 15 deg 1 N m of further rotation (docs/model.md, change 5).
            if r["source_model"] == "derived" and r["our_segment"] == "lower_lumbar":
                continue
            paths.setdefault(r["id"], []).append(
                (int(r["point_index"]), r["our_segment"],
                 (float(r["x_seg_m"]), float(r["y_seg_m"]), float(r["z_seg_m"]))))
    for k in paths:
        paths[k].sort()
        paths[k] = [(s, p) for _, s, p in paths[k]]
    return props, paths

def source_centroid(anat, members, which, side):
    """Force-weighted centroid of the first (which=0) or last (-1) path points of MyoTorso
    members, in the source pelvis (= sacrum) frame; right-side rows, mirrored for the left."""
    pts = {}
    fmax = {}
    with open(os.path.join(anat, "muscles_source.csv")) as f:
        for r in csv.DictReader(f):
            if r["source"] == "MyoTorso" and r["muscle"] in members:
                pts.setdefault(r["muscle"], []).append(
                    (int(r["point_index"]), (float(r["x_ref_m"]), float(r["y_ref_m"]), float(r["z_ref_m"]))))
                fmax[r["muscle"]] = float(r["Fmax_N"])
    missing = set(members) - set(pts)
    if missing:
        raise SystemExit("muscles_source.csv: members not found: %s" % sorted(missing))
    tot = sum(fmax.values())
    c = (0.0, 0.0, 0.0)
    for m, p in pts.items():
        p.sort()
        c = add(c, scale(p[which][1], fmax[m] / tot))
    if side == "L":
        c = (c[0], c[1], -c[2])
    return c, tot

# One-joint spinal extensors that make the trunk span (CHECKS.md, "Fix (tested)"), with a
# force scale (ours, docs/model.md "Trunk strength"): with the stimulus bounded by 1 (A5), the
# members' summed forces (365 N, 61 N) left the trunk unable to meet 39 % of random 6 N m
# commands at standing; CHECKS.md names T07's force as the limit of the whole set.
EXTRA_TRUNK = [
    ("T06", "lumbosacral_extensors", "lower_lumbar", L5S1,
     ["MF_m4.laminar_r", "MF_m4s_r", "MF_m4t.1_r", "MF_m4t.2_r", "MF_m4t.3_r",
      "MF_m5.laminar_r", "MF_m5s_r", "MF_m5t.1_r", "MF_m5t.2_r", "MF_m5t.3_r",
      "LTpL_L4_r", "LTpL_L5_r", "IL_L4_r"], "pelvis", None, 2.0),
    ("T07", "thoracolumbar_extensors", "thorax_head_neck", T12L1,
     ["LTpT_T1_r", "LTpT_T2_r", "LTpT_T3_r"], "upper_lumbar", L3L4, 10.0),
]

def build_muscles(anat):
    props, paths = load_muscles(anat)
    out = []   # (id, name, side, group, pcsa, [(body, pos_model)])
    for side in ("R", "L"):
        mirror = side == "L"
        for mid in sorted(props):
            r = props[mid]
            if r["side"] != side:
                continue
            base = mid[:3]
            if base == "A05":      # brachialis: removed, docs/model.md
                continue
            if base == "L06":      # psoas: merged into L05 iliopsoas
                continue
            pcsa = float(r["PCSA_m2"])
            pts = paths[mid]
            name = r["muscle"]
            if base == "L05":      # iliopsoas = force-weighted mean of iliacus and psoas paths
                pid = "L06" + side
                p2 = paths[pid]
                f1, f2 = float(r["Fmax_sum_N"]), float(props[pid]["Fmax_sum_N"])
                assert [s for s, _ in pts] == [s for s, _ in p2]
                pts = [(s, add(scale(a, f1 / (f1 + f2)), scale(b, f2 / (f1 + f2))))
                       for (s, a), (_, b) in zip(pts, p2)]
                pcsa = (f1 + f2) / ETA
                name = "iliopsoas"
            grp = GROUP[(r["group"], side)]
            out.append((mid, name, side, grp, pcsa,
                        [(body_name(s, side), conv(p)) for s, p in pts]))
        for tid, name, ins_seg, ins_centre, members, org_seg, org_centre, fscale in EXTRA_TRUNK:
            o, fm = source_centroid(anat, members, 0, side)
            i, _ = source_centroid(anat, members, -1, side)
            oc = (0.0, 0.0, 0.0) if org_centre is None else org_centre
            pts = [(body_name(org_seg, side), conv(sub(o, oc)))]
            if tid == "T07":
                # Our via point: the straight centroid line passes 1.7 cm behind T12/L1 and its
                # moment arm changes sign within a few degrees of flexion, so that pure
                # thoracolumbar extension was out of reach near standing (docs/model.md).  The
                # fascicles run along the back of the spine: a via point 5 cm behind and 1.5 cm
                # below the joint centre, on the upper lumbar segment, keeps them there.
                via = (T12L1[0] - 0.05, T12L1[1] - 0.015, (o[2] + i[2]) / 2)
                pts.append((body_name(org_seg, side), conv(sub(via, oc))))
            pts.append((body_name(ins_seg, side), conv(sub(i, ins_centre))))
            out.append((tid + side, name, side, 2, fscale * fm / ETA, pts))
    return out

# ---------------------------------------------------------------- writer
def generate(anat, limit_tau=None):
    seg = segments(os.path.join(anat, "segments.csv"))
    prow = passive_rows(os.path.join(anat, "passive_joints.csv"))
    muscles = build_muscles(anat)
    sites = {}   # body -> list of site xml
    for mid, name, side, grp, pcsa, pts in muscles:
        for k, (b, p) in enumerate(pts):
            sites.setdefault(b, []).append(
                '<site name="%s_p%d" pos="%s" size="0.004" group="3"/>' % (mid, k + 1, fmt(p)))

    hip_z = -HIP_R[1]
    knee = conv(KNEE_FROM_HIP)
    ankle = conv(ANKLE_FROM_KNEE)
    pelvis_h = -(HIP_R[1] + KNEE_FROM_HIP[1] + ANKLE_FROM_KNEE[1]) + FOOT_SOLE_BELOW_ANKLE

    # COM of the trunk segments: absolute standing heights from segments.csv, placed above the
    # hip-joint line in x (our assumption, docs/model.md).
    def trunk_com(name, origin_src):
        h = float(seg[(name, "-")]["com_height_standing_m"])
        return (HIP_R[0] - origin_src[0], 0.0, h - (pelvis_h + origin_src[1]))

    L = []
    w = L.append
    w('<!-- Generated by tools/gen_model.py from data/anatomy; do not edit by hand. -->')
    w('<!-- Segment inertias: de Leva (1996). Muscles: OpenSim gait2392 (Delp 1990), arm26 and')
    w('     MyoSuite MyoArm/MyoTorso (Caggiano 2022). Passive joints: Anderson (1999) via PredSim.')
    w('     See docs/model.md for the choices and data/anatomy/SOURCES.md for sources. -->')
    if limit_tau is not None:
        w('<!-- With the limits\' tissue damping (not the paper\'s A2): user[8] of each anatomical joint is')
        w('     a relaxation time of %g s, the damping -tau k(q) qd with k the limits\' stiffness' % limit_tau)
        w('     (src/passive.h; docs/model.md, "Limit damping"). -->')
    w('<mujoco model="hase2002">')
    w('  <compiler angle="radian" autolimits="true"/>')
    w('  <size nuser_jnt="%d" nuser_tendon="2"/>' % (8 if limit_tau is None else 9))
    w('  <option timestep="0.0004" gravity="0 0 -9.81" integrator="Euler">')
    w('    <flag contact="disable"/>')
    w('  </option>')
    w('  <visual><global offwidth="1280" offheight="720"/></visual>')
    w('  <default>')
    w('    <joint limited="false" armature="0" damping="0"/>')
    w('    <geom contype="0" conaffinity="0" group="1" rgba="0.85 0.75 0.65 1"/>')
    w('    <tendon width="0.003" rgba="0.75 0.1 0.1 1"/>')
    w('  </default>')
    w('  <asset>')
    w('    <texture name="grid" type="2d" builtin="checker" rgb1=".2 .3 .4" rgb2=".3 .4 .5" width="512" height="512"/>')
    w('    <material name="grid" texture="grid" texrepeat="8 8"/>')
    w('  </asset>')
    w('  <worldbody>')
    w('    <light pos="0 0 4" dir="0 0 -1" directional="true"/>')
    w('    <geom name="floor" type="plane" size="30 30 0.1" material="grid" group="0"/>')

    def joint(name, idx, typ, axis, coeffs=None):
        c = list(coeffs) if coeffs is not None else [0.0] * 7
        if limit_tau is not None:  # user[8]: the limits' relaxation time (src/passive.h)
            c.append(limit_tau if coeffs is not None else 0.0)
        return '<joint name="%s" type="%s" axis="%s" user="%d %s"/>' % (
            name, typ, fmt(axis), idx, " ".join("%.6g" % x for x in c))

    ind = [4]
    def o(s): w(" " * ind[0] + s)

    def emit_sites(b):
        for s in sites.get(b, []):
            o(s)

    # --- pelvis (root): qx, qy, qz then q1 yaw, q2 roll, q3 pitch
    o('<body name="pelvis" pos="0 0 %.6g">' % pelvis_h)
    ind[0] += 2
    o(joint("qx", 23, "slide", (1, 0, 0)))
    o(joint("qy", 24, "slide", (0, 1, 0)))
    o(joint("qz", 25, "slide", (0, 0, 1)))
    o(joint("q1_pelvis_rotation", 1, "hinge", (0, 0, 1)))
    o(joint("q2_pelvis_list", 2, "hinge", (1, 0, 0)))
    o(joint("q3_pelvis_tilt", 3, "hinge", (0, 1, 0)))
    o(inertial(seg, "pelvis", "-", (HIP_R[0], 0.0, float(seg[("pelvis", "-")]["com_height_standing_m"]) - pelvis_h)))
    o('<geom type="capsule" fromto="%s %s" size="0.06"/>' % (fmt(conv(HIP_R)), fmt(conv(HIP_R, True))))
    o('<site name="fallcheck_pelvis" pos="0 0 0" size="0.01"/>')
    emit_sites("pelvis")

    # --- trunk chain
    sp = lambda k, f: passive_coeffs(prow, k, f)
    o('<body name="lumbar_lower" pos="%s">' % fmt(conv(L5S1)))
    ind[0] += 2
    o(joint("q4_lumbar_bending", 4, "hinge", (1, 0, 0), sp("lumbar_bending", False)))
    o(joint("q5_lumbar_rotation", 5, "hinge", (0, 0, 1), sp("lumbar_rotation", False)))
    o(joint("q6_lumbar_lower_flexion", 6, "hinge", (0, 1, 0), sp("spine_extension_per_joint|lumbar_lower flex/ext", True)))
    o(inertial(seg, "lower_lumbar", "-", trunk_com("lower_lumbar", L5S1)))
    o('<geom type="capsule" fromto="0 0 0 %s" size="0.05"/>' % fmt(conv(sub(L3L4, L5S1))))
    emit_sites("lumbar_lower")
    o('<body name="lumbar_upper" pos="%s">' % fmt(conv(sub(L3L4, L5S1))))
    ind[0] += 2
    o(joint("q7_lumbar_upper_flexion", 7, "hinge", (0, 1, 0), sp("spine_extension_per_joint|lumbar_upper flex", True)))
    o(inertial(seg, "upper_lumbar", "-", trunk_com("upper_lumbar", L3L4)))
    o('<geom type="capsule" fromto="0 0 0 %s" size="0.06"/>' % fmt(conv(sub(T12L1, L3L4))))
    emit_sites("lumbar_upper")
    o('<body name="thorax" pos="%s">' % fmt(conv(sub(T12L1, L3L4))))
    ind[0] += 2
    o(joint("q8_thorax_flexion", 8, "hinge", (0, 1, 0), sp("spine_extension_per_joint|thoracic flex", True)))
    o(inertial(seg, "thorax_head_neck", "-", trunk_com("thorax_head_neck", T12L1)))
    gh_rel = conv(sub(GH_R, T12L1))
    o('<geom type="capsule" fromto="0 0 0 0 0 %.6g" size="0.08"/>' % (gh_rel[2]))
    o('<geom type="capsule" fromto="%s %s" size="0.05"/>' % (fmt(gh_rel), fmt((gh_rel[0], -gh_rel[1], gh_rel[2]))))
    o('<geom type="sphere" pos="0.03 0 %.6g" size="0.1"/>' % (HEAD_TOP - 0.11))
    o('<site name="fallcheck_head" pos="0.03 0 %.6g" size="0.01"/>' % HEAD_TOP)
    emit_sites("thorax")
    for side, q_sh, q_el in (("r", 19, 20), ("l", 21, 22)):
        mirror = side == "l"
        gh = conv(sub(GH_R, T12L1), mirror)
        el = conv(ELBOW_FROM_GH, mirror)
        o('<body name="upper_arm_%s" pos="%s">' % (side, fmt(gh)))
        ind[0] += 2
        o(joint("q%d_shoulder_flexion_%s" % (q_sh, side), q_sh, "hinge", (0, -1, 0), sp("shoulder_flexion", False)))
        u = seg[("upper_arm", side.upper())]
        o(inertial(seg, "upper_arm", side.upper(), scale(el, float(u["com_fraction_of_length"]))))
        o('<geom type="capsule" fromto="0 0 0 %s" size="0.035"/>' % fmt(el))
        emit_sites("upper_arm_" + side)
        o('<body name="forearm_%s" pos="%s">' % (side, fmt(el)))
        ind[0] += 2
        o(joint("q%d_elbow_flexion_%s" % (q_el, side), q_el, "hinge", (0, -1, 0), sp("elbow_flexion", False)))
        fa = seg[("forearm_hand", side.upper())]
        o(inertial(seg, "forearm_hand", side.upper(), (0, 0, -float(fa["com_from_proximal_m"]))))
        o('<geom type="capsule" fromto="0 0 0 0 0 %.6g" size="0.03"/>' % (-HAND_LENGTH))
        o('<site name="fallcheck_elbow_%s" pos="0 0 0" size="0.01"/>' % side)
        o('<site name="fallcheck_hand_%s" pos="0 0 %.6g" size="0.01"/>' % (side, -HAND_LENGTH))
        emit_sites("forearm_" + side)
        ind[0] -= 2; o('</body>')
        ind[0] -= 2; o('</body>')
    ind[0] -= 2; o('</body>')   # thorax
    ind[0] -= 2; o('</body>')   # lumbar_upper
    ind[0] -= 2; o('</body>')   # lumbar_lower

    # --- legs: q9 rotation, q10 ab/adduction, q11 flexion (paper order, proximal first)
    for side, q0 in (("r", 9), ("l", 14)):
        mirror = side == "l"
        s = -1.0 if mirror else 1.0
        S = side.upper()
        o('<body name="thigh_%s" pos="%s">' % (side, fmt(conv(HIP_R, mirror))))
        ind[0] += 2
        o(joint("q%d_hip_rotation_%s" % (q0, side), q0, "hinge", (0, 0, s), sp("hip_rotation", False)))
        o(joint("q%d_hip_adduction_%s" % (q0 + 1, side), q0 + 1, "hinge", (s, 0, 0), sp("hip_adduction", False)))
        o(joint("q%d_hip_flexion_%s" % (q0 + 2, side), q0 + 2, "hinge", (0, -1, 0), sp("hip_flexion", False)))
        o(inertial(seg, "thigh", S, scale(knee, float(seg[("thigh", S)]["com_fraction_of_length"]))))
        o('<geom type="capsule" fromto="0 0 0 %s" size="0.055"/>' % fmt(knee))
        emit_sites("thigh_" + side)
        o('<body name="shank_%s" pos="%s">' % (side, fmt(knee)))
        ind[0] += 2
        o(joint("q%d_knee_flexion_%s" % (q0 + 3, side), q0 + 3, "hinge", (0, 1, 0), sp("knee_flexion", False)))
        o(inertial(seg, "shank", S, scale(ankle, float(seg[("shank", S)]["com_fraction_of_length"]))))
        o('<geom type="capsule" fromto="0 0 0 %s" size="0.045"/>' % fmt(ankle))
        o('<site name="fallcheck_knee_%s" pos="0 0 0" size="0.01"/>' % side)
        emit_sites("shank_" + side)
        o('<body name="foot_%s" pos="%s">' % (side, fmt(ankle)))
        ind[0] += 2
        o(joint("q%d_ankle_dorsiflexion_%s" % (q0 + 4, side), q0 + 4, "hinge", (0, -1, 0), sp("ankle_dorsiflexion", False)))
        heel_x = CONTACT[0][1]
        f = seg[("foot", S)]
        com_x = heel_x + float(f["com_from_proximal_m"])
        o(inertial(seg, "foot", S, (com_x, 0.0, -0.04), long_axis="x"))
        o('<geom type="box" pos="%.6g 0 %.6g" size="%.6g 0.045 0.02" rgba="0.3 0.3 0.35 1"/>' % (
            (heel_x + CONTACT[2][1]) / 2, -FOOT_SOLE_BELOW_ANKLE + 0.02, (CONTACT[2][1] - heel_x) / 2 + 0.01))
        for cname, cx, cy in CONTACT:
            o('<site name="contact_%s_%s" pos="%s" size="0.008" rgba="0 0.6 0 1"/>' % (
                side, cname, fmt((cx, cy * s, -FOOT_SOLE_BELOW_ANKLE))))
        emit_sites("foot_" + side)
        ind[0] -= 2; o('</body>')
        ind[0] -= 2; o('</body>')
        ind[0] -= 2; o('</body>')
    ind[0] -= 2; o('</body>')   # pelvis
    w('  </worldbody>')
    w('  <tendon>')
    for mid, name, side, grp, pcsa, pts in muscles:
        w('    <spatial name="%s_%s" user="%.6g %d">' % (mid, name, pcsa, grp))
        for k in range(len(pts)):
            w('      <site site="%s_p%d"/>' % (mid, k + 1))
        w('    </spatial>')
    w('  </tendon>')
    w('</mujoco>')
    return "\n".join(L) + "\n", len(muscles)

def main():
    args = sys.argv[1:]
    limit_tau = None
    if len(args) == 4 and args[0] == "--limit-tau":
        try:
            limit_tau = float(args[1])
        except ValueError:
            limit_tau = float("nan")
        if not 0.0 <= limit_tau <= 0.02:  # (NMS_LIMIT_TAU_MAX_S, src/passive.h)
            sys.exit("gen_model.py: --limit-tau %s is not a time in [0, 0.02] s" % args[1])
        args = args[2:]
    if len(args) != 2:
        sys.exit("usage: gen_model.py [--limit-tau S] ANATOMY_DIR OUT.xml")
    text, n = generate(args[0], limit_tau)
    if n != 60:
        sys.exit("gen_model.py: expected 60 muscles, built %d" % n)
    tmp = args[1] + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, args[1])

if __name__ == "__main__":
    main()
