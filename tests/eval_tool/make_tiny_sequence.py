#!/usr/bin/env python3
"""Writes a tiny sequence (dataset-format.md) for the end-to-end test of moccd-eval: three 160x120
pinhole cameras, the hand-forearm limb drawn as a bright silhouette (thick segments elbow-wrist-tip)
on a textured background, six frames of lateral motion, sparse ground truth (frame 3 has none)."""
import math
import os
import sys

FRAMES = 6
W, H = 160, 120
F = 200.0
FOREARM, HAND = 0.27, 0.19
R1, R4 = 0.045, 0.042
# Camera centres in the world; all look along +z (R = I), so X_cam = X_world - centre.
CENTRES = [(-0.15, 0.0, 0.0), (0.15, 0.0, 0.0), (0.0, -0.15, 0.0)]


def phi_at(frame):
    return [-0.12 + 0.005 * frame, 0.0, 1.2, 0.0, 0.02 * frame, 0.0, 0.0, R1, R4]


def points(phi):
    def direction(alpha, beta):
        # Rz(beta) * Ry(alpha) * [1, 0, 0]
        return (math.cos(beta) * math.cos(alpha), math.sin(beta) * math.cos(alpha), -math.sin(alpha))
    p1 = tuple(phi[0:3])
    d1 = direction(phi[3], phi[4])
    p2 = tuple(p1[i] + FOREARM * d1[i] for i in range(3))
    d2 = direction(phi[5], phi[6])
    p3 = tuple(p2[i] + HAND * d2[i] for i in range(3))
    return p1, p2, p3


def project(c, x):
    cx, cy, cz = CENTRES[c]
    xc, yc, zc = x[0] - cx, x[1] - cy, x[2] - cz
    return (F * xc / zc + (W - 1) / 2.0, F * yc / zc + (H - 1) / 2.0, zc)


def distance_to_segment(px, py, a, b):
    ax, ay = a
    bx, by = b
    dx, dy = bx - ax, by - ay
    t = ((px - ax) * dx + (py - ay) * dy) / max(dx * dx + dy * dy, 1e-12)
    t = min(1.0, max(0.0, t))
    return math.hypot(px - (ax + t * dx), py - (ay + t * dy)), t


def render(c, phi):
    p1, p2, p3 = points(phi)
    q = [project(c, p) for p in (p1, p2, p3)]
    segments = [((q[0][0], q[0][1]), (q[1][0], q[1][1]), F * phi[7] / q[0][2], F * phi[8] / q[1][2]),
                ((q[1][0], q[1][1]), (q[2][0], q[2][1]), F * phi[8] / q[1][2], 0.3 * F * phi[8] / q[2][2])]
    pixels = bytearray()
    for y in range(H):
        for x in range(W):
            value = 40 + ((x // 8 + y // 8) % 2) * 25  # checkered clutter
            for a, b, ra, rb in segments:
                d, t = distance_to_segment(x, y, a, b)
                if d <= ra + t * (rb - ra):
                    value = 200
            pixels.append(value)
    return b"P5\n%d %d\n255\n" % (W, H) + bytes(pixels)


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    init = phi_at(0)
    init[0] += 0.01  # a coarse initialisation, not the truth
    with open(os.path.join(out, "sequence.yaml"), "w") as f:
        f.write("version: 1\nname: tiny_lateral\nframes: %d\nfps: 25\n" % FRAMES)
        f.write("forearm_length: %g\nhand_length: %g\n" % (FOREARM, HAND))
        f.write("init: [%s]\n" % ", ".join("%g" % v for v in init))
    with open(os.path.join(out, "rig.yaml"), "w") as f:
        f.write("version: 1\ncameras:\n")
        for c, (x, y, z) in enumerate(CENTRES):
            f.write("  - name: cam%d\n    resolution: [%d, %d]\n" % (c, W, H))
            f.write("    intrinsics: [%g, %g, %g, %g]\n" % (F, F, (W - 1) / 2.0, (H - 1) / 2.0))
            f.write("    distortion: [0, 0, 0, 0, 0]\n")
            f.write("    T_cam_world: [1, 0, 0, %g, 0, 1, 0, %g, 0, 0, 1, %g, 0, 0, 0, 1]\n" % (-x, -y, -z))
    with open(os.path.join(out, "groundtruth.csv"), "w") as f:
        f.write("frame,p1_x,p1_y,p1_z,p2_x,p2_y,p2_z,p3_x,p3_y,p3_z\n")
        for frame in range(FRAMES):
            if frame == 3:
                continue  # sparse: tracked, not scored
            p = points(phi_at(frame))
            f.write("%d,%s\n" % (frame, ",".join("%.6f" % v for q in p for v in q)))
    for c in range(len(CENTRES)):
        os.makedirs(os.path.join(out, "cam%d" % c), exist_ok=True)
        for frame in range(FRAMES):
            with open(os.path.join(out, "cam%d" % c, "%06d.pgm" % frame), "wb") as f:
                f.write(render(c, phi_at(frame)))


if __name__ == "__main__":
    main()
