#pragma once
// The packed kernel of the paper's law in 2D: contact::model<hertz_viscoelastic, viscous_coulomb>
// evaluated two (SSE2) or four (AVX) contacts per instruction, with per lane the very operations
// of the laws' force functions in their order, so the same bits as the generic kernel
// (tests/contact/test_kernel.cpp). The model names it (contact::kernel_for below); the engine only asks
// whether its model's kernel is a kernels::packed_2d_kernel.

#include <talus/contact/hertz_viscoelastic.hpp>
#include <talus/contact/kernels/kernel.hpp>
#include <talus/contact/viscous_coulomb.hpp>

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>

#if defined(__AVX__) && !defined(TALUS_NO_AVX_KERNEL)
#define TALUS_AVX_KERNEL 1  // the four-lane kernel; TALUS_NO_AVX_KERNEL keeps the two-lane one
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace talus::contact {
namespace kernels {

/// Viscoelastic Hertz + viscous Coulomb on 2D memoryless contacts, several per instruction.
struct hertz_coulomb_2d {
#if defined(__SSE2__)
    /// Contacts [begin, end) of `c` (force on i (x, y), torque on i, torque on j; zeros when a
    /// pair does not touch), four per AVX instruction, else two. The zeros of non-touching pairs
    /// leave any sum unchanged (sums that start at +0 never reach -0). `index` non-null: the
    /// contacts are c[index[begin..end)]. `Output`: see packed_output; `j_end` bounds the j of
    /// scatter_own. Returns the number of touching pairs.
    template <bool Periodic, packed_output Output, class Entry>
    static std::size_t contacts(const Entry* c, const flat_2d& a, std::size_t begin, std::size_t end,
                                const std::uint32_t* index = nullptr, std::size_t j_end = 0) {
#if defined(TALUS_AVX_KERNEL)
        return contacts_avx<Periodic, Output>(c, a, begin, end, index, j_end);
#else
        return contacts_sse2<Periodic, Output>(c, a, begin, end, index, j_end);
#endif
    }

private:
    static constexpr std::size_t geometry_batch = 64;  ///< contact pairs per geometry pass (7 KB)

#if !defined(TALUS_AVX_KERNEL)
    /// contacts() two contacts per SSE2 instruction: lane 0 contact k, lane 1 contact k + 1.
    template <bool Periodic, packed_output Output, class Entry>
    static std::size_t contacts_sse2(const Entry* c, const flat_2d& a, std::size_t begin, std::size_t end,
                                     const std::uint32_t* index, [[maybe_unused]] std::size_t j_end) {
        std::size_t touched = 0;
        const __m128d half = _mm_set1_pd(0.5), one = _mm_set1_pd(1.0), zero = _mm_setzero_pd();
        const __m128d period = _mm_set1_pd(a.period);
        // (q + 1.5 2^52) - 1.5 2^52 rounds to nearest even for |q| < 2^51: std::nearbyint.
        const __m128d round_magic = _mm_set1_pd(6755399441055744.0);
        const auto entry = [&](std::size_t k) -> const Entry& { return c[index ? index[k] : k]; };
        // Two passes over each batch: the geometry (square roots and a division: long latency),
        // then the velocities, forces and scatter. Each pass's iterations are short and
        // independent, so the core overlaps many of them; one long pass left it waiting.
        struct geometry {
            __m128d nx, ny, overlap, root_overlap, arm_i, arm_j, touching;
        };
        geometry g[geometry_batch];
        for (std::size_t batch = begin; batch < end; batch += 2 * geometry_batch) {
            const std::size_t stop = std::min(end, batch + 2 * geometry_batch);
            for (std::size_t k = batch, m = 0; k < stop; k += 2, ++m) {
                const bool pair = k + 1 < stop;
                const Entry& c0 = entry(k);
                const Entry& c1 = entry(pair ? k + 1 : k);
                const std::size_t i0 = c0.i, j0 = c0.j, i1 = c1.i, j1 = c1.j;
                const __m128d xi0 = _mm_loadu_pd(a.x + 2 * i0), xi1 = _mm_loadu_pd(a.x + 2 * i1);
                const __m128d xj0 = _mm_loadu_pd(a.x + 2 * j0), xj1 = _mm_loadu_pd(a.x + 2 * j1);
                __m128d dx = _mm_sub_pd(_mm_unpacklo_pd(xj0, xj1), _mm_unpacklo_pd(xi0, xi1));
                const __m128d dy = _mm_sub_pd(_mm_unpackhi_pd(xj0, xj1), _mm_unpackhi_pd(xi0, xi1));
                if constexpr (Periodic) {
                    const __m128d q = _mm_div_pd(dx, period);
                    dx = _mm_sub_pd(dx, _mm_mul_pd(period, _mm_sub_pd(_mm_add_pd(q, round_magic), round_magic)));
                }
                const __m128d ri = _mm_setr_pd(a.rad[i0], a.rad[i1]), rj = _mm_setr_pd(a.rad[j0], a.rad[j1]);
                const __m128d reach = _mm_add_pd(ri, rj);
                const __m128d dist2 = _mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy));
                const __m128d touching = _mm_cmpnge_pd(dist2, _mm_mul_pd(reach, reach));
                const int lanes = _mm_movemask_pd(touching) & (pair ? 3 : 1);
                touched += static_cast<std::size_t>((lanes & 1) + (lanes >> 1));
                const __m128d dist = _mm_sqrt_pd(dist2);
                const __m128d inv = _mm_div_pd(one, dist);
                const __m128d overlap = _mm_sub_pd(reach, dist);
                g[m] = {_mm_mul_pd(dx, inv),
                        _mm_mul_pd(dy, inv),
                        overlap,
                        _mm_sqrt_pd(overlap),
                        _mm_sub_pd(ri, _mm_mul_pd(half, overlap)),
                        _mm_sub_pd(rj, _mm_mul_pd(half, overlap)),
                        touching};
            }
            for (std::size_t k = batch, m = 0; k < stop; k += 2, ++m) {
                const bool pair = k + 1 < stop;
                const Entry& c0 = entry(k);
                const Entry& c1 = entry(pair ? k + 1 : k);
                const std::size_t i0 = c0.i, j0 = c0.j, i1 = c1.i, j1 = c1.j;
                const __m128d nx = g[m].nx, ny = g[m].ny, overlap = g[m].overlap, touching = g[m].touching;
                const __m128d arm_i = g[m].arm_i, arm_j = g[m].arm_j;
                const int lanes = _mm_movemask_pd(touching) & (pair ? 3 : 1);
                const __m128d wi = _mm_setr_pd(a.w[i0], a.w[i1]), wj = _mm_setr_pd(a.w[j0], a.w[j1]);
                const __m128d spin = _mm_add_pd(_mm_mul_pd(wi, arm_i), _mm_mul_pd(wj, arm_j));
                const __m128d vi0 = _mm_loadu_pd(a.v + 2 * i0), vi1 = _mm_loadu_pd(a.v + 2 * i1);
                const __m128d vj0 = _mm_loadu_pd(a.v + 2 * j0), vj1 = _mm_loadu_pd(a.v + 2 * j1);
                const __m128d vrx = _mm_add_pd(_mm_sub_pd(_mm_unpacklo_pd(vi0, vi1), _mm_unpacklo_pd(vj0, vj1)),
                                               _mm_mul_pd(spin, _mm_sub_pd(zero, ny)));
                const __m128d vry =
                    _mm_add_pd(_mm_sub_pd(_mm_unpackhi_pd(vi0, vi1), _mm_unpackhi_pd(vj0, vj1)), _mm_mul_pd(spin, nx));
                const __m128d vn = _mm_add_pd(_mm_mul_pd(vrx, nx), _mm_mul_pd(vry, ny));
                // hertz_viscoelastic::force: max(k sqrt(d) (d + a d_dot), 0).
                const __m128d stiffness = _mm_setr_pd(c0.cache.normal.stiffness, c1.cache.normal.stiffness);
                const __m128d damping_time = _mm_setr_pd(c0.cache.normal.damping_time, c1.cache.normal.damping_time);
                __m128d fn = _mm_mul_pd(_mm_mul_pd(stiffness, g[m].root_overlap),
                                        _mm_add_pd(overlap, _mm_mul_pd(damping_time, vn)));
                fn = _mm_andnot_pd(_mm_cmplt_pd(fn, zero), fn);
                const __m128d vtx = _mm_sub_pd(vrx, _mm_mul_pd(vn, nx)), vty = _mm_sub_pd(vry, _mm_mul_pd(vn, ny));
                // viscous_coulomb::force: -gamma v_t, or -mu F_n v_t / |v_t| when that is smaller.
                const __m128d gamma = _mm_setr_pd(c0.cache.tangential.damping, c1.cache.tangential.damping);
                const __m128d mu = _mm_setr_pd(c0.cache.tangential.friction, c1.cache.tangential.friction);
                const __m128d cap = _mm_mul_pd(mu, fn);
                const __m128d vt2 = _mm_add_pd(_mm_mul_pd(vtx, vtx), _mm_mul_pd(vty, vty));
                const __m128d viscous = _mm_cmple_pd(_mm_mul_pd(_mm_mul_pd(gamma, gamma), vt2), _mm_mul_pd(cap, cap));
                // The sliding factor costs a square root and a division; only a touching lane
                // that slides needs it (few do in a bed), so a pair of sticking lanes skips it.
                __m128d factor = _mm_sub_pd(zero, gamma);
                if (_mm_movemask_pd(_mm_andnot_pd(viscous, touching)) & lanes) {
                    const __m128d sliding = _mm_div_pd(_mm_sub_pd(zero, cap), _mm_sqrt_pd(vt2));
                    factor = _mm_or_pd(_mm_and_pd(viscous, factor), _mm_andnot_pd(viscous, sliding));
                }
                const __m128d ftx = _mm_mul_pd(factor, vtx), fty = _mm_mul_pd(factor, vty);
                const __m128d fx = _mm_and_pd(touching, _mm_sub_pd(ftx, _mm_mul_pd(fn, nx)));
                const __m128d fy = _mm_and_pd(touching, _mm_sub_pd(fty, _mm_mul_pd(fn, ny)));
                const __m128d n_cross_ft = _mm_sub_pd(_mm_mul_pd(nx, fty), _mm_mul_pd(ny, ftx));
                const __m128d ti = _mm_and_pd(touching, _mm_mul_pd(arm_i, n_cross_ft));
                const __m128d tj = _mm_and_pd(touching, _mm_mul_pd(arm_j, n_cross_ft));
                if constexpr (Output == packed_output::scatter_own) {
                    // As scatter, j's share only when j is in this range (j > i, so j >= its start).
                    const __m128d f0 = _mm_unpacklo_pd(fx, fy);
                    _mm_storeu_pd(a.f + 2 * i0, _mm_add_pd(_mm_loadu_pd(a.f + 2 * i0), f0));
                    a.tq[i0] += _mm_cvtsd_f64(ti);
                    if (j0 < j_end) {
                        _mm_storeu_pd(a.f + 2 * j0, _mm_sub_pd(_mm_loadu_pd(a.f + 2 * j0), f0));
                        a.tq[j0] += _mm_cvtsd_f64(tj);
                    }
                    if (pair) {
                        const __m128d f1 = _mm_unpackhi_pd(fx, fy);
                        _mm_storeu_pd(a.f + 2 * i1, _mm_add_pd(_mm_loadu_pd(a.f + 2 * i1), f1));
                        a.tq[i1] += _mm_cvtsd_f64(_mm_unpackhi_pd(ti, ti));
                        if (j1 < j_end) {
                            _mm_storeu_pd(a.f + 2 * j1, _mm_sub_pd(_mm_loadu_pd(a.f + 2 * j1), f1));
                            a.tq[j1] += _mm_cvtsd_f64(_mm_unpackhi_pd(tj, tj));
                        }
                    }
                } else if constexpr (Output == packed_output::scatter_second) {
                    const __m128d f0 = _mm_unpacklo_pd(fx, fy);
                    _mm_storeu_pd(a.f + 2 * j0, _mm_sub_pd(_mm_loadu_pd(a.f + 2 * j0), f0));
                    a.tq[j0] += _mm_cvtsd_f64(tj);
                    if (pair) {
                        const __m128d f1 = _mm_unpackhi_pd(fx, fy);
                        _mm_storeu_pd(a.f + 2 * j1, _mm_sub_pd(_mm_loadu_pd(a.f + 2 * j1), f1));
                        a.tq[j1] += _mm_cvtsd_f64(_mm_unpackhi_pd(tj, tj));
                    }
                } else if constexpr (Output == packed_output::scatter) {
                    // Per particle the same sequence of additions as the scalar scatter.
                    const __m128d f0 = _mm_unpacklo_pd(fx, fy);
                    _mm_storeu_pd(a.f + 2 * i0, _mm_add_pd(_mm_loadu_pd(a.f + 2 * i0), f0));
                    _mm_storeu_pd(a.f + 2 * j0, _mm_sub_pd(_mm_loadu_pd(a.f + 2 * j0), f0));
                    a.tq[i0] += _mm_cvtsd_f64(ti);
                    a.tq[j0] += _mm_cvtsd_f64(tj);
                    if (pair) {
                        const __m128d f1 = _mm_unpackhi_pd(fx, fy);
                        _mm_storeu_pd(a.f + 2 * i1, _mm_add_pd(_mm_loadu_pd(a.f + 2 * i1), f1));
                        _mm_storeu_pd(a.f + 2 * j1, _mm_sub_pd(_mm_loadu_pd(a.f + 2 * j1), f1));
                        a.tq[i1] += _mm_cvtsd_f64(_mm_unpackhi_pd(ti, ti));
                        a.tq[j1] += _mm_cvtsd_f64(_mm_unpackhi_pd(tj, tj));
                    }
                }
            }
        }
        return touched;
    }
#endif  // !TALUS_AVX_KERNEL

#if defined(TALUS_AVX_KERNEL)
    /// [p0.x p0.y] ... [p3.x p3.y] -> xs = [p0.x p1.x p2.x p3.x], ys = [p0.y p1.y p2.y p3.y].
    [[gnu::always_inline]] static inline void transpose_pairs(__m128d p0, __m128d p1, __m128d p2, __m128d p3,
                                                              __m256d& xs, __m256d& ys) {
        const __m256d even = _mm256_insertf128_pd(_mm256_castpd128_pd256(p0), p2, 1);
        const __m256d odd = _mm256_insertf128_pd(_mm256_castpd128_pd256(p1), p3, 1);
        xs = _mm256_unpacklo_pd(even, odd);
        ys = _mm256_unpackhi_pd(even, odd);
    }

    /// contacts() four contacts per AVX instruction: lane l is contact k + l, with the very
    /// operations of the two-lane kernel per lane, in its order (so the same bits as long as the
    /// compiler does not fuse a multiply and an add: build with -ffp-contract=off when FMA is on).
    template <bool Periodic, packed_output Output, class Entry>
    static std::size_t contacts_avx(const Entry* c, const flat_2d& a, std::size_t begin, std::size_t end,
                                    const std::uint32_t* index, [[maybe_unused]] std::size_t j_end) {
        // The constants are loaded in pairs: (k, a) and (gamma, mu) must stay adjacent.
        static_assert(offsetof(contact::hertz_viscoelastic::pair_cache, damping_time) == sizeof(double) &&
                      offsetof(contact::viscous_coulomb::pair_cache, friction) == sizeof(double));
        std::size_t touched = 0;
        const __m256d half = _mm256_set1_pd(0.5), one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();
        const __m256d period = _mm256_set1_pd(a.period);
        const __m256d round_magic = _mm256_set1_pd(6755399441055744.0);  // as in the two-lane kernel
        const auto entry = [&](std::size_t k) -> const Entry& { return c[index ? index[k] : k]; };
        struct geometry {
            __m256d nx, ny, overlap, root_overlap, arm_i, arm_j, touching;
        };
        constexpr std::size_t groups = geometry_batch / 2;  // same 128 contacts (7 KB) per batch
        geometry g[groups];
        for (std::size_t batch = begin; batch < end; batch += 4 * groups) {
            const std::size_t stop = std::min(end, batch + 4 * groups);
            for (std::size_t k = batch, m = 0; k < stop; k += 4, ++m) {
                const std::size_t lanes_in = std::min<std::size_t>(4, stop - k);
                const Entry& c0 = entry(k);
                const Entry& c1 = entry(lanes_in > 1 ? k + 1 : k);
                const Entry& c2 = entry(lanes_in > 2 ? k + 2 : k);
                const Entry& c3 = entry(lanes_in > 3 ? k + 3 : k);
                __m256d xi, yi, xj, yj;
                transpose_pairs(_mm_loadu_pd(a.x + 2 * c0.i), _mm_loadu_pd(a.x + 2 * c1.i),
                                _mm_loadu_pd(a.x + 2 * c2.i), _mm_loadu_pd(a.x + 2 * c3.i), xi, yi);
                transpose_pairs(_mm_loadu_pd(a.x + 2 * c0.j), _mm_loadu_pd(a.x + 2 * c1.j),
                                _mm_loadu_pd(a.x + 2 * c2.j), _mm_loadu_pd(a.x + 2 * c3.j), xj, yj);
                __m256d dx = _mm256_sub_pd(xj, xi);
                const __m256d dy = _mm256_sub_pd(yj, yi);
                if constexpr (Periodic) {
                    const __m256d q = _mm256_div_pd(dx, period);
                    dx = _mm256_sub_pd(
                        dx, _mm256_mul_pd(period, _mm256_sub_pd(_mm256_add_pd(q, round_magic), round_magic)));
                }
                const __m256d ri = _mm256_setr_pd(a.rad[c0.i], a.rad[c1.i], a.rad[c2.i], a.rad[c3.i]);
                const __m256d rj = _mm256_setr_pd(a.rad[c0.j], a.rad[c1.j], a.rad[c2.j], a.rad[c3.j]);
                const __m256d reach = _mm256_add_pd(ri, rj);
                const __m256d dist2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
                const __m256d touching = _mm256_cmp_pd(dist2, _mm256_mul_pd(reach, reach), _CMP_NGE_UQ);
                touched += static_cast<std::size_t>(
                    std::popcount(static_cast<unsigned>(_mm256_movemask_pd(touching)) & ((1u << lanes_in) - 1u)));
                const __m256d dist = _mm256_sqrt_pd(dist2);
                const __m256d inv = _mm256_div_pd(one, dist);
                const __m256d overlap = _mm256_sub_pd(reach, dist);
                g[m] = {_mm256_mul_pd(dx, inv),
                        _mm256_mul_pd(dy, inv),
                        overlap,
                        _mm256_sqrt_pd(overlap),
                        _mm256_sub_pd(ri, _mm256_mul_pd(half, overlap)),
                        _mm256_sub_pd(rj, _mm256_mul_pd(half, overlap)),
                        touching};
            }
            for (std::size_t k = batch, m = 0; k < stop; k += 4, ++m) {
                const std::size_t lanes_in = std::min<std::size_t>(4, stop - k);
                const Entry* lane[4] = {&entry(k), &entry(lanes_in > 1 ? k + 1 : k), &entry(lanes_in > 2 ? k + 2 : k),
                                        &entry(lanes_in > 3 ? k + 3 : k)};
                const std::uint32_t i0 = lane[0]->i, i1 = lane[1]->i, i2 = lane[2]->i, i3 = lane[3]->i;
                const std::uint32_t j0 = lane[0]->j, j1 = lane[1]->j, j2 = lane[2]->j, j3 = lane[3]->j;
                const __m256d nx = g[m].nx, ny = g[m].ny, overlap = g[m].overlap, touching = g[m].touching;
                const __m256d arm_i = g[m].arm_i, arm_j = g[m].arm_j;
                const unsigned lanes = static_cast<unsigned>(_mm256_movemask_pd(touching)) & ((1u << lanes_in) - 1u);
                const __m256d wi = _mm256_setr_pd(a.w[i0], a.w[i1], a.w[i2], a.w[i3]);
                const __m256d wj = _mm256_setr_pd(a.w[j0], a.w[j1], a.w[j2], a.w[j3]);
                const __m256d spin = _mm256_add_pd(_mm256_mul_pd(wi, arm_i), _mm256_mul_pd(wj, arm_j));
                __m256d vxi, vyi, vxj, vyj;
                transpose_pairs(_mm_loadu_pd(a.v + 2 * i0), _mm_loadu_pd(a.v + 2 * i1), _mm_loadu_pd(a.v + 2 * i2),
                                _mm_loadu_pd(a.v + 2 * i3), vxi, vyi);
                transpose_pairs(_mm_loadu_pd(a.v + 2 * j0), _mm_loadu_pd(a.v + 2 * j1), _mm_loadu_pd(a.v + 2 * j2),
                                _mm_loadu_pd(a.v + 2 * j3), vxj, vyj);
                const __m256d vrx =
                    _mm256_add_pd(_mm256_sub_pd(vxi, vxj), _mm256_mul_pd(spin, _mm256_sub_pd(zero, ny)));
                const __m256d vry = _mm256_add_pd(_mm256_sub_pd(vyi, vyj), _mm256_mul_pd(spin, nx));
                const __m256d vn = _mm256_add_pd(_mm256_mul_pd(vrx, nx), _mm256_mul_pd(vry, ny));
                // The contact constants: (k, a) and (gamma, mu) are adjacent in each entry.
                __m256d stiffness, damping_time, gamma, mu;
                transpose_pairs(_mm_loadu_pd(&lane[0]->cache.normal.stiffness),
                                _mm_loadu_pd(&lane[1]->cache.normal.stiffness),
                                _mm_loadu_pd(&lane[2]->cache.normal.stiffness),
                                _mm_loadu_pd(&lane[3]->cache.normal.stiffness), stiffness, damping_time);
                transpose_pairs(_mm_loadu_pd(&lane[0]->cache.tangential.damping),
                                _mm_loadu_pd(&lane[1]->cache.tangential.damping),
                                _mm_loadu_pd(&lane[2]->cache.tangential.damping),
                                _mm_loadu_pd(&lane[3]->cache.tangential.damping), gamma, mu);
                __m256d fn = _mm256_mul_pd(_mm256_mul_pd(stiffness, g[m].root_overlap),
                                           _mm256_add_pd(overlap, _mm256_mul_pd(damping_time, vn)));
                fn = _mm256_andnot_pd(_mm256_cmp_pd(fn, zero, _CMP_LT_OS), fn);
                const __m256d vtx = _mm256_sub_pd(vrx, _mm256_mul_pd(vn, nx));
                const __m256d vty = _mm256_sub_pd(vry, _mm256_mul_pd(vn, ny));
                const __m256d cap = _mm256_mul_pd(mu, fn);
                const __m256d vt2 = _mm256_add_pd(_mm256_mul_pd(vtx, vtx), _mm256_mul_pd(vty, vty));
                const __m256d viscous =
                    _mm256_cmp_pd(_mm256_mul_pd(_mm256_mul_pd(gamma, gamma), vt2), _mm256_mul_pd(cap, cap), _CMP_LE_OS);
                __m256d factor = _mm256_sub_pd(zero, gamma);
                if (static_cast<unsigned>(_mm256_movemask_pd(_mm256_andnot_pd(viscous, touching))) & lanes) {
                    const __m256d sliding = _mm256_div_pd(_mm256_sub_pd(zero, cap), _mm256_sqrt_pd(vt2));
                    factor = _mm256_blendv_pd(sliding, factor, viscous);
                }
                const __m256d ftx = _mm256_mul_pd(factor, vtx), fty = _mm256_mul_pd(factor, vty);
                const __m256d fx = _mm256_and_pd(touching, _mm256_sub_pd(ftx, _mm256_mul_pd(fn, nx)));
                const __m256d fy = _mm256_and_pd(touching, _mm256_sub_pd(fty, _mm256_mul_pd(fn, ny)));
                const __m256d n_cross_ft = _mm256_sub_pd(_mm256_mul_pd(nx, fty), _mm256_mul_pd(ny, ftx));
                alignas(32) double ti[4], tj[4];
                _mm256_store_pd(ti, _mm256_and_pd(touching, _mm256_mul_pd(arm_i, n_cross_ft)));
                _mm256_store_pd(tj, _mm256_and_pd(touching, _mm256_mul_pd(arm_j, n_cross_ft)));
                const __m256d even = _mm256_unpacklo_pd(fx, fy), odd = _mm256_unpackhi_pd(fx, fy);
                const __m128d f[4] = {_mm256_castpd256_pd128(even), _mm256_castpd256_pd128(odd),
                                      _mm256_extractf128_pd(even, 1), _mm256_extractf128_pd(odd, 1)};
                const std::uint32_t is[4] = {i0, i1, i2, i3}, js[4] = {j0, j1, j2, j3};
                // Lane by lane, in contact order: per particle the additions of the two-lane kernel.
                const auto scatter_lane = [&](std::size_t l) {
                    const std::size_t i = is[l], j = js[l];
                    if constexpr (Output != packed_output::scatter_second) {
                        _mm_storeu_pd(a.f + 2 * i, _mm_add_pd(_mm_loadu_pd(a.f + 2 * i), f[l]));
                        a.tq[i] += ti[l];
                    }
                    if (Output != packed_output::scatter_own || j < j_end) {
                        _mm_storeu_pd(a.f + 2 * j, _mm_sub_pd(_mm_loadu_pd(a.f + 2 * j), f[l]));
                        a.tq[j] += tj[l];
                    }
                };
                if (lanes_in == 4) {
                    scatter_lane(0), scatter_lane(1), scatter_lane(2), scatter_lane(3);
                } else {
                    for (std::size_t l = 0; l < lanes_in; ++l) scatter_lane(l);
                }
            }
        }
        return touched;
    }
#endif  // TALUS_AVX_KERNEL
#endif  // __SSE2__
};

}  // namespace kernels

/// The model of the paper's two laws names the packed kernel.
template <>
struct kernel_for<hertz_viscoelastic, viscous_coulomb> {
    using type = kernels::hertz_coulomb_2d;
};

}  // namespace talus::contact
