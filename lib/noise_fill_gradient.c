/* noise_fill_gradient.c - the batch fill's octave kernel of gradient noise (noise_fill.h), 2D
 * and 3D (4D goes sample by sample).
 *
 * Within a tile each lattice point is hashed once per octave: the columns' offsets and squares
 * are made once per tile, the corner hashes once per lattice row (moving down one lattice row
 * keeps the old lower row as the new upper one), and the per-sample sums are the row kernels of
 * lib/kern/noise_k.c. In 2D, when several pixel rows share a lattice row, the per-column parts
 * of the corner terms are made once per lattice row too. */
#include <math.h>

#include "noise_fill.h"

typedef struct grad_scratch {
    tn__cols cols;
    tn_u32 h[4][TN__SPAN_CAP];                     /* corner hashes of the cached lattice rows */
    float gx[2][TN__SPAN_CAP], gy[2][TN__SPAN_CAP]; /* 2D: the hashes as gradients */
    float c[8][TN__TILE_W];                         /* 2D: per-column corner terms */
} grad_scratch;

typedef char grad_scratch_fits[sizeof(grad_scratch) <= TN__TILE_SCRATCH ? 1 : -1];

int tn__octave_gradient(const tn__tile *t, tn_core_base b, float freq, float amp, int mode)
{
    grad_scratch *s = t->scratch;
    const tn__kern *kv = t->kv;
    const tn_grid *g = t->g;
    tn__row row;
    int span, have = 0, d3 = t->dims == 3u;
    int lo = 0, hi = 1; /* which hash rows hold y0 and y1 (at z1: lo + 2, hi + 2) */
    /* Per-column terms pay off when several pixel rows share a lattice row. */
    int direct = !(fabsf(g->dy * freq) < 0.5f);
    tn_u32 cy0 = 0, cy1 = 0;
    tn_u32 z0 = 0, z1 = 0; /* tn_core_ghash's z terms, xored into the row's y */
    tn_core_key k = b.key;
    float tz = 0.0f;
    float *const c[8] = {s->c[0], s->c[1], s->c[2], s->c[3], s->c[4], s->c[5], s->c[6], s->c[7]};
    size_t r;
    if (t->dims > 3u)
        return 0;
    span = tn__lattice_cols(&s->cols, &row, t, freq, b.offset[0], b.period[0]);
    if (span == 0)
        return 0;
    if (d3) {
        tn_core_axis az = tn_core_axis_of(g->z * freq, b.offset[2], b.period[2]);
        tz = az.t;
        z0 = az.c0 * 0x9E3779B9u;
        z1 = az.c1 * 0x9E3779B9u;
    }
    for (r = t->r0; r < t->r1; r++) {
        tn_core_axis ay = tn__lattice_row(t, r, freq, b.offset[1], b.period[1]);
        float *dst = t->out + (r - t->r0) * t->stride;
        const float *gr[4];
        if (!have || ay.c0 != cy0 || ay.c1 != cy1) {
            if (have && ay.c0 == cy1) {
                int tmp = lo;
                lo = hi;
                hi = tmp;
            } else {
                kv->hash_row(s->h[lo], s->cols.cellx, span, ay.c0 ^ z0, k, b.rounds);
                if (d3)
                    kv->hash_row(s->h[lo + 2], s->cols.cellx, span, ay.c0 ^ z1, k, b.rounds);
                else
                    kv->grad2_decode(s->gx[lo], s->gy[lo], s->h[lo], span);
            }
            kv->hash_row(s->h[hi], s->cols.cellx, span, ay.c1 ^ z0, k, b.rounds);
            if (d3)
                kv->hash_row(s->h[hi + 2], s->cols.cellx, span, ay.c1 ^ z1, k, b.rounds);
            else
                kv->grad2_decode(s->gx[hi], s->gy[hi], s->h[hi], span);
            gr[0] = s->gx[lo];
            gr[1] = s->gy[lo];
            gr[2] = s->gx[hi];
            gr[3] = s->gy[hi];
            if (!d3 && !direct)
                kv->grad2_cols(&row, gr, c);
            cy0 = ay.c0;
            cy1 = ay.c1;
            have = 1;
        }
        if (d3) {
            const tn_u32 *const h[4] = {s->h[lo], s->h[hi], s->h[lo + 2], s->h[hi + 2]};
            kv->grad3_row(&row, dst, h, ay.t, tz, amp, mode);
        } else if (direct) {
            gr[0] = s->gx[lo];
            gr[1] = s->gy[lo];
            gr[2] = s->gx[hi];
            gr[3] = s->gy[hi];
            kv->grad2_row(&row, dst, gr, ay.t, amp, mode);
        } else {
            kv->grad2_rowc(&row, dst, (const float *const *)c, ay.t, amp, mode);
        }
    }
    return 1;
}
