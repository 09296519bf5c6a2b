/* noise_fill_value.c - the batch fill's octave kernel of value noise (noise_fill.h), 2D and 3D
 * (4D goes sample by sample): lattice rows hashed and decoded once per lattice row, lerped
 * along x once per lattice row and column, then one (2D) or three (3D) lerps per sample. */
#include "noise_fill.h"

typedef struct value_scratch {
    tn__cols cols;
    tn_u32 h[TN__SPAN_CAP];
    float v[4][TN__SPAN_CAP];   /* values of the cached lattice rows: y0, y1 (z0); y0, y1 (z1) */
    float a[4][TN__TILE_W];     /* the same lerped along x per sample */
} value_scratch;

typedef char value_scratch_fits[sizeof(value_scratch) <= TN__TILE_SCRATCH ? 1 : -1];

int tn__octave_value(const tn__tile *t, tn_core_base b, float freq, float amp, int mode)
{
    value_scratch *s = t->scratch;
    const tn__kern *kv = t->kv;
    tn__row row;
    int span, have = 0, d3 = t->dims == 3u, nz = d3 ? 2 : 1, iz, lo = 0, hi = 1;
    tn_u32 cy0 = 0, cy1 = 0;
    tn_core_key kz[2];
    float fz = 0.0f;
    size_t r;
    if (t->dims > 3u)
        return 0;
    span = tn__lattice_cols(&s->cols, &row, t, freq, b.offset[0], b.period[0]);
    if (span == 0)
        return 0;
    kz[0] = kz[1] = b.key;
    if (d3) {
        tn_core_axis az = tn_core_axis_of(t->g->z * freq, b.offset[2], b.period[2]);
        fz = tn_core_fade(az.t);
        kz[0].k2 += az.c0;
        kz[1].k2 += az.c1;
    }
    for (r = t->r0; r < t->r1; r++) {
        tn_core_axis ay = tn__lattice_row(t, r, freq, b.offset[1], b.period[1]);
        float *dst = t->out + (r - t->r0) * t->stride;
        const float *a[4];
        if (!have || ay.c0 != cy0 || ay.c1 != cy1) {
            int reuse = have && ay.c0 == cy1;
            if (reuse) {
                int tmp = lo;
                lo = hi;
                hi = tmp;
            }
            for (iz = 0; iz < nz; iz++) {
                if (!reuse) {
                    kv->hash_row(s->h, s->cols.cellx, span, ay.c0, kz[iz], b.rounds);
                    kv->value_decode(s->v[lo + 2 * iz], s->h, span);
                }
                kv->hash_row(s->h, s->cols.cellx, span, ay.c1, kz[iz], b.rounds);
                kv->value_decode(s->v[hi + 2 * iz], s->h, span);
                kv->value_cols(&row, s->v[lo + 2 * iz], s->a[2 * iz]);
                kv->value_cols(&row, s->v[hi + 2 * iz], s->a[2 * iz + 1]);
            }
            cy0 = ay.c0;
            cy1 = ay.c1;
            have = 1;
        }
        a[0] = s->a[0];
        a[1] = s->a[1];
        a[2] = d3 ? s->a[2] : NULL;
        a[3] = d3 ? s->a[3] : NULL;
        kv->value_rowc(row.n, dst, a, tn_core_fade(ay.t), fz, amp, mode);
    }
    return 1;
}
