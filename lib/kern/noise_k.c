/* noise_k.c - the noise fill's row kernels: lattice-row hashes, gradient and value decoding,
 * and the per-sample sums of 2D and 3D gradient noise and lerps of value noise, TN_VL samples
 * at a time (lib/noise_fill_gradient.c and noise_fill_value.c drive them).
 *
 * Each lane does what teanoise_core.h does for one sample, operation for operation, so the rows are
 * bit-identical to the point functions; a row's last n % TN_VL samples call teanoise_core.h itself.
 * A block's lattice data comes from the row arrays by slot: when the block's slots (and their
 * right neighbours) lie within 2 * TN_VL consecutive entries, two loads and a two-source
 * shuffle fetch them; otherwise lane by lane. */
#include "simd.h"

typedef struct picks {
    tn_vi q, r0, r1;
    int32_t base;
    int near;
} picks;

static inline picks plan(const tn__row *r, size_t i)
{
    picks p;
    int32_t a, b;
    p.q = tn_ldi(r->slot + i);
    a = p.q[0];
    b = p.q[TN_VL - 1];
    p.base = a < b ? a : b;
    p.near = r->mono && (a < b ? b - a : a - b) + 1 < 2 * TN_VL;
    p.r0 = p.q - p.base;
    p.r1 = p.r0 + 1;
    return p;
}

static inline void fetchf(const float *arr, const picks *p, tn_vf *v0, tn_vf *v1)
{
    if (p->near) {
        tn_vf lo = tn_ldf(arr + p->base), hi = tn_ldf(arr + p->base + TN_VL);
        *v0 = tn_pick2f(lo, hi, p->r0);
        *v1 = tn_pick2f(lo, hi, p->r1);
    } else {
        int l;
        for (l = 0; l < TN_VL; l++) {
            (*v0)[l] = arr[p->q[l]];
            (*v1)[l] = arr[p->q[l] + 1];
        }
    }
}

static inline void fetchu(const tn_u32 *arr, const picks *p, tn_vu *v0, tn_vu *v1)
{
    if (p->near) {
        tn_vu lo = tn_ldu(arr + p->base), hi = tn_ldu(arr + p->base + TN_VL);
        *v0 = tn_pick2u(lo, hi, p->r0);
        *v1 = tn_pick2u(lo, hi, p->r1);
    } else {
        int l;
        for (l = 0; l < TN_VL; l++) {
            (*v0)[l] = arr[p->q[l]];
            (*v1)[l] = arr[p->q[l] + 1];
        }
    }
}

static inline tn_vf lerpv(tn_vf a, tn_vf b, tn_vf t)
{
    return a + t * (b - a);
}

static inline void putv(float *o, tn_vf v, float amp, int mode)
{
    if (mode == TN__PUT_FIRST)
        v = 0.0f + amp * v;
    else if (mode == TN__PUT_ADD)
        v = tn_ldf(o) + amp * v;
    tn_stf(o, v);
}

static inline void put1(float *o, float v, float amp, int mode)
{
    if (mode == TN__PUT_STORE)
        *o = v;
    else if (mode == TN__PUT_FIRST)
        *o = 0.0f + amp * v;
    else
        *o += amp * v;
}

/* tn_core_lmix on every lane. */
static inline tn_vu lmixv(tn_vu h)
{
    h ^= h >> 16;
    h *= 0x7FEB352Du;
    return h ^ (h >> 15);
}

void TN_V(tn__hash_row)(tn_u32 *out, const tn_u32 *cellx, int n, tn_u32 y, tn_core_key k,
                        tn_u32 rounds)
{
    const tn_vu k0 = tn_splatu(k.k0), k1 = tn_splatu(k.k1), k2 = tn_splatu(k.k2),
                k3 = tn_splatu(k.k3);
    /* Round 1's first half reads only y, the same in every lane. */
    const tn_u32 first = ((y << 4) + k.k0) ^ (y + TN_CORE_DELTA) ^ ((y >> 5) + k.k1);
    int q = 0;
    for (; q + 2 * TN_VL <= n; q += 2 * TN_VL) {
        tn_vu a0 = tn_ldu(cellx + q) + first, a1 = tn_ldu(cellx + q + TN_VL) + first;
        tn_vu b0 = tn_splatu(y), b1 = b0;
        tn_u32 sum = TN_CORE_DELTA, r;
        TN_VHALF(b0, a0, k2, k3, sum);
        TN_VHALF(b1, a1, k2, k3, sum);
        for (r = 1; r < rounds; r++) {
            sum += TN_CORE_DELTA;
            TN_VHALF(a0, b0, k0, k1, sum);
            TN_VHALF(a1, b1, k0, k1, sum);
            TN_VHALF(b0, a0, k2, k3, sum);
            TN_VHALF(b1, a1, k2, k3, sum);
        }
        tn_stu(out + q, lmixv(b0));
        tn_stu(out + q + TN_VL, lmixv(b1));
    }
    for (; q < n; q++)
        out[q] = tn_core_lmix(tn_core_tea(cellx[q], y, k, rounds).y);
}

