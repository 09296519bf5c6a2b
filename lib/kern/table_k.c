/* table_k.c - one variant's kernel table (compiled once per variant, like the kernels). */
#include "simd.h"

unsigned TN_V(tn__stream_step_blocks)(void);
void TN_V(tn__stream_steps)(uint32_t *out, uint32_t lo, uint32_t hi, size_t steps,
                            tn_core_key k, unsigned rounds, int nt);
void TN_V(tn__hash_row)(tn_u32 *out, const tn_u32 *cellx, int n, tn_u32 y, tn_core_key k,
                        tn_u32 rounds);
void TN_V(tn__grad2_decode)(float *gx, float *gy, const tn_u32 *h, int n);
void TN_V(tn__value_decode)(float *v, const tn_u32 *h, int n);
void TN_V(tn__grad2_cols)(const tn__row *r, const float *const g[4], float *const c[8]);
void TN_V(tn__grad2_rowc)(const tn__row *r, float *out, const float *const c[8], float ty,
                          float amp, int mode);
void TN_V(tn__grad2_row)(const tn__row *r, float *out, const float *const g[4], float ty,
                         float amp, int mode);
void TN_V(tn__grad3_row)(const tn__row *r, float *out, const tn_u32 *const h[4], float ty,
                         float tz, float amp, int mode);
void TN_V(tn__value_cols)(const tn__row *r, const float *v, float *a);
void TN_V(tn__value_rowc)(size_t n, float *out, const float *const a[4], float fy, float fz,
                          float amp, int mode);
void TN_V(tn__dist_units)(const struct tn__dist *d, void *out, uint64_t b, size_t nunits,
                          tn_core_key k, unsigned rounds);
void TN_V(tn__simplex2_row)(float *out, const float *xs, size_t n, float y, const tn__sbox *b);
void TN_V(tn__simplex3_row)(float *out, const float *xs, size_t n, float y, float z,
                            const tn__sbox *b);
void TN_V(tn__cellular_row)(float *out, const tn__crow *c);

const tn__kern TN_V(tn__kern) = {
    TN_VARIANT_ISA,
    TN_V(tn__stream_step_blocks),
    TN_V(tn__stream_steps),
    TN_V(tn__hash_row),
    TN_V(tn__grad2_decode),
    TN_V(tn__value_decode),
    TN_V(tn__grad2_cols),
    TN_V(tn__grad2_rowc),
    TN_V(tn__grad2_row),
    TN_V(tn__grad3_row),
    TN_V(tn__value_cols),
    TN_V(tn__value_rowc),
    TN_V(tn__simplex2_row),
    TN_V(tn__simplex3_row),
    TN_V(tn__cellular_row),
    /* distributions */
    TN_V(tn__dist_units),
};
