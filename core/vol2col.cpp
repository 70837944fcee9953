#include "core/vol2col.h"

#include <algorithm>

namespace voxgrasp::detail {
namespace {

// The range [lo, hi) of output positions o with 0 <= o·s − p + k < n.
inline void valid_range(Index n, Index out, Index s, Index p, Index k, Index* lo, Index* hi) {
  // o·s >= p − k  and  o·s < n + p − k
  const Index a = p - k;
  Index l = a <= 0 ? 0 : (a + s - 1) / s;
  const Index b = n + p - k;  // o < ceil(b / s)
  Index h = b <= 0 ? 0 : (b + s - 1) / s;
  *lo = std::min(l, out);
  *hi = std::max(*lo, std::min(h, out));
}

// dst[ow] = src[ow·S + off] for ow in [lo, hi); S a compile-time stride so the gather vectorises.
template <int S, typename T>
inline void gather_row(T* __restrict dst, const T* __restrict src, Index off, Index lo, Index hi) {
  for (Index ow = lo; ow < hi; ++ow) dst[ow] = src[ow * S + off];
}
template <int S, typename T>
inline void scatter_row(T* __restrict dst, const T* __restrict src, Index off, Index lo, Index hi) {
  for (Index ow = lo; ow < hi; ++ow) dst[ow * S + off] += src[ow];
}

}  // namespace

template <typename T>
void vol2col(const ConvGeometry& g, const T* vol, T* col, Index od_begin, Index od_end) {
  const Index P = (od_end - od_begin) * g.Ho * g.Wo;
  const Index HWo = g.Ho * g.Wo;
  const Index s = g.stride;
  for (Index c = 0; c < g.C; ++c)
    for (Index a = 0; a < g.kd; ++a)
      for (Index b = 0; b < g.kh; ++b)
        for (Index e = 0; e < g.kw; ++e) {
          T* row = col + (((c * g.kd + a) * g.kh + b) * g.kw + e) * P;
          Index wlo, whi;
          valid_range(g.W, g.Wo, s, g.pw, e, &wlo, &whi);
          for (Index od = od_begin; od < od_end; ++od) {
            const Index id = od * s - g.pd + a;
            T* dst_d = row + (od - od_begin) * HWo;
            if (id < 0 || id >= g.D) {
              std::fill(dst_d, dst_d + HWo, T(0));
              continue;
            }
            for (Index oh = 0; oh < g.Ho; ++oh) {
              const Index ih = oh * s - g.ph + b;
              T* dst = dst_d + oh * g.Wo;
              if (ih < 0 || ih >= g.H) {
                std::fill(dst, dst + g.Wo, T(0));
                continue;
              }
              const T* src = vol + ((c * g.D + id) * g.H + ih) * g.W;
              const Index off = e - g.pw;
              for (Index ow = 0; ow < wlo; ++ow) dst[ow] = T(0);
              if (s == 1) {
                gather_row<1>(dst, src, off, wlo, whi);
              } else if (s == 2) {
                gather_row<2>(dst, src, off, wlo, whi);
              } else {
                for (Index ow = wlo; ow < whi; ++ow) dst[ow] = src[ow * s + off];
              }
              for (Index ow = whi; ow < g.Wo; ++ow) dst[ow] = T(0);
            }
          }
        }
}

template <typename T>
void col2vol(const ConvGeometry& g, const T* col, T* vol, Index od_begin, Index od_end) {
  const Index P = (od_end - od_begin) * g.Ho * g.Wo;
  const Index HWo = g.Ho * g.Wo;
  const Index s = g.stride;
  for (Index c = 0; c < g.C; ++c)
    for (Index a = 0; a < g.kd; ++a)
      for (Index b = 0; b < g.kh; ++b)
        for (Index e = 0; e < g.kw; ++e) {
          const T* row = col + (((c * g.kd + a) * g.kh + b) * g.kw + e) * P;
          Index wlo, whi;
          valid_range(g.W, g.Wo, s, g.pw, e, &wlo, &whi);
          for (Index od = od_begin; od < od_end; ++od) {
            const Index id = od * s - g.pd + a;
            if (id < 0 || id >= g.D) continue;
            const T* src_d = row + (od - od_begin) * HWo;
            for (Index oh = 0; oh < g.Ho; ++oh) {
              const Index ih = oh * s - g.ph + b;
              if (ih < 0 || ih >= g.H) continue;
              const T* src = src_d + oh * g.Wo;
              T* dst = vol + ((c * g.D + id) * g.H + ih) * g.W;
              const Index off = e - g.pw;
              if (s == 1) {
                scatter_row<1>(dst, src, off, wlo, whi);
              } else if (s == 2) {
                scatter_row<2>(dst, src, off, wlo, whi);
              } else {
                for (Index ow = wlo; ow < whi; ++ow) dst[ow * s + off] += src[ow];
              }
            }
          }
        }
}

template void vol2col<float>(const ConvGeometry&, const float*, float*, Index, Index);
template void vol2col<double>(const ConvGeometry&, const double*, double*, Index, Index);
template void col2vol<float>(const ConvGeometry&, const float*, float*, Index, Index);
template void col2vol<double>(const ConvGeometry&, const double*, double*, Index, Index);

}  // namespace voxgrasp::detail