/* The 2D gradients of tn_core_igrad2_x/y: the pair by bit 28, the swap by bit 29, the signs
 * by bits 31 and 30 (xor into the sign bit, which is what negation does). */
void TN_V(tn__grad2_decode)(float *gx, float *gy, const tn_u32 *h, int n)
{
    int q = 0;
    for (; q + TN_VL <= n; q += TN_VL) {
        tn_vu hv = tn_ldu(h + q);
        tn_vi pair = (tn_vi)((hv << 3) >> 31) * -1, sw = (tn_vi)((hv << 2) >> 31) * -1;
        tn_vf a = tn_self(pair, tn_splatf(0.831469595f), tn_splatf(0.980785251f));
        tn_vf b = tn_self(pair, tn_splatf(0.555570245f), tn_splatf(0.195090324f));
        tn_vf x = tn_self(sw, b, a), y = tn_self(sw, a, b);
        tn_stf(gx + q, (tn_vf)((tn_vu)x ^ (hv & 0x80000000u)));
        tn_stf(gy + q, (tn_vf)((tn_vu)y ^ ((hv << 1) & 0x80000000u)));
    }
    for (; q < n; q++) {
        gx[q] = tn_core_igrad2_x(h[q]);
        gy[q] = tn_core_igrad2_y(h[q]);
    }
}

void TN_V(tn__value_decode)(float *v, const tn_u32 *h, int n)
{
    int q = 0;
    for (; q + TN_VL <= n; q += TN_VL) {
        tn_vi w = (tn_vi)(tn_ldu(h + q) >> 8);
        tn_vf f = __builtin_convertvector(w, tn_vf);
        tn_stf(v + q, f * 5.9604644775390625e-08f * 2.0f - 1.0f);
    }
    for (; q < n; q++)
        v[q] = tn_core_hash_value(h[q]);
}

/* tn_core_falloff on every lane; q > 0 ? q : 0 as a mask (q is never NaN: offsets are). */
static inline tn_vf falloffv(tn_vf d2)
{
    tn_vf q = 1.0f - d2;
    q = (tn_vf)((tn_vi)q & (tn_vi)(q > 0.0f));
    q = q * q;
    return q * q;
}

void TN_V(tn__grad2_cols)(const tn__row *r, const float *const g[4], float *const c[8])
{
    size_t i = 0;
    for (; i + TN_VL <= r->n; i += TN_VL) {
        picks p = plan(r, i);
        tn_vf tx = tn_ldf(r->tx + i), sx = tx - 1.0f;
        tn_vf gx00, gx10, gy00, gy10, gx01, gx11, gy01, gy11;
        fetchf(g[0], &p, &gx00, &gx10);
        fetchf(g[1], &p, &gy00, &gy10);
        fetchf(g[2], &p, &gx01, &gx11);
        fetchf(g[3], &p, &gy01, &gy11);
        tn_stf(c[0] + i, gx00 * tx);
        tn_stf(c[1] + i, gx10 * sx);
        tn_stf(c[2] + i, gx01 * tx);
        tn_stf(c[3] + i, gx11 * sx);
        tn_stf(c[4] + i, gy00);
        tn_stf(c[5] + i, gy10);
        tn_stf(c[6] + i, gy01);
        tn_stf(c[7] + i, gy11);
    }
    for (; i < r->n; i++) {
        int32_t q = r->slot[i];
        float tx = r->tx[i], sx = tx - 1.0f;
        c[0][i] = g[0][q] * tx;
        c[1][i] = g[0][q + 1] * sx;
        c[2][i] = g[2][q] * tx;
        c[3][i] = g[2][q + 1] * sx;
        c[4][i] = g[1][q];
        c[5][i] = g[1][q + 1];
        c[6][i] = g[3][q];
        c[7][i] = g[3][q + 1];
    }
}

/* One corner: falloff(dx dx + dy dy) * (gx dx + gy dy), with gx dx (cx) and dx dx (x2) given. */
static inline tn_vf term2v(tn_vf cx, tn_vf gy, tn_vf x2, tn_vf dy, tn_vf y2)
{
    return falloffv(x2 + y2) * (cx + gy * dy);
}

static inline float term2(float cx, float gy, float x2, float dy, float y2)
{
    return tn_core_falloff(x2 + y2) * (cx + gy * dy);
}

