/* noise_fill_sc.c - simplex and cellular noise over a tile of the batch fill (noise_fill.c).
 *
 * The lattice hashes of a tile are made once: simplex hashes (and decodes) every lattice point
 * of the box its samples' simplices can touch, cellular the three (3D: nine) lattice rows
 * around each pixel row, per column of the row's span, again only when the pixel row moves to
 * another lattice row. The per-sample work is the vector row kernels of lib/kern/noise_sc_k.c,
 * which read those tables; at the scales images use (1/37: dozens of samples a cell) that
 * removes nearly all of the hashing. Tiles whose coordinates are not finite or reach 2^20 (the
 * kernels' float-to-int floor needs |skewed coordinate| < 2^22), or whose box or span is too
 * large (sparse sampling), return 0 and use the point functions. */
#include <math.h>
#include <stdlib.h>

#include "isa.h"
#include "noise_internal.h"

#define COORD_MAX 1048576.0f /* 2^20 */
#define BOX_MAX (1 << 17)    /* simplex lattice points per tile */
#define SPAN_MAX 8192        /* cellular columns per pixel row */
#define PAD 32               /* spare entries: kernels load two vectors of up to 16 lanes */

static int coord_ok(float v)
{
    return v > -COORD_MAX && v < COORD_MAX;
}

static float sample_x(const tn_grid *g, size_t i)
{
    return g->x0 + (float)i * g->dx;
}

static float sample_y(const tn_grid *g, size_t j)
{
    return g->y0 + (float)j * g->dy;
}

/* The samples' x of the tile, checked; their range into *lo, *hi. */
static int xs_of(float *xs, const tn_grid *g, size_t i0, size_t n, float *lo, float *hi)
{
    size_t i;
    *lo = *hi = sample_x(g, i0);
    for (i = 0; i < n; i++) {
        xs[i] = sample_x(g, i0 + i);
        if (!coord_ok(xs[i]))
            return 0;
        *lo = xs[i] < *lo ? xs[i] : *lo;
        *hi = xs[i] > *hi ? xs[i] : *hi;
    }
    return 1;
}

static int32_t ifloor(float v)
{
    return (int32_t)tn_core_floorf(v);
}

/* The skewed cells of the box's corners: the skew is monotone in every coordinate (each step
 * rounds monotonically), so the extreme cells are those of the extreme coordinates; one cell
 * of margin on either side. dims 2 or 3 (z fixed). */
