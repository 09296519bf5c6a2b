/* noise_sc_k.c - the row kernels of simplex and cellular noise, TN_VL samples at a time.
 *
 * Each lane does what teanoise_core.h does for one sample, operation for operation (the same
 * float operations in the same order, selects for the branches), so rows equal the point
 * functions bit for bit; a row's last n % TN_VL samples call teanoise_core.h itself. The
 * lattice data comes from tables the fill made once per tile (lib/noise_fill_sc.c): simplex
 * reads its corners' gradients (2D) or hashes (3D, decoded here) from a box of lattice points,
 * cellular its candidates from per-column arrays of the lattice rows around the pixel row.
 * Coordinates here are finite and below 2^22 in magnitude (the fill checks), where
 * float-to-int conversion is floor's. */
#include "simd.h"

#if defined(__AVX2__) || defined(__AVX512F__)
#include <immintrin.h>
#endif

/* floor on every lane, as floorf for finite |v| < 2^31: truncate, step down where that went
 * up, and keep zeros as they are (floorf(-0) is -0). */
static inline tn_vf floorv(tn_vf v)
{
    tn_vf t = __builtin_convertvector(__builtin_convertvector(v, tn_vi), tn_vf);
    t = tn_self(t > v, t - 1.0f, t);
    return tn_self(v == 0.0f, v, t);
}

static inline tn_vi toint(tn_vf v)
{
    return __builtin_convertvector(v, tn_vi);
}

static inline tn_vu gatheru(const tn_u32 *b, tn_vi idx)
{
#if defined(__AVX512F__) && TN_VL == 16
    return (tn_vu)_mm512_i32gather_epi32((__m512i)idx, b, 4);
#elif defined(__AVX2__) && TN_VL == 8
    return (tn_vu)_mm256_i32gather_epi32((const int *)b, (__m256i)idx, 4);
#else
    tn_vu r = {0};
    int l;
    for (l = 0; l < TN_VL; l++)
        r[l] = b[idx[l]];
    return r;
#endif
}

static inline tn_vf w0v(tn_vf a)
{
    return tn_self(a > 0.0f, a, tn_splatf(0.0f));
}

/* ---- simplex --------------------------------------------------------------------------- */

/* Whether any lane of m is nonzero. */
static inline int anyv(tn_vi m)
{
#if defined(__AVX512F__) && TN_VL == 16
    return _mm512_test_epi32_mask((__m512i)m, (__m512i)m) != 0;
#elif defined(__AVX2__) && TN_VL == 8
    return !_mm256_testz_si256((__m256i)m, (__m256i)m);
#else
    int l, r = 0;
    for (l = 0; l < TN_VL; l++)
        r |= m[l] != 0;
    return r;
#endif
}

static inline tn_vf pickf(tn_vf v, tn_vi idx)
{
    return __builtin_shuffle(v, idx);
}

/* The three corners' gradients of every lane from the box's gradient tables. Near: the
 * lanes' cells (ci, cj) lie in columns base .. base + TN_VL - 2 of lattice rows j0, j0 + 1,
 * so every corner is in one vector loaded from rows j0 .. j0 + 2 at column base, picked by
 * lane (the usual case: a vector of samples spans a fraction of a cell); else by gathers. */