void TN_V(tn__grad2_rowc)(const tn__row *r, float *out, const float *const c[8], float ty,
                          float amp, int mode)
{
    const float sy = ty - 1.0f, y2 = ty * ty, s2 = sy * sy;
    const tn_vf vty = tn_splatf(ty), vsy = tn_splatf(sy), vy2 = tn_splatf(y2), vs2 = tn_splatf(s2);
    size_t i = 0;
    for (; i + TN_VL <= r->n; i += TN_VL) {
        tn_vf x2 = tn_ldf(r->tx2 + i), sx2 = tn_ldf(r->sx2 + i);
        tn_vf a = term2v(tn_ldf(c[0] + i), tn_ldf(c[4] + i), x2, vty, vy2) +
                  term2v(tn_ldf(c[1] + i), tn_ldf(c[5] + i), sx2, vty, vy2);
        tn_vf b = term2v(tn_ldf(c[2] + i), tn_ldf(c[6] + i), x2, vsy, vs2) +
                  term2v(tn_ldf(c[3] + i), tn_ldf(c[7] + i), sx2, vsy, vs2);
        putv(out + i, (a + b) * TN_CORE_IGRAD2_SCALE, amp, mode);
    }
    for (; i < r->n; i++) {
        float a = term2(c[0][i], c[4][i], r->tx2[i], ty, y2) +
                  term2(c[1][i], c[5][i], r->sx2[i], ty, y2);
        float b = term2(c[2][i], c[6][i], r->tx2[i], sy, s2) +
                  term2(c[3][i], c[7][i], r->sx2[i], sy, s2);
        put1(out + i, (a + b) * TN_CORE_IGRAD2_SCALE, amp, mode);
    }
}

void TN_V(tn__grad2_row)(const tn__row *r, float *out, const float *const g[4], float ty,
                         float amp, int mode)
{
    const float sy = ty - 1.0f, y2 = ty * ty, s2 = sy * sy;
    const tn_vf vty = tn_splatf(ty), vsy = tn_splatf(sy), vy2 = tn_splatf(y2), vs2 = tn_splatf(s2);
    size_t i = 0;
    for (; i + TN_VL <= r->n; i += TN_VL) {
        picks p = plan(r, i);
        tn_vf tx = tn_ldf(r->tx + i), sx = tx - 1.0f;
        tn_vf x2 = tn_ldf(r->tx2 + i), sx2 = tn_ldf(r->sx2 + i);
        tn_vf gx00, gx10, gy00, gy10, gx01, gx11, gy01, gy11, a, b;
        fetchf(g[0], &p, &gx00, &gx10);
        fetchf(g[1], &p, &gy00, &gy10);
        fetchf(g[2], &p, &gx01, &gx11);
        fetchf(g[3], &p, &gy01, &gy11);
        a = term2v(gx00 * tx, gy00, x2, vty, vy2) + term2v(gx10 * sx, gy10, sx2, vty, vy2);
        b = term2v(gx01 * tx, gy01, x2, vsy, vs2) + term2v(gx11 * sx, gy11, sx2, vsy, vs2);
        putv(out + i, (a + b) * TN_CORE_IGRAD2_SCALE, amp, mode);
    }
    for (; i < r->n; i++) {
        int32_t q = r->slot[i];
        float tx = r->tx[i], sx = tx - 1.0f;
        float a = term2(g[0][q] * tx, g[1][q], r->tx2[i], ty, y2) +
                  term2(g[0][q + 1] * sx, g[1][q + 1], r->sx2[i], ty, y2);
        float b = term2(g[2][q] * tx, g[3][q], r->tx2[i], sy, s2) +
                  term2(g[2][q + 1] * sx, g[3][q + 1], r->sx2[i], sy, s2);
        put1(out + i, (a + b) * TN_CORE_IGRAD2_SCALE, amp, mode);
    }
}

/* tn_core_dot3e on every lane: the edge's axis pair from ((h & 0x0FFFFFFF) * 3) >> 28, the
 * signs from bits 31 and 30 (xor into the sign bit). */
static inline tn_vf dot3v(tn_vu h, tn_vf dx, tn_vf dy, tn_vf dz)
{
    tn_vi p = (tn_vi)(((h & 0x0FFFFFFFu) * 3u) >> 28);
    tn_vf u = tn_self(p == 1, dy, dx), v = tn_self(p == 0, dy, dz);
    return (tn_vf)((tn_vu)u ^ (h & 0x80000000u)) + (tn_vf)((tn_vu)v ^ ((h << 1) & 0x80000000u));
}

/* tn_core_win on every lane. */
static inline tn_vf winv(tn_vf d2)
{
    tn_vf o = 1.0f - d2;
    return ((o * o) * o) * ((3.5f * d2 - 2.0f) * d2 + 1.0f);
}

