/* noise_fill_cols.c - the lattice columns of a tile, shared by the lattice kinds' kernels. */
#include "noise_fill.h"

int tn__lattice_cols(tn__cols *c, tn__row *row, const tn__tile *t, float freq, tn_u32 off,
                     tn_u32 period)
{
    tn_u32 cell[TN__TILE_W];
    int32_t dmin = 0, dmax = 0;
    size_t i, n = t->n;
    int span, k, up = 1, down = 1;
    if (n == 0)
        return 0;
    for (i = 0; i < n; i++) {
        float x = (t->g->x0 + (float)(t->i0 + i) * t->g->dx) * freq;
        float fx = tn_core_floorf(x), tx = tn_core_frac(x, fx), sx = tx - 1.0f;
        c->tx[i] = tx;
        c->u[i] = tn_core_fade(tx);
        c->tx2[i] = tx * tx;
        c->sx2[i] = sx * sx;
        cell[i] = tn_core_cell(fx);
    }
    for (i = 0; i < n; i++) {
        int32_t d = (int32_t)(cell[i] - cell[0]);
        if (d < dmin)
            dmin = d;
        if (d > dmax)
            dmax = d;
    }
    if ((int64_t)dmax - dmin + 2 > TN__MAX_SPAN)
        return 0;
    span = dmax - dmin + 2;
    for (i = 0; i < n; i++) {
        c->slot[i] = (int32_t)(cell[i] - cell[0]) - dmin;
        if (i > 0) {
            up &= c->slot[i] >= c->slot[i - 1];
            down &= c->slot[i] <= c->slot[i - 1];
        }
    }
    for (k = 0; k < span; k++)
        c->cellx[k] = tn_core_lcell_of(cell[0] + (tn_u32)(dmin + k), off, period);
    /* The point code takes a cell's upper neighbour as next(lcell(c)); the slots must agree. */
    for (k = 0; k + 1 < span; k++)
        if (c->cellx[k + 1] != tn_core_next(c->cellx[k], period))
            return 0;
    row->n = n;
    row->slot = c->slot;
    row->tx = c->tx;
    row->u = c->u;
    row->tx2 = c->tx2;
    row->sx2 = c->sx2;
    row->mono = up || down;
    return span;
}

tn_core_axis tn__lattice_row(const tn__tile *t, size_t j, float freq, tn_u32 off, tn_u32 period)
{
    return tn_core_axis_of((t->g->y0 + (float)j * t->g->dy) * freq, off, period);
}