static inline void sgrad2_corners(const tn__sbox *b, tn_vi ci, tn_vi cj, tn_vi m1, tn_vf g[6])
{
    const tn_vi W = (tn_vi){0} + b->w;
    int32_t i0 = ci[0] < ci[TN_VL - 1] ? ci[0] : ci[TN_VL - 1];
    int32_t j0 = cj[0] < cj[TN_VL - 1] ? cj[0] : cj[TN_VL - 1];
    tn_vi r = ci - i0, dj = cj - j0;
    if (!anyv(((tn_vu)r > tn_splatu(TN_VL - 2)) | ((tn_vu)dj > 1u))) {
        size_t o = (size_t)(i0 - b->imin) + (size_t)(j0 - b->jmin) * (size_t)b->w;
        tn_vi mj = dj != 0, r1 = r + 1;
        int c;
        for (c = 0; c < 2; c++) {
            const float *t = (c ? b->gy : b->gx) + o;
            tn_vf l0 = tn_ldf(t), l1 = tn_ldf(t + b->w), l2 = tn_ldf(t + 2 * (size_t)b->w);
            tn_vf p0a = pickf(l0, r), p1a = pickf(l1, r), p2a = pickf(l2, r);
            tn_vf p0b = pickf(l0, r1), p1b = pickf(l1, r1), p2b = pickf(l2, r1);
            /* corners: 0 (ci, cj), 1 (ci + 1, cj) or (ci, cj + 1), 2 (ci + 1, cj + 1) */
            g[c] = tn_self(mj, p1a, p0a);
            g[2 + c] = tn_self(m1, tn_self(mj, p1b, p0b), tn_self(mj, p2a, p1a));
            g[4 + c] = tn_self(mj, p2b, p1b);
        }
    } else {
        tn_vi q0 = (ci - b->imin) + (cj - b->jmin) * W;
        tn_vi q1 = q0 + ((m1 & 1) | (~m1 & W)), q2 = q0 + W + 1;
        g[0] = (tn_vf)gatheru((const tn_u32 *)b->gx, q0);
        g[1] = (tn_vf)gatheru((const tn_u32 *)b->gy, q0);
        g[2] = (tn_vf)gatheru((const tn_u32 *)b->gx, q1);
        g[3] = (tn_vf)gatheru((const tn_u32 *)b->gy, q1);
        g[4] = (tn_vf)gatheru((const tn_u32 *)b->gx, q2);
        g[5] = (tn_vf)gatheru((const tn_u32 *)b->gy, q2);
    }
}

void TN_V(tn__simplex2_row)(float *out, const float *xs, size_t n, float y, const tn__sbox *b)
{
    const float F2 = TN_CORE_SIMPLEX_F2, G2 = TN_CORE_SIMPLEX_G2, G22 = TN_CORE_SIMPLEX_G2 * 2.0f;
    size_t i = 0;
    for (; i + TN_VL <= n; i += TN_VL) {
        tn_vf x = tn_ldf(xs + i), s = (x + y) * F2, sx = x + s, sy = y + s;
        tn_vf fx = floorv(sx), fy = floorv(sy), tx = sx - fx, ty = sy - fy;
        tn_vi m1 = tx > ty;
        tn_vf i1 = tn_self(m1, tn_splatf(1.0f), tn_splatf(0.0f));
        tn_vf j1 = tn_self(m1, tn_splatf(0.0f), tn_splatf(1.0f));
        tn_vf u = (tx + ty) * G2, x0 = tx - u, y0 = ty - u;
        tn_vf x1 = (x0 - i1) + G2, y1 = (y0 - j1) + G2;
        tn_vf x2 = (x0 - 1.0f) + G22, y2 = (y0 - 1.0f) + G22;
        tn_vf a0 = w0v((0.5f - x0 * x0) - y0 * y0), a1 = w0v((0.5f - x1 * x1) - y1 * y1);
        tn_vf a2 = w0v((0.5f - x2 * x2) - y2 * y2);
        tn_vf b0 = a0 * a0, b1 = a1 * a1, b2 = a2 * a2;
        tn_vf g[6], n0, n1, n2;
        sgrad2_corners(b, toint(fx), toint(fy), m1, g);
        n0 = (b0 * b0) * (g[0] * x0 + g[1] * y0);
        n1 = (b1 * b1) * (g[2] * x1 + g[3] * y1);
        n2 = (b2 * b2) * (g[4] * x2 + g[5] * y2);
        tn_stf(out + i, (((0.0f + n0) + n1) + n2) * TN_CORE_SIMPLEX_S2);
    }
    for (; i < n; i++)
        out[i] = tn_core_simplex2(xs[i], y, b->key, b->rounds);
}

/* tn_core_sdot3 on every lane. */
static inline tn_vf sdot3v(tn_vu h, tn_vf dx, tn_vf dy, tn_vf dz)
{
    tn_vu gu = ((h >> 16) * 12u) >> 16;
    tn_vi g = (tn_vi)gu;
    tn_vf u = tn_self(g < 8, dx, dy);
    tn_vf v = tn_self(g < 4, dy, dz);
    u = (tn_vf)((tn_vu)u ^ (gu << 31));
    v = (tn_vf)((tn_vu)v ^ ((gu & 2u) << 30));
    return u + v;
}

