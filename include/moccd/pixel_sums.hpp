// The MOCCD's per-pixel sums (moccd.cpp), two at a time in the lanes of a GCC vector of two
// PixelReal (one SSE2 or NEON register), with the one-at-a-time versions they stand for: a side's
// weighted grey-value moments in the local statistics, and a sample point's information and pull
// in the normal sums. Each lane takes its pixels in the same order with the same operations as one
// at a time, so that the results are the same bits (where the compiler contracts neither into
// fused multiply-adds); tests/core/test_pixel_sums.cpp checks that on random windows.
#pragma once

#include <algorithm>
#include <cmath>

namespace moccd {

// Arithmetic of the MOCCD's per-pixel loops (sampling, local statistics, normal sums): double, or
// float in a build with MOCCD_PIXEL_FLOAT (CMake option of that name); positions along the normals
// and everything per sample point stay in Real. docs/performance.md measures both.
#ifdef MOCCD_PIXEL_FLOAT
using PixelReal = float;
#else
using PixelReal = double;
#endif

// Two PixelReal side by side, one per lane.
using PixelPair = PixelReal __attribute__((vector_size(2 * sizeof(PixelReal))));

// Weighted moments of one side's pixels: sum w, sum w I and sum w I^2.
struct SideMoments {
  PixelReal w = 0, wi = 0, wii = 0;
};

// Adds one pixel of grey value v with weight w to a side's moments.
inline void add_moments(PixelReal w, PixelReal v, SideMoments& m) {
  m.w += w;
  m.wi += w * v;
  m.wii += w * v * v;
}

// The moments of a window whose pixels weigh on the side they lie on only (gamma1 >= 1/2): the
// inner side's pixels j = -h..-1 with weights w_in[j], the outer side's j = 1..h with w_out[j],
// where centre[j] is pixel j's grey value, negative when it has none. One at a time this is
//   for j = -h..-1: if (centre[j] >= 0) add_moments(w_in[j], centre[j], inner)
//   for j = 1..h:   if (centre[j] >= 0) add_moments(w_out[j], centre[j], outer)
// Here both sides run at once, the inner side in lane 0 and the outer side in lane 1. A pixel
// without a grey value adds w = 0 and v = 0 instead of being skipped, which leaves sums that start
// at +0 and add weights >= 0 as they are.
inline void one_sided_moments(const float* centre, const PixelReal* w_in, const PixelReal* w_out,
                              int h, SideMoments& inner, SideMoments& outer) {
  const PixelPair zero = {0, 0};
  PixelPair sw = zero, swi = zero, swii = zero;
  for (int t = 0; t < h; ++t) {
    const PixelPair v = {centre[t - h], centre[t + 1]};
    const PixelPair w = {w_in[t - h], w_out[t + 1]};
    const auto has_value = v >= zero;
    const PixelPair wm = has_value ? w : zero;
    const PixelPair vm = has_value ? v : zero;
    const PixelPair wv = wm * vm;
    sw += wm;
    swi += wv;
    swii += wv * vm;
  }
  inner.w = sw[0];
  inner.wi = swi[0];
  inner.wii = swii[0];
  outer.w = sw[1];
  outer.wi = swi[1];
  outer.wii = swii[1];
}

// One sample point's share of the normal sums: its side statistics in the pixel arithmetic, its
// window's weights and profile, and the pixels that enter its sums.
struct PointTerms {
  PixelReal inv_sigma, mean_out, mean_in, var_out, var_in, contrast;
  const PixelReal* assignment;  // at j, j = -h..h
  const PixelReal* density;
  const float* centre;          // grey values, negative where a pixel has none
  int first, last;              // pixels j = first..last
};

// Adds the pixels j = from..to of one sample point to its normal sums (and, with_cost, its cost).
// Per pixel, the expected grey value is the fuzzy blend m_v = a m_out + (1 - a) m_in of the two
// sides, with variance s_v = a s_out + (1 - a) s_in; dm_v/dd = (m_out - m_in) a'(d).
inline void add_pixels(const PointTerms& p, int from, int to, bool with_cost,
                       PixelReal& information, PixelReal& pull, PixelReal& cost) {
  for (int j = from; j <= to; ++j) {
    const PixelReal v = p.centre[j];
    if (!(v >= 0)) continue;
    const PixelReal a = p.assignment[j];
    const PixelReal slope = p.contrast * p.density[j] * p.inv_sigma;
    const PixelReal mean = a * p.mean_out + (1 - a) * p.mean_in;
    const PixelReal var = a * p.var_out + (1 - a) * p.var_in;
    const PixelReal inv_var = 1 / var;
    const PixelReal residual = v - mean;
    information += slope * slope * inv_var;
    pull += slope * residual * inv_var;
    if (with_cost) cost += residual * residual * inv_var + std::log(var);
  }
}

// The normal sums (information, pull; no cost) of two sample points at once, point p0 in lane 0
// and p1 in lane 1, over the pixels both have (the first `common` of each); the rest of the longer
// one continues one pixel at a time. Each point's sums are those of add_pixels over its pixels
// first..last from 0; a pixel without a grey value adds +0 to both sums instead of being skipped,
// which leaves them as they are (neither is ever -0: both start at +0).
inline void accumulate_pair(const PointTerms& p0, const PointTerms& p1, PixelReal* information_of,
                            PixelReal* pull_of) {
  const PixelPair zero = {0, 0}, one = {1, 1};
  const PixelPair contrast = {p0.contrast, p1.contrast}, inv_sigma = {p0.inv_sigma, p1.inv_sigma};
  const PixelPair mean_out = {p0.mean_out, p1.mean_out}, mean_in = {p0.mean_in, p1.mean_in};
  const PixelPair var_out = {p0.var_out, p1.var_out}, var_in = {p0.var_in, p1.var_in};
  const int common = std::max(0, std::min(p0.last - p0.first, p1.last - p1.first) + 1);
  PixelPair information = zero, pull = zero;
  for (int t = 0; t < common; ++t) {
    const int j0 = p0.first + t, j1 = p1.first + t;
    const PixelPair v = {p0.centre[j0], p1.centre[j1]};
    const PixelPair a = {p0.assignment[j0], p1.assignment[j1]};
    const PixelPair density = {p0.density[j0], p1.density[j1]};
    const auto has_value = v >= zero;
    const PixelPair slope = contrast * density * inv_sigma;
    const PixelPair mean = a * mean_out + (one - a) * mean_in;
    const PixelPair var = a * var_out + (one - a) * var_in;
    const PixelPair inv_var = one / var;
    const PixelPair residual = v - mean;
    information += has_value ? slope * slope * inv_var : zero;
    pull += has_value ? slope * residual * inv_var : zero;
  }
  PixelReal information0 = information[0], pull0 = pull[0], cost0 = 0;
  PixelReal information1 = information[1], pull1 = pull[1], cost1 = 0;
  add_pixels(p0, p0.first + common, p0.last, false, information0, pull0, cost0);
  add_pixels(p1, p1.first + common, p1.last, false, information1, pull1, cost1);
  information_of[0] = information0;
  pull_of[0] = pull0;
  information_of[1] = information1;
  pull_of[1] = pull1;
}

}  // namespace moccd
