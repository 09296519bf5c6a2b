/* noise_fill_sc.c - the batch fill's octave kernels of simplex (2D, 3D) and cellular noise
 * (2D, 3D) (noise_fill.h); 4D simplex goes sample by sample.
 *
 * The lattice hashes of a tile are made once per octave: simplex hashes every
 * lattice point of the box its samples' simplices can touch, cellular the three (3D: nine)
 * lattice rows around each pixel row, per column of the row's span, again only when the pixel
 * row moves to another lattice row. The per-sample work is the vector row kernels of
 * lib/kern/noise_sc_k.c, which read those tables; at the scales images use (1/37: dozens of
 * samples a cell) that removes nearly all of the hashing. Tiles whose coordinates are not
 * finite or reach 2^20 (the kernels' float-to-int floor needs |skewed coordinate| < 2^22), or
 * whose box or span is too large (sparse sampling), return 0 and go sample by sample. */
#include <math.h>

#include "noise_fill.h"

#define COORD_MAX 1048576.0f /* 2^20 */
#define BOX_MAX 32768        /* simplex lattice points per tile */
#define BOX_W_MAX 4096       /* and per lattice row */
#define SPAN_MAX 2048        /* cellular columns per pixel row */
#define PAD 32               /* spare entries: kernels load two vectors of up to 16 lanes */

static int coord_ok(float v)
{
    return v > -COORD_MAX && v < COORD_MAX;
}

static float sample_y(const tn__tile *t, size_t j, float freq)
{
    return (t->g->y0 + (float)j * t->g->dy) * freq;
}

/* The samples' x * freq of the tile, checked; their range into *lo, *hi. */
static int xs_of(float *xs, const tn__tile *t, float freq, float *lo, float *hi)
{
    size_t i;
    for (i = 0; i < t->n; i++) {
        xs[i] = (t->g->x0 + (float)(t->i0 + i) * t->g->dx) * freq;
        if (!coord_ok(xs[i]))
            return 0;
        if (i == 0 || xs[i] < *lo)
            *lo = xs[i];
        if (i == 0 || xs[i] > *hi)
            *hi = xs[i];
    }
    return 1;
}

static int32_t ifloor(float v)
{
    return (int32_t)tn_core_floorf(v);
}

/* A row the kernels computed, landing in the output as `mode` says (tn_core_fractal_eval's
 * sum: 0.0f + amp * v for the first octave, then out + amp * v). */
static void put_row(float *dst, const float *v, size_t n, float amp, int mode)
{
    size_t i;
    if (mode == TN__PUT_STORE)
        for (i = 0; i < n; i++)
            dst[i] = v[i];
    else if (mode == TN__PUT_FIRST)
        for (i = 0; i < n; i++)
            dst[i] = 0.0f + amp * v[i];
    else
        for (i = 0; i < n; i++)
            dst[i] = dst[i] + amp * v[i];
}

typedef struct simplex_scratch {
    tn_u32 m[BOX_MAX];
    float gx[BOX_MAX + PAD], gy[BOX_MAX + PAD];
    tn_u32 cellx[BOX_W_MAX + PAD], hrow[BOX_W_MAX + PAD];
    float xs[TN__TILE_W + PAD], row[TN__TILE_W + PAD];
} simplex_scratch;

typedef char simplex_scratch_fits[sizeof(simplex_scratch) <= TN__TILE_SCRATCH ? 1 : -1];

/* The box: the skew is monotone in every coordinate (each of its steps rounds monotonically),
 * so the extreme cells are those of the tile's extreme coordinates; one cell of margin on
 * either side, and one more above for the simplices' far corners. */