void TN_V(tn__grad3_row)(const tn__row *r, float *out, const tn_u32 *const h[4], float ty,
                         float tz, float amp, int mode)
{
    const tn_core_wins wy = tn_core_wins_of(ty), wz = tn_core_wins_of(tz);
    const tn_vf vty = tn_splatf(ty), vsy = tn_splatf(ty - 1.0f), vtz = tn_splatf(tz),
                vsz = tn_splatf(tz - 1.0f), y0 = tn_splatf(wy.w0), y1 = tn_splatf(wy.w1),
                z0 = tn_splatf(wz.w0), z1 = tn_splatf(wz.w1);
    size_t i = 0;
    for (; i + TN_VL <= r->n; i += TN_VL) {
        picks p = plan(r, i);
        tn_vf tx = tn_ldf(r->tx + i), sx = tx - 1.0f;
        tn_vf x0 = winv(tn_ldf(r->tx2 + i)), x1 = winv(tn_ldf(r->sx2 + i));
        tn_vu h000, h100, h010, h110, h001, h101, h011, h111;
        tn_vf a, b, c, d;
        fetchu(h[0], &p, &h000, &h100);
        fetchu(h[1], &p, &h010, &h110);
        fetchu(h[2], &p, &h001, &h101);
        fetchu(h[3], &p, &h011, &h111);
        a = x0 * dot3v(h000, tx, vty, vtz) + x1 * dot3v(h100, sx, vty, vtz);
        b = x0 * dot3v(h010, tx, vsy, vtz) + x1 * dot3v(h110, sx, vsy, vtz);
        c = x0 * dot3v(h001, tx, vty, vsz) + x1 * dot3v(h101, sx, vty, vsz);
        d = x0 * dot3v(h011, tx, vsy, vsz) + x1 * dot3v(h111, sx, vsy, vsz);
        putv(out + i, (z0 * (y0 * a + y1 * b) + z1 * (y0 * c + y1 * d)) * TN_CORE_GRAD3_SCALE,
             amp, mode);
    }
    for (; i < r->n; i++) {
        int32_t q = r->slot[i];
        tn_u32 hh[8];
        hh[0] = h[0][q];
        hh[1] = h[0][q + 1];
        hh[2] = h[1][q];
        hh[3] = h[1][q + 1];
        hh[4] = h[2][q];
        hh[5] = h[2][q + 1];
        hh[6] = h[3][q];
        hh[7] = h[3][q + 1];
        put1(out + i,
             tn_core_gradient3_wsum(hh, r->tx[i], ty, tz, tn_core_wins_of(r->tx[i]), wy, wz, 0u,
                                    0.0f) *
                 TN_CORE_GRAD3_SCALE,
             amp, mode);
    }
}

/* a[i] = lerp(v[q], v[q + 1], u[i]): one value row lerped along x at every sample. */
void TN_V(tn__value_cols)(const tn__row *r, const float *v, float *a)
{
    size_t i = 0;
    for (; i + TN_VL <= r->n; i += TN_VL) {
        picks p = plan(r, i);
        tn_vf v0, v1;
        fetchf(v, &p, &v0, &v1);
        tn_stf(a + i, lerpv(v0, v1, tn_ldf(r->u + i)));
    }
    for (; i < r->n; i++)
        a[i] = tn_core_lerp(v[r->slot[i]], v[r->slot[i] + 1], r->u[i]);
}

/* 2D: lerp(a, b, fy); 3D: lerp(lerp(a, b, fy), lerp(c, d, fy), fz) (c, d NULL in 2D). */
void TN_V(tn__value_rowc)(size_t n, float *out, const float *const a[4], float fy, float fz,
                          float amp, int mode)
{
    const tn_vf vy = tn_splatf(fy), vz = tn_splatf(fz);
    size_t i = 0;
    if (!a[2]) {
        for (; i + TN_VL <= n; i += TN_VL)
            putv(out + i, lerpv(tn_ldf(a[0] + i), tn_ldf(a[1] + i), vy), amp, mode);
        for (; i < n; i++)
            put1(out + i, tn_core_lerp(a[0][i], a[1][i], fy), amp, mode);
        return;
    }
    for (; i + TN_VL <= n; i += TN_VL)
        putv(out + i,
             lerpv(lerpv(tn_ldf(a[0] + i), tn_ldf(a[1] + i), vy),
                   lerpv(tn_ldf(a[2] + i), tn_ldf(a[3] + i), vy), vz),
             amp, mode);
    for (; i < n; i++)
        put1(out + i,
             tn_core_lerp(tn_core_lerp(a[0][i], a[1][i], fy), tn_core_lerp(a[2][i], a[3][i], fy),
                          fz),
             amp, mode);
}