static int simplex_tile(const tn__kern *kv, const tn_grid *g, tn_core_key key, tn_u32 rounds,
                        float *out, size_t i0, size_t n, size_t r0, size_t r1)
{
    const int d3 = g->dims == 3;
    float xs[1024 + PAD], xlo, xhi, ylo = sample_y(g, r0), yhi = sample_y(g, r1 - 1), t;
    int32_t lo[3] = {INT32_MAX, INT32_MAX, INT32_MAX}, hi[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
    int32_t w, h, l, a, b, q;
    tn__sbox box;
    tn_u32 *cellx, *hrow, *m;
    float *gx = NULL, *gy = NULL;
    size_t r, nbox;
    int cx, cy;
    if (n > 1024 || !xs_of(xs, g, i0, n, &xlo, &xhi) || !coord_ok(ylo) || !coord_ok(yhi) ||
        (d3 && !coord_ok(g->z)))
        return 0;
    if (ylo > yhi) {
        t = ylo;
        ylo = yhi;
        yhi = t;
    }
    for (cx = 0; cx < 2; cx++)
        for (cy = 0; cy < 2; cy++) {
            float x = cx ? xhi : xlo, y = cy ? yhi : ylo, s, c[3];
            int k;
            if (d3) {
                s = ((x + y) + g->z) * TN_CORE_SIMPLEX_F3;
                c[2] = g->z + s;
            } else {
                s = (x + y) * TN_CORE_SIMPLEX_F2;
                c[2] = 0.0f;
            }
            c[0] = x + s;
            c[1] = y + s;
            for (k = 0; k < 3; k++) {
                int32_t f = ifloor(c[k]);
                lo[k] = f < lo[k] ? f : lo[k];
                hi[k] = f > hi[k] ? f : hi[k];
            }
        }
    for (a = 0; a < 3; a++) {
        lo[a] -= 1;
        hi[a] += 2;
    }
    if (!d3)
        lo[2] = hi[2] = 0;
    w = hi[0] - lo[0] + 1;
    h = hi[1] - lo[1] + 1;
    l = hi[2] - lo[2] + 1;
    if ((int64_t)w * h * l > BOX_MAX)
        return 0;
    nbox = (size_t)w * h * l;
    cellx = malloc((size_t)(w + PAD) * 2 * sizeof *cellx);
    m = malloc(nbox * sizeof *m);
    if (!d3) {
        gx = malloc(nbox * sizeof *gx);
        gy = malloc(nbox * sizeof *gy);
    }
    if (!cellx || !m || (!d3 && (!gx || !gy))) {
        free(cellx);
        free(m);
        free(gx);
        free(gy);
        return 0;
    }
    hrow = cellx + w + PAD;
    for (q = 0; q < w; q++)
        cellx[q] = (tn_u32)(lo[0] + q);
    for (b = 0; b < l; b++) {
        /* tn_core_hash3 adds the z cell to key word 2 */
        tn_core_key kz = key;
        if (d3)
            kz.k2 += (tn_u32)(lo[2] + b);
        for (a = 0; a < h; a++) {
            tn_u32 *row = m + ((size_t)b * h + a) * w;
            kv->hash_row(hrow, cellx, w, (tn_u32)(lo[1] + a), kz, rounds);
            for (q = 0; q < w; q++)
                row[q] = tn_core_smix(hrow[q]);
        }
    }
    if (!d3)
        for (q = 0; q < (int32_t)nbox; q++) {
            gx[q] = tn_core_sgrad2_x(m[q]);
            gy[q] = tn_core_sgrad2_y(m[q]);
        }
    box.gx = gx;
    box.gy = gy;
    box.m = m;
    box.imin = lo[0];
    box.jmin = lo[1];
    box.lmin = lo[2];
    box.w = w;
    box.h = h;
    box.key = key;
    box.rounds = rounds;
    for (r = r0; r < r1; r++) {
        float *dst = out + r * (size_t)g->width + i0;
        if (d3)
            kv->simplex3_row(dst, xs, n, sample_y(g, r), g->z, &box);
        else
            kv->simplex2_row(dst, xs, n, sample_y(g, r), &box);
    }
    free(cellx);
    free(m);
    free(gx);
    free(gy);
    return 1;
}

/* Per-tile cellular scratch: the columns of the row's span and, per lattice row, the hashes'
 * feature offsets, the distance rests and the value hashes. */
typedef struct cell_scratch {
    int32_t slot[1024];
    float tx[1024];
    tn_u32 xw[SPAN_MAX + PAD], hrow[SPAN_MAX + PAD];
    float ox[9][SPAN_MAX + PAD], oy[9][SPAN_MAX + PAD], oz[9][SPAN_MAX + PAD];
    float rest[9][SPAN_MAX + PAD];
    tn_u32 val[9][SPAN_MAX + PAD];
} cell_scratch;

/* The lattice rows (ny, nz) of candidates at cell (cy, cz): hashes into feature offsets and
 * value hashes, per column. */
static void cell_rows(const tn__kern *kv, cell_scratch *s, int span, int d3, tn_u32 cy,
                      tn_u32 cz, tn_u32 py, tn_u32 pz, tn_core_key key, tn_u32 rounds,
                      tn_core_cellular c)
{
    int r = 0, dy, dz, q;
    for (dz = d3 ? -1 : 0; dz <= (d3 ? 1 : 0); dz++) {
        tn_u32 nz = tn_core_step(cz, dz, pz);
        tn_core_key kz = key, kv2;
        if (d3)
            kz.k2 += nz;
        kv2 = tn_core_cell_value_key(kz);
        for (dy = -1; dy <= 1; dy++, r++) {
            tn_u32 ny = tn_core_step(cy, dy, py);
            kv->hash_row(s->hrow, s->xw, span, ny, kz, rounds);
            for (q = 0; q < span; q++) {
                tn_u32 h = s->hrow[q];
                if (d3) {
                    s->ox[r][q] = tn_core_feature(c.jitter, h >> 21, 4.8828125e-04f);
                    s->oy[r][q] = tn_core_feature(c.jitter, (h >> 10) & 0x7FFu, 4.8828125e-04f);
                    s->oz[r][q] = tn_core_feature(c.jitter, h & 0x3FFu, 9.765625e-04f);
                } else {
                    s->ox[r][q] = tn_core_feature(c.jitter, h >> 16, 1.52587890625e-05f);
                    s->oy[r][q] = tn_core_feature(c.jitter, h & 0xFFFFu, 1.52587890625e-05f);
                }
            }
            if (c.ret == TN_CORE_CELL_VALUE)
                kv->hash_row(s->val[r], s->xw, span, ny, kv2, rounds);
        }
    }
}

static int cellular_tile(const tn__kern *kv, const tn_grid *g, tn_core_key key, tn_u32 rounds,
                         tn_u32 period, tn_core_cellular c, float *out, size_t i0, size_t n,
                         size_t r0, size_t r1)
{
    const int d3 = g->dims == 3;
    const tn_u32 px = period, py = period, pz = period;
    float xs[1024], xlo, xhi, tz = 0.0f;
    int32_t cmin = INT32_MAX, cmax = INT32_MIN;
    tn_u32 cz = 0, cy_have = 0;
    int span, k, up = 1, down = 1, have = 0, nrows = d3 ? 9 : 3, r;
    size_t i, j;
    cell_scratch *s;
    tn__crow row;
    if (n > 1024 || !xs_of(xs, g, i0, n, &xlo, &xhi) || !coord_ok(sample_y(g, r0)) ||
        !coord_ok(sample_y(g, r1 - 1)) || (d3 && !coord_ok(g->z)))
        return 0;
    for (i = 0; i < n; i++) {
        int32_t f = ifloor(xs[i]);
        cmin = f < cmin ? f : cmin;
        cmax = f > cmax ? f : cmax;
    }
    if ((int64_t)cmax - cmin + 3 > SPAN_MAX)
        return 0;
    span = cmax - cmin + 3;
    s = malloc(sizeof *s);
    if (!s)
        return 0;
    for (i = 0; i < n; i++) {
        float fx = tn_core_floorf(xs[i]);
        s->tx[i] = tn_core_frac(xs[i], fx);
        s->slot[i] = ifloor(xs[i]) - cmin + 1;
        if (i > 0) {
            up &= s->slot[i] >= s->slot[i - 1];
            down &= s->slot[i] <= s->slot[i - 1];
        }
    }
    /* Column k is the cell cmin - 1 + k, reduced modulo the period as the point code's
     * neighbours are (no overflow: cells are below 2^20). */
    for (k = 0; k < span; k++)
        s->xw[k] = tn_core_wrap((tn_u32)(cmin - 1 + k), px);
    if (d3) {
        float fz = tn_core_floorf(g->z);
        tz = tn_core_frac(g->z, fz);
        cz = tn_core_wrap(tn_core_cell(fz), pz);
    }
    row.n = n;
    row.slot = s->slot;
    row.tx = s->tx;
    row.mono = up || down;
    row.nrows = nrows;
    row.metric = c.metric;
    row.ret = c.ret;
    row.dims = d3 ? 3u : 2u;
    row.scale = tn_core_cellular_scale(row.dims, c.metric, c.ret);
    row.cell = c;
    for (r = 0; r < nrows; r++) {
        row.ox[r] = s->ox[r];
        row.rest[r] = s->rest[r];
        row.val[r] = s->val[r];
    }
    for (j = r0; j < r1; j++) {
        float y = sample_y(g, j), fy = tn_core_floorf(y), ty = tn_core_frac(y, fy);
        tn_u32 cy = tn_core_wrap(tn_core_cell(fy), py);
        if (!have || cy != cy_have) {
            cell_rows(kv, s, span, d3, cy, cz, py, pz, key, rounds, c);
            cy_have = cy;
            have = 1;
        }
        for (r = 0; r < nrows; r++) {
            float ey = (float)(r % 3 - 1), ez = (float)(r / 3 - 1);
            for (k = 0; k < span; k++) {
                float rest = tn_core_cell_term(c.metric, (ey + s->oy[r][k]) - ty);
                if (d3)
                    rest = tn_core_cell_join(c.metric, rest,
                                             tn_core_cell_term(c.metric, (ez + s->oz[r][k]) - tz));
                s->rest[r][k] = rest;
            }
        }
        kv->cellular_row(out + j * (size_t)g->width + i0, &row);
    }
    free(s);
    return 1;
}

int tn__sc_tile(const tn__kern *kv, tn_noise_kind kind, const tn_grid *g, tn_core_key key,
                tn_u32 rounds, tn_u32 period, tn_core_cellular c, float *out, size_t i0,
                size_t n, size_t r0, size_t r1)
{
    if (!kv || n == 0 || r1 <= r0)
        return 0;
    if (kind == TN_NOISE_SIMPLEX)
        return simplex_tile(kv, g, key, rounds, out, i0, n, r0, r1);
    return cellular_tile(kv, g, key, rounds, period, c, out, i0, n, r0, r1);
}
