#!/usr/bin/env python3
"""Builds the golden pose datagram of test_pose_stream.cpp from docs/pose-stream.md alone (struct,
hmac, zlib), independently of the C++ encoder. Run once; its output is golden_datagram.inc."""
import hashlib
import hmac
import struct
import zlib

key = bytes(range(1, 33))
points = [0.1 * (i + 1) + 0.01 * j - 0.05 for i in range(3) for j in range(3)]
point_cov = [1e-4 * (i + 1) + 1e-6 * j for i in range(3) for j in range(6)]
phi = [0.25 * i - 1.0 for i in range(9)]
phi_var = [1e-3 / (i + 1) for i in range(9)]

body = struct.pack("<4sHHQQQQQBBBBbBBBBBHI", b"MCPS", 1, 484,
                   0x0102030405060708, 42, 17, 1000000123, 1004000456,
                   1, 1, 0x07, 0x05, 2, 1, 3, 1, 0, 0, 9, 1)
body += struct.pack("<9d", *points) + struct.pack("<9d", *phi)
body += struct.pack("<18d", *point_cov) + struct.pack("<9d", *phi_var)
body += struct.pack("<3d", 0.71, 0.125, 0.0042)
assert len(body) == 448
body += struct.pack("<I", zlib.crc32(body))
datagram = body + hmac.new(key, body, hashlib.sha256).digest()
assert len(datagram) == 484
hexed = datagram.hex()
for i in range(0, len(hexed), 96):
    print('    "%s"' % hexed[i:i + 96])