void TN_V(tn__simplex3_row)(float *out, const float *xs, size_t n, float y, float z,
                            const tn__sbox *b)
{
    const float F3 = TN_CORE_SIMPLEX_F3, G3 = TN_CORE_SIMPLEX_G3;
    const float G32 = TN_CORE_SIMPLEX_G3 * 2.0f, G33 = TN_CORE_SIMPLEX_G3 * 3.0f;
    const tn_vi W = (tn_vi){0} + b->w, WH = (tn_vi){0} + b->w * b->h;
    size_t i = 0;
    for (; i + TN_VL <= n; i += TN_VL) {
        tn_vf x = tn_ldf(xs + i), s = ((x + y) + z) * F3;
        tn_vf sx = x + s, sy = y + s, sz = z + s;
        tn_vf fx = floorv(sx), fy = floorv(sy), fz = floorv(sz);
        tn_vf tx = sx - fx, ty = sy - fy, tz = sz - fz;
        tn_vi q0 = (toint(fx) - b->imin) + (toint(fy) - b->jmin) * W + (toint(fz) - b->lmin) * WH;
        /* ranks: each comparison scores 1 for one of its pair (masks are -1 where true) */
        tn_vi cxy = tx > ty, cxz = tx > tz, cyz = ty > tz;
        tn_vi rx = -(cxy + cxz), ry = 1 + cxy - cyz, rz = 3 - rx - ry;
        tn_vf u = ((tx + ty) + tz) * G3, x0 = tx - u, y0 = ty - u, z0 = tz - u;
        tn_vf acc = tn_splatf(0.0f);
        int c;
        for (c = 0; c < 4; c++) {
            tn_vi sa = c == 0 ? (tn_vi){0} : (rx >= 3 - c) & 1;
            tn_vi sb = c == 0 ? (tn_vi){0} : (ry >= 3 - c) & 1;
            tn_vi se = c == 0 ? (tn_vi){0} : (rz >= 3 - c) & 1;
            float gq = c == 0 ? 0.0f : c == 1 ? G3 : c == 2 ? G32 : G33;
            tn_vf dx = x0, dy = y0, dz = z0, a, bb;
            if (c > 0) {
                dx = (x0 - __builtin_convertvector(sa, tn_vf)) + gq;
                dy = (y0 - __builtin_convertvector(sb, tn_vf)) + gq;
                dz = (z0 - __builtin_convertvector(se, tn_vf)) + gq;
            }
            a = w0v(((0.5f - dx * dx) - dy * dy) - dz * dz);
            bb = a * a;
            acc = acc + (bb * bb) * sdot3v(gatheru(b->m, q0 + sa + sb * W + se * WH), dx, dy, dz);
        }
        tn_stf(out + i, acc * TN_CORE_SIMPLEX_S3);
    }
    for (; i < n; i++)
        out[i] = tn_core_simplex3(xs[i], y, z, b->key, b->rounds);
}

/* ---- cellular -------------------------------------------------------------------------- */

/* tn_core_sqrt_f32 on every lane. */
static inline tn_vf sqrtv(tn_vf a)
{
    tn_vf y = (tn_vf)(tn_splatu(0x5F375A86u) - ((tn_vu)a >> 1));
    tn_vf h = 0.5f * a, s;
    y = y * (1.5f - h * y * y);
    y = y * (1.5f - h * y * y);
    s = a * y;
    return s + 0.5f * y * (a - s * s);
}

static inline tn_vf absv(tn_vf a)
{
    return (tn_vf)((tn_vu)a & 0x7FFFFFFFu);
}

static inline tn_vf minv(tn_vf a, tn_vf b)
{
    return tn_self(b < a, b, a);
}

static inline tn_vf maxv(tn_vf a, tn_vf b)
{
    return tn_self(b > a, b, a);
}

/* Three neighbouring entries arr[q - 1], arr[q], arr[q + 1] per lane; near: the block's slots
 * and neighbours lie in two vectors from base. */
static inline void fetch3f(const float *arr, tn_vi q, int32_t base, int near, tn_vf v[3])
{
    if (near) {
        tn_vf lo = tn_ldf(arr + base), hi = tn_ldf(arr + base + TN_VL);
        tn_vi r = q - base;
        v[0] = tn_pick2f(lo, hi, r - 1);
        v[1] = tn_pick2f(lo, hi, r);
        v[2] = tn_pick2f(lo, hi, r + 1);
    } else {
        float t[3][TN_VL];
        int l;
        for (l = 0; l < TN_VL; l++) {
            t[0][l] = arr[q[l] - 1];
            t[1][l] = arr[q[l]];
            t[2][l] = arr[q[l] + 1];
        }
        v[0] = tn_ldf(t[0]);
        v[1] = tn_ldf(t[1]);
        v[2] = tn_ldf(t[2]);
    }
}

