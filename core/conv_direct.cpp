#include "core/conv_direct.h"

#include <algorithm>

namespace voxgrasp::detail {
namespace {

// [lo, hi) = the o in [0, n_out) with 0 <= o + off < n_in.
inline void shifted_range(Index n_out, Index n_in, Index off, Index* lo, Index* hi) {
  *lo = std::max<Index>(0, -off);
  *hi = std::max(*lo, std::min(n_out, n_in - off));
}

}  // namespace

bool conv_direct_applies(const ConvGeometry& g, Index Cout) {
  // Only one output channel: for one *input* channel (enc1, 1 → 8) the GEMM over vol2col columns
  // measured 3.5× faster than this kernel (27 short row updates per output row do not pay).
  return g.stride == 1 && Cout == 1 && g.W <= kConvDirectMaxW && g.Wo <= kConvDirectMaxW;
}

template <typename T>
void conv_direct_forward(const ConvGeometry& g, Index Cout, const T* w, const T* vol, T* y, Index co_begin,
                         Index co_end) {
  const Index k3 = g.kd * g.kh * g.kw;
  alignas(64) T acc[kConvDirectMaxW];
  for (Index co = co_begin; co < co_end; ++co)
    for (Index od = 0; od < g.Do; ++od)
      for (Index oh = 0; oh < g.Ho; ++oh) {
        std::fill(acc, acc + g.Wo, T(0));
        for (Index c = 0; c < g.C; ++c)
          for (Index a = 0; a < g.kd; ++a) {
            const Index id = od - g.pd + a;
            if (id < 0 || id >= g.D) continue;
            for (Index b = 0; b < g.kh; ++b) {
              const Index ih = oh - g.ph + b;
              if (ih < 0 || ih >= g.H) continue;
              const T* __restrict src = vol + ((c * g.D + id) * g.H + ih) * g.W;
              const T* wk = w + (co * g.C + c) * k3 + (a * g.kh + b) * g.kw;
              for (Index e = 0; e < g.kw; ++e) {
                const Index off = e - g.pw;
                Index lo, hi;
                shifted_range(g.Wo, g.W, off, &lo, &hi);
                const T wv = wk[e];
#pragma omp simd
                for (Index ow = lo; ow < hi; ++ow) acc[ow] += wv * src[ow + off];
              }
            }
          }
        std::copy(acc, acc + g.Wo, y + ((co * g.Do + od) * g.Ho + oh) * g.Wo);
      }
}

template <typename T>
void conv_direct_input_grad(const ConvGeometry& g, Index Cout, const T* w, const T* gout, T* gvol) {
  const Index k3 = g.kd * g.kh * g.kw;
  alignas(64) T acc[kConvDirectMaxW];
  for (Index c = 0; c < g.C; ++c)
    for (Index id = 0; id < g.D; ++id)
      for (Index ih = 0; ih < g.H; ++ih) {
        std::fill(acc, acc + g.W, T(0));
        for (Index co = 0; co < Cout; ++co)
          for (Index a = 0; a < g.kd; ++a) {
            const Index od = id + g.pd - a;
            if (od < 0 || od >= g.Do) continue;
            for (Index b = 0; b < g.kh; ++b) {
              const Index oh = ih + g.ph - b;
              if (oh < 0 || oh >= g.Ho) continue;
              const T* __restrict src = gout + ((co * g.Do + od) * g.Ho + oh) * g.Wo;
              const T* wk = w + (co * g.C + c) * k3 + (a * g.kh + b) * g.kw;
              for (Index e = 0; e < g.kw; ++e) {
                const Index off = g.pw - e;  // ow = iw + pw − e
                Index lo, hi;
                shifted_range(g.W, g.Wo, off, &lo, &hi);
                const T wv = wk[e];
#pragma omp simd
                for (Index iw = lo; iw < hi; ++iw) acc[iw] += wv * src[iw + off];
              }
            }
          }
        T* dst = gvol + ((c * g.D + id) * g.H + ih) * g.W;
#pragma omp simd
        for (Index iw = 0; iw < g.W; ++iw) dst[iw] += acc[iw];
      }
}

#define VG_INSTANTIATE(T)                                                                                 \
  template void conv_direct_forward<T>(const ConvGeometry&, Index, const T*, const T*, T*, Index, Index); \
  template void conv_direct_input_grad<T>(const ConvGeometry&, Index, const T*, const T*, T*);
VG_INSTANTIATE(float)
VG_INSTANTIATE(double)
#undef VG_INSTANTIATE

}  // namespace voxgrasp::detail
