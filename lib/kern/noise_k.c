/* noise_k.c - the noise fill's row kernels: lattice-row hashes, gradient decoding and the
 * per-sample interpolation of 2D and 3D gradient noise, TN_VL samples at a time.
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
        tn_stu(out + q, b0);
        tn_stu(out + q + TN_VL, b1);
    }
    for (; q < n; q++)
        out[q] = tn_core_hash2(cellx[q], y, k, rounds);
}

void TN_V(tn__decode_row2)(float *gx, float *gy, const tn_u32 *h, int n)
{
    int q = 0;
    for (; q + TN_VL <= n; q += TN_VL) {
        tn_vi g = (tn_vi)(tn_ldu(h + q) >> 29);
        tn_vf one = tn_splatf(1.0f), mone = tn_splatf(-1.0f), zero = tn_splatf(0.0f);
        tn_vf sx = tn_self((g & 1) != 0, mone, one), sy2 = tn_self((g & 2) != 0, mone, one);
        /* x: 0 for g >= 6, else by bit 0; y: 0 for g 4, 5; by bit 0 for g >= 6; else bit 1 */
        tn_stf(gx + q, tn_self(g >= 6, zero, sx));
        tn_stf(gy + q, tn_self((g == 4) | (g == 5), zero, tn_self(g >= 6, sx, sy2)));
    }
    for (; q < n; q++) {
        gx[q] = tn_core_grad2_x(h[q]);
        gy[q] = tn_core_grad2_y(h[q]);
    }
}

void TN_V(tn__coeffs2)(const tn__row *r, const float *const g[4], float *const c[8])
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

void TN_V(tn__mix2c)(const tn__row *r, float *out, const float *const c[8], float ty, float v,
                     float amp, int mode)
{
    const float sy = ty - 1.0f;
    size_t i = 0;
    for (; i + TN_VL <= r->n; i += TN_VL) {
        tn_vf n00 = tn_ldf(c[0] + i) + tn_ldf(c[4] + i) * ty;
        tn_vf n10 = tn_ldf(c[1] + i) + tn_ldf(c[5] + i) * ty;
        tn_vf n01 = tn_ldf(c[2] + i) + tn_ldf(c[6] + i) * sy;
        tn_vf n11 = tn_ldf(c[3] + i) + tn_ldf(c[7] + i) * sy;
        tn_vf u = tn_ldf(r->u + i);
        putv(out + i, lerpv(lerpv(n00, n10, u), lerpv(n01, n11, u), tn_splatf(v)), amp, mode);
    }
    for (; i < r->n; i++) {
        float n00 = c[0][i] + c[4][i] * ty, n10 = c[1][i] + c[5][i] * ty;
        float n01 = c[2][i] + c[6][i] * sy, n11 = c[3][i] + c[7][i] * sy;
        float u = r->u[i];
        put1(out + i, tn_core_lerp(tn_core_lerp(n00, n10, u), tn_core_lerp(n01, n11, u), v), amp,
             mode);
    }
}

void TN_V(tn__mix2)(const tn__row *r, float *out, const float *const g[4], float ty, float v,
                    float amp, int mode)
{
    const float sy = ty - 1.0f;
    size_t i = 0;
    for (; i + TN_VL <= r->n; i += TN_VL) {
        picks p = plan(r, i);
        tn_vf tx = tn_ldf(r->tx + i), sx = tx - 1.0f, u = tn_ldf(r->u + i);
        tn_vf gx00, gx10, gy00, gy10, gx01, gx11, gy01, gy11, n00, n10, n01, n11;
        fetchf(g[0], &p, &gx00, &gx10);
        fetchf(g[1], &p, &gy00, &gy10);
        fetchf(g[2], &p, &gx01, &gx11);
        fetchf(g[3], &p, &gy01, &gy11);
        n00 = gx00 * tx + gy00 * ty;
        n10 = gx10 * sx + gy10 * ty;
        n01 = gx01 * tx + gy01 * sy;
        n11 = gx11 * sx + gy11 * sy;
        putv(out + i, lerpv(lerpv(n00, n10, u), lerpv(n01, n11, u), tn_splatf(v)), amp, mode);
    }
    for (; i < r->n; i++) {
        int32_t q = r->slot[i];
        float tx = r->tx[i], sx = tx - 1.0f, u = r->u[i];
        float n00 = g[0][q] * tx + g[1][q] * ty;
        float n10 = g[0][q + 1] * sx + g[1][q + 1] * ty;
        float n01 = g[2][q] * tx + g[3][q] * sy;
        float n11 = g[2][q + 1] * sx + g[3][q + 1] * sy;
        put1(out + i, tn_core_lerp(tn_core_lerp(n00, n10, u), tn_core_lerp(n01, n11, u), v), amp,
             mode);
    }
}

/* tn_core_dot3 on every lane: the same selections and sign flips, then one add. */
static inline tn_vf dot3v(tn_vu h, tn_vf dx, tn_vf dy, tn_vf dz)
{
    tn_vi g = (tn_vi)(h >> 28);
    tn_vf u = tn_self(g < 8, dx, dy);
    tn_vf v = tn_self(g < 4, dy, tn_self((g == 12) | (g == 14), dx, dz));
    u = (tn_vf)((tn_vu)u ^ ((h << 3) & 0x80000000u));
    v = (tn_vf)((tn_vu)v ^ ((h << 2) & 0x80000000u));
    return u + v;
}

void TN_V(tn__mix3)(const tn__row *r, float *out, const tn_u32 *const h[4], float ty, float tz,
                    float v, float w, float amp, int mode)
{
    const tn_vf vty = tn_splatf(ty), vsy = tn_splatf(ty - 1.0f);
    const tn_vf vtz = tn_splatf(tz), vsz = tn_splatf(tz - 1.0f);
    const tn_vf vv = tn_splatf(v), vw = tn_splatf(w);
    size_t i = 0;
    for (; i + TN_VL <= r->n; i += TN_VL) {
        picks p = plan(r, i);
        tn_vf tx = tn_ldf(r->tx + i), sx = tx - 1.0f, u = tn_ldf(r->u + i);
        tn_vu h000, h100, h010, h110, h001, h101, h011, h111;
        tn_vf a, b, c, d;
        fetchu(h[0], &p, &h000, &h100);
        fetchu(h[1], &p, &h010, &h110);
        fetchu(h[2], &p, &h001, &h101);
        fetchu(h[3], &p, &h011, &h111);
        a = lerpv(dot3v(h000, tx, vty, vtz), dot3v(h100, sx, vty, vtz), u);
        b = lerpv(dot3v(h010, tx, vsy, vtz), dot3v(h110, sx, vsy, vtz), u);
        c = lerpv(dot3v(h001, tx, vty, vsz), dot3v(h101, sx, vty, vsz), u);
        d = lerpv(dot3v(h011, tx, vsy, vsz), dot3v(h111, sx, vsy, vsz), u);
        putv(out + i, lerpv(lerpv(a, b, vv), lerpv(c, d, vv), vw) * TN_CORE_SCALE3, amp, mode);
    }
    for (; i < r->n; i++) {
        int32_t q = r->slot[i];
        put1(out + i,
             tn_core_gradient3_mix(h[0][q], h[0][q + 1], h[1][q], h[1][q + 1], h[2][q],
                                   h[2][q + 1], h[3][q], h[3][q + 1], r->tx[i], ty, tz, r->u[i],
                                   v, w),
             amp, mode);
    }
}