static inline void fetch3u(const tn_u32 *arr, tn_vi q, int32_t base, int near, tn_vu v[3])
{
    if (near) {
        tn_vu lo = tn_ldu(arr + base), hi = tn_ldu(arr + base + TN_VL);
        tn_vi r = q - base;
        v[0] = tn_pick2u(lo, hi, r - 1);
        v[1] = tn_pick2u(lo, hi, r);
        v[2] = tn_pick2u(lo, hi, r + 1);
    } else {
        tn_u32 t[3][TN_VL];
        int l;
        for (l = 0; l < TN_VL; l++) {
            t[0][l] = arr[q[l] - 1];
            t[1][l] = arr[q[l]];
            t[2][l] = arr[q[l] + 1];
        }
        v[0] = tn_ldu(t[0]);
        v[1] = tn_ldu(t[1]);
        v[2] = tn_ldu(t[2]);
    }
}

void TN_V(tn__cellular_row)(float *out, const tn__crow *c)
{
    const tn_u32 metric = c->metric;
    const int value = c->ret == TN_CORE_CELL_VALUE;
    size_t i = 0;
    for (; i + TN_VL <= c->n; i += TN_VL) {
        tn_vi q = tn_ldi(c->slot + i);
        tn_vf tx = tn_ldf(c->tx + i);
        tn_vf f1 = tn_splatf(3.0e38f), f2 = f1, v;
        tn_vu best = tn_splatu(0);
        int32_t a = q[0], e = q[TN_VL - 1];
        int32_t base = (a < e ? a : e) - 1;
        int near = c->mono && (a < e ? e - a : a - e) + 3 <= 2 * TN_VL;
        int r, d;
        for (r = 0; r < c->nrows; r++) {
            tn_vf ox[3], rest[3];
            tn_vu val[3] = {{0}, {0}, {0}};
            fetch3f(c->ox[r], q, base, near, ox);
            fetch3f(c->rest[r], q, base, near, rest);
            if (value)
                fetch3u(c->val[r], q, base, near, val);
            for (d = 0; d < 3; d++) {
                tn_vf diff = ((float)(d - 1) + ox[d]) - tx, dist;
                if (metric == TN_CORE_DIST_EUCLIDEAN)
                    dist = diff * diff + rest[d];
                else if (metric == TN_CORE_DIST_MANHATTAN)
                    dist = absv(diff) + rest[d];
                else
                    dist = maxv(absv(diff), rest[d]);
                if (value)
                    best = (tn_vu)tn_self(dist < f1, (tn_vf)val[d], (tn_vf)best);
                f2 = minv(f2, maxv(f1, dist));
                f1 = minv(f1, dist);
            }
        }
        if (value) {
            v = __builtin_convertvector((tn_vi)(best >> 8), tn_vf) * 5.9604644775390625e-08f;
            v = v * 2.0f - 1.0f;
        } else {
            if (metric == TN_CORE_DIST_EUCLIDEAN) {
                f1 = sqrtv(f1);
                f2 = sqrtv(f2);
            }
            v = c->ret == TN_CORE_CELL_F1 ? f1 : c->ret == TN_CORE_CELL_F2 ? f2 : f2 - f1;
            v = v * c->scale - 1.0f;
            v = minv(maxv(v, tn_splatf(-1.0f)), tn_splatf(1.0f));
        }
        tn_stf(out + i, v);
    }
    for (; i < c->n; i++) {
        /* the same steps, one sample */
        int32_t q = c->slot[i];
        float tx = c->tx[i], f1 = 3.0e38f, f2 = 3.0e38f;
        tn_u32 best = 0;
        int r, d;
        for (r = 0; r < c->nrows; r++)
            for (d = 0; d < 3; d++) {
                float diff = ((float)(d - 1) + c->ox[r][q + d - 1]) - tx;
                float dist = tn_core_cell_join(metric, tn_core_cell_term(metric, diff),
                                               c->rest[r][q + d - 1]);
                if (dist < f1 && value)
                    best = c->val[r][q + d - 1];
                f2 = tn_core_minf(f2, tn_core_maxf(f1, dist));
                f1 = tn_core_minf(f1, dist);
            }
        out[i] = tn_core_cellular_out(c->cell, c->dims, f1, f2, best);
    }
}
