#!/usr/bin/env python3
"""The subject measurements of c3d.org sample09, read off Vicon's own points (docs/model.md,
"c3d.org sample09"). The file stores Vicon's Plug-in Gait segment frames (LFEP = hip centre,
LFEO = knee centre, LTIO = ankle centre, LTIL = the tibia's Y) but no measurement; nothing here uses a
gaitcmp model output, only the file's points (read with `gaitcmp export`).
usage: sample09_measurements.py GAITCMP SAMPLE09.c3d"""
import json, math, subprocess, sys
import numpy as np

doc = json.loads(subprocess.run([sys.argv[1], "export", sys.argv[2], "--format", "json"], capture_output=True, check=True).stdout)
labels = doc["point_labels"]


def P(name):
    return np.array([[np.nan] * 3 if p is None else p for p in doc["points"][labels.index(name)]], float)


def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def rotation_about(axis, a, b):
    """Angle from a to b about axis (degrees), per frame, after projecting both across it."""
    a = unit(a - (a * axis).sum(1, keepdims=True) * axis)
    b = unit(b - (b * axis).sum(1, keepdims=True) * axis)
    return np.degrees(np.arctan2((np.cross(a, b) * axis).sum(1), (a * b).sum(1)))


def chord_offset(j, proximal, wand, marker):
    """The angle about the bone axis (proximal - j) from the wand's plane to the marker's."""
    b = unit(proximal - j)
    return rotation_about(b, wand - j, marker - j)


# The pelvis (Kadaba 1990) from LASI, RASI and SACR; the hip centre in it (Davis 1991, PiG constants).
lasi, rasi, sacr = P("LASI"), P("RASI"), P("SACR")
origin = (lasi + rasi) / 2
y = unit(lasi - rasi)
x = origin - sacr
x = unit(x - (x * y).sum(1, keepdims=True) * y)
R = np.stack([x, y, np.cross(x, y)], axis=2)
theta, beta = 0.5, 0.314
r = 7.0  # 14 mm markers: only the sums AT + r, width / 2 + r are fixed by the points
for side, sign in (("L", 1), ("R", -1)):
    h = np.einsum("fji,fj->fi", R, P(side + "FEP") - origin)
    m, sd = np.nanmean(h, 0), np.nanstd(h, 0)
    # x = -A cos(beta) + C cos(theta) sin(beta), z = -A sin(beta) - C cos(theta) cos(beta), A = AT + r
    A, C = np.linalg.solve([[-math.cos(beta), math.cos(theta) * math.sin(beta)],
                            [-math.sin(beta), -math.cos(theta) * math.cos(beta)]], [m[0], m[2]])
    iad = 2 * (C * math.sin(theta) + sign * m[1])
    print(f"{side} hip centre in the pelvis {m.round(2)} (sd {sd.round(3)}): mean leg length {(C + 15.3) / 0.115:.1f}, "
          f"AsisTrocanterDistance {A - r:.2f}, InterAsisDistance {iad:.2f}")
    for jc, mk, name in (("FEO", "KNE", "KneeWidth"), ("TIO", "ANK", "AnkleWidth")):
        d = np.linalg.norm(P(side + jc) - P(side + mk), axis=1)
        print(f"{side} {name} {2 * (np.nanmean(d) - r):.2f} (|centre - marker| sd {np.nanstd(d):.3f})")
    for jc, prox, wand, mk, name in (("FEO", "FEP", "THI", "KNE", "ThighRotation"), ("TIO", "FEO", "TIB", "ANK", "ShankRotation")):
        b = chord_offset(P(side + jc), P(side + prox), P(side + wand), P(side + mk))
        value = -sign * np.nanmean(b)  # beta = -L..., +R...
        print(f"{side} {name} {value:.4f} deg = {math.radians(value):.6f} rad (chord offset {np.nanmean(b):.4f}, sd {np.nanstd(b):.4f})")
    kz = unit(P(side + "FEO") - P(side + "TIO"))
    ank = (P(side + "ANK") - P(side + "TIO")) * sign  # the ankle's Y, pointing left
    turn = rotation_about(kz, ank, P(side + "TIL") - P(side + "TIO"))
    value = -sign * np.nanmean(turn)  # the knee's tibia is turned by -t on the left, +t on the right
    print(f"{side} TibialTorsion {value:.4f} deg = {math.radians(value):.6f} rad (turn {np.nanmean(turn):.4f}, sd {np.nanstd(turn):.4f})")