int tn__octave_simplex(const tn__tile *t, tn_core_base b, float freq, float amp, int mode)
{
    simplex_scratch *s = t->scratch;
    const tn_grid *g = t->g;
    const int d3 = t->dims == 3u;
    float xlo = 0.0f, xhi = 0.0f, ylo = sample_y(t, t->r0, freq);
    float yhi = sample_y(t, t->r1 - 1, freq);
    float z = g->z * freq, tmp;
    int32_t lo[3] = {INT32_MAX, INT32_MAX, 0}, hi[3] = {INT32_MIN, INT32_MIN, 0};
    int32_t w, h, l, a, c, q;
    tn__sbox box;
    size_t r;
    int cx, cy;
    if (t->dims > 3u || t->n > TN__TILE_W || !xs_of(s->xs, t, freq, &xlo, &xhi) ||
        !coord_ok(ylo) || !coord_ok(yhi) || (d3 && !coord_ok(z)))
        return 0;
    if (ylo > yhi) {
        tmp = ylo;
        ylo = yhi;
        yhi = tmp;
    }
    if (d3) {
        lo[2] = INT32_MAX;
        hi[2] = INT32_MIN;
    }
    for (cx = 0; cx < 2; cx++)
        for (cy = 0; cy < 2; cy++) {
            float x = cx ? xhi : xlo, y = cy ? yhi : ylo, sk, p[3];
            int k;
            sk = d3 ? ((x + y) + z) * TN_CORE_SIMPLEX_F3 : (x + y) * TN_CORE_SIMPLEX_F2;
            p[0] = x + sk;
            p[1] = y + sk;
            p[2] = z + sk;
            for (k = 0; k < (d3 ? 3 : 2); k++) {
                int32_t f = ifloor(p[k]);
                lo[k] = f < lo[k] ? f : lo[k];
                hi[k] = f > hi[k] ? f : hi[k];
            }
        }
    for (a = 0; a < (d3 ? 3 : 2); a++) {
        lo[a] -= 1;
        hi[a] += 2;
    }
    w = hi[0] - lo[0] + 1;
    h = hi[1] - lo[1] + 1;
    l = hi[2] - lo[2] + 1;
    if ((int64_t)w * h * l > BOX_MAX || w > BOX_W_MAX)
        return 0;
    for (q = 0; q < w; q++)
        s->cellx[q] = (tn_u32)(lo[0] + q);
    for (c = 0; c < l; c++) {
        /* tn_core_lhash adds the z cell to key word 2 */
        tn_core_key kz = b.key;
        kz.k2 += (tn_u32)(lo[2] + c);
        for (a = 0; a < h; a++) {
            tn_u32 *mrow = s->m + ((size_t)c * h + a) * w;
            t->kv->hash_row(mrow, s->cellx, w, (tn_u32)(lo[1] + a), d3 ? kz : b.key,
                            b.rounds);
        }
    }
    if (!d3)
        for (q = 0; q < w * h; q++) {
            s->gx[q] = tn_core_sgrad2_x(s->m[q]);
            s->gy[q] = tn_core_sgrad2_y(s->m[q]);
        }
    /* the kernels' vector loads may reach past the box's last point */
    for (q = w * h; q < w * h + PAD; q++)
        s->gx[q] = s->gy[q] = 0.0f;
    box.m = s->m;
    box.gx = s->gx;
    box.gy = s->gy;
    box.imin = lo[0];
    box.jmin = lo[1];
    box.lmin = lo[2];
    box.w = w;
    box.h = h;
    box.key = b.key;
    box.rounds = b.rounds;
    for (r = t->r0; r < t->r1; r++) {
        float y = sample_y(t, r, freq);
        if (d3)
            t->kv->simplex3_row(s->row, s->xs, t->n, y, z, &box);
        else
            t->kv->simplex2_row(s->row, s->xs, t->n, y, &box);
        put_row(t->out + (r - t->r0) * t->stride, s->row, t->n, amp, mode);
    }
    return 1;
}

/* Cellular scratch: the columns of the row's span and, per lattice row, the hashes' feature
 * offsets, the distance rests and the value hashes. */
typedef struct cell_scratch {
    int32_t slot[TN__TILE_W];
    float tx[TN__TILE_W], xs[TN__TILE_W], row[TN__TILE_W + PAD];
    tn_u32 xw[SPAN_MAX + PAD], hrow[SPAN_MAX + PAD];
    float ox[9][SPAN_MAX + PAD], oy[9][SPAN_MAX + PAD], oz[9][SPAN_MAX + PAD];
    float rest[9][SPAN_MAX + PAD];
    tn_u32 val[9][SPAN_MAX + PAD];
} cell_scratch;

