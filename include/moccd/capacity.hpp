// Every compile-time capacity of the firmware, in one place. Fixed-size storage everywhere in the
// tracker is sized from these; nothing grows after init. Each entry says what it costs.
#pragma once

#include <cstddef>

namespace moccd {
namespace capacity {

// Cameras of the rig. The sensor head has three; every per-camera array scales with this.
inline constexpr int kMaxCameras = 3;

// Model parameters: phi = [p1x, p1y, p1z, alpha1, beta1, alpha2, beta2, r1, r4] (paper Eq. 4).
inline constexpr int kPhiDim = 9;

// Points of the 3D silhouette outline per camera: 6 radii on each side plus the fingertip.
inline constexpr int kOutlinePoints = 13;

// Axial cross-sections of the cone model: 7 (six with a radius and the tip of the last cone).
inline constexpr int kSections = 7;

// Sample points along the projected contour per camera. The MOCCD's cost is linear in this; its
// per-point storage (Jacobian 2x9, statistics) is about 0.5 KiB.
inline constexpr int kMaxSamplePoints = 96;

// Pixels sampled along one normal (both sides together): 2 h + 1 at the widest window.
inline constexpr int kMaxPixelsPerNormal = 81;

// Kalman filters (and MOCCD instances) in the bank: constant position, velocity, acceleration.
inline constexpr int kMaxFilters = 3;

// Largest state of a kinematic model: position, velocity and acceleration of the 9 parameters.
inline constexpr int kMaxStateDim = 3 * kPhiDim;

// Largest image a camera may deliver. The frame pool holds kFramePoolSlots * kMaxCameras images of
// this size in 16-bit pixels: 4 * 3 * 1280 * 1024 * 2 bytes = 30 MiB.
inline constexpr int kMaxImageWidth = 1280;
inline constexpr int kMaxImageHeight = 1024;
inline constexpr std::size_t kMaxImagePixels =
    static_cast<std::size_t>(kMaxImageWidth) * static_cast<std::size_t>(kMaxImageHeight);

// Frame sets in a capture source's pool: one being filled, one tracked, one published, one spare.
inline constexpr int kFramePoolSlots = 4;

// Driver buffers per camera of a streaming capture backend (V4L2 mmap buffers, libcamera frame
// buffers). Each holds one raw image in driver memory (mmap, not heap); 4 are the usual choice,
// the per-camera bookkeeping is a few hundred bytes a buffer.
inline constexpr int kMaxCaptureBuffers = 8;

// Fault events a replay source can inject at once (file HAL fault tests); 48 bytes each.
inline constexpr int kMaxFaultEvents = 16;

// Longest file path any init-time parser keeps, and the length of a status message.
inline constexpr int kMaxPathLength = 512;
inline constexpr int kMaxMessageLength = 256;

}  // namespace capacity
}  // namespace moccd