typedef char cell_scratch_fits[sizeof(cell_scratch) <= TN__TILE_SCRATCH ? 1 : -1];

/* The lattice rows of the candidates of lattice cells (cy, cz): per column the feature
 * offsets and, for cell values, the value hashes. */
static void cell_rows(const tn__tile *t, cell_scratch *s, int span, tn_u32 cy, tn_u32 cz,
                      tn_core_base b, tn_core_cellular c)
{
    const int d3 = t->dims == 3u;
    int r = 0, dy, dz, q;
    for (dz = d3 ? -1 : 0; dz <= (d3 ? 1 : 0); dz++) {
        tn_core_key kz = b.key;
        if (d3)
            kz.k2 += tn_core_step(cz, dz, b.period[2]);
        for (dy = -1; dy <= 1; dy++, r++) {
            tn_u32 ny = tn_core_step(cy, dy, b.period[1]);
            t->kv->hash_row(s->hrow, s->xw, span, ny, kz, b.rounds);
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
                t->kv->hash_row(s->val[r], s->xw, span, ny, tn_core_cell_value_key(kz),
                                b.rounds);
        }
    }
}

int tn__octave_cellular(const tn__tile *t, tn_core_base b, float freq, float amp, int mode)
{
    cell_scratch *s = t->scratch;
    const tn_grid *g = t->g;
    const int d3 = t->dims == 3u;
    const tn_core_cellular c = tn_core_cellular_of(b);
    float xlo = 0.0f, xhi = 0.0f, z = g->z * freq, tz = 0.0f;
    int32_t cmin = INT32_MAX, cmax = INT32_MIN;
    tn_u32 cz = 0, cy_have = 0;
    int span, k, up = 1, down = 1, have = 0, nrows = d3 ? 9 : 3, r;
    size_t i, j;
    tn__crow row;
    if (t->dims > 3u || t->n > TN__TILE_W || !xs_of(s->xs, t, freq, &xlo, &xhi) ||
        !coord_ok(sample_y(t, t->r0, freq)) || !coord_ok(sample_y(t, t->r1 - 1, freq)) ||
        (d3 && !coord_ok(z)))
        return 0;
    cmin = ifloor(xlo);
    cmax = ifloor(xhi);
    if ((int64_t)cmax - cmin + 3 > SPAN_MAX)
        return 0;
    span = cmax - cmin + 3;
    for (i = 0; i < t->n; i++) {
        float fx = tn_core_floorf(s->xs[i]);
        s->tx[i] = tn_core_frac(s->xs[i], fx);
        s->slot[i] = (int32_t)fx - cmin + 1;
        if (i > 0) {
            up &= s->slot[i] >= s->slot[i - 1];
            down &= s->slot[i] <= s->slot[i - 1];
        }
    }
    /* Column k is the raw cell cmin - 1 + k as a lattice cell (offset, period): the point
     * code's neighbours of a cell are exactly the neighbouring columns. */
    for (k = 0; k < span; k++)
        s->xw[k] = tn_core_lcell_of((tn_u32)(cmin - 1 + k), b.offset[0], b.period[0]);
    if (d3) {
        float fz = tn_core_floorf(z);
        tz = tn_core_frac(z, fz);
        cz = tn_core_lcell(fz, b.offset[2], b.period[2]);
    }
    row.n = t->n;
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
    for (j = t->r0; j < t->r1; j++) {
        float y = sample_y(t, j, freq), fy = tn_core_floorf(y), ty = tn_core_frac(y, fy);
        tn_u32 cy = tn_core_lcell(fy, b.offset[1], b.period[1]);
        if (!have || cy != cy_have) {
            cell_rows(t, s, span, cy, cz, b, c);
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
        t->kv->cellular_row(s->row, &row);
        put_row(t->out + (j - t->r0) * t->stride, s->row, t->n, amp, mode);
    }
    return 1;
}
