/* tn_dist.cl - distributions on the device through teanoise_core.h's transforms (in front of
 * this file), so every value equals the C core's bit for bit.
 *
 * A launch writes values first .. first + n - 1 of a draw from out[out0] on. Work-item g computes
 * one unit (lib/dist_internal.h): the block, or for double normals the two blocks, of the unit
 * that holds value first + (g units) and writes those of its values that fall inside the range
 * (the first unit may start one value before `first`); the host pads the launch to whole
 * work-groups. op is a tn__dist_op. */

/* Relative index of the first value of unit g when units hold two values. */
#define TN_DIST_R0(g, first) (2ul * (ulong)(g) - ((first) & 1ul))

/* Word-based 32-bit outputs: float uniform (op 0, a = low, b = scale, c = top), float normal
 * (1: a = mean, b = sd), float exponential (2: a = 1/rate), int32 (3: lo + (w * range >> 32)).
 * Floats are stored as their bits. */
__kernel void tn_dist32(uint op, ulong counter, ulong first, ulong n, uint4 key, uint rounds,
                        float a, float b, float c, uint lo, uint range, ulong out0,
                        __global uint *out)
{
    size_t g = get_global_id(0);
    tn_core_key k = tn_core_key_make(key.s0, key.s1, key.s2, key.s3);
    out += out0;
    tn_core_pair p = tn_core_block(counter + first / 2ul + (ulong)g, k, rounds);
    ulong r0 = TN_DIST_R0(g, first);
    uint v0, v1;
    if (op == 0u) {
        v0 = as_uint(tn_core_uniform_f32(p.x, a, b, c));
        v1 = as_uint(tn_core_uniform_f32(p.y, a, b, c));
    } else if (op == 1u) {
        tn_core_f32x2 z = tn_core_normal_f32(p.x, p.y, a, b);
        v0 = as_uint(z.x);
        v1 = as_uint(z.y);
    } else if (op == 2u) {
        v0 = as_uint(tn_core_exponential_f32(p.x, a));
        v1 = as_uint(tn_core_exponential_f32(p.y, a));
    } else {
        v0 = lo + tn_core_below_u32(p.x, range);
        v1 = lo + tn_core_below_u32(p.y, range);
    }
    if (r0 < n)
        out[r0] = v0;
    if (r0 + 1ul < n)
        out[r0 + 1ul] = v1;
}

/* int64 as its bits: op 4, a word a value (range < 2^32); op 7, a block a value. */
__kernel void tn_dist_i64(uint op, ulong counter, ulong first, ulong n, uint4 key, uint rounds,
                          ulong lo, ulong range, ulong out0, __global ulong *out)
{
    size_t g = get_global_id(0);
    tn_core_key k = tn_core_key_make(key.s0, key.s1, key.s2, key.s3);
    out += out0;
    if (op == 4u) {
        tn_core_pair p = tn_core_block(counter + first / 2ul + (ulong)g, k, rounds);
        ulong r0 = TN_DIST_R0(g, first);
        if (r0 < n)
            out[r0] = lo + tn_core_below_u32(p.x, (uint)range);
        if (r0 + 1ul < n)
            out[r0 + 1ul] = lo + tn_core_below_u32(p.y, (uint)range);
    } else if ((ulong)g < n) {
        tn_core_pair p = tn_core_block(counter + first + (ulong)g, k, rounds);
        out[g] = lo + tn_core_below_u64(p.x, p.y, range);
    }
}

#if TN_CORE_HAVE_F64
/* Doubles: uniform (op 5, a = low, b = scale, c = top) and exponential (6, a = 1/rate) a block
 * a value; normal (8, a = mean, b = sd) two blocks a pair. */
__kernel void tn_dist_f64(uint op, ulong counter, ulong first, ulong n, uint4 key, uint rounds,
                          double a, double b, double c, ulong out0, __global double *out)
{
    size_t g = get_global_id(0);
    tn_core_key k = tn_core_key_make(key.s0, key.s1, key.s2, key.s3);
    out += out0;
    if (op == 8u) {
        ulong b0 = counter + 2ul * (first / 2ul + (ulong)g), r0 = TN_DIST_R0(g, first);
        tn_core_pair p = tn_core_block(b0, k, rounds), q = tn_core_block(b0 + 1ul, k, rounds);
        tn_core_f64x2 z = tn_core_normal_f64(p.x, p.y, q.x, q.y, a, b);
        if (r0 < n)
            out[r0] = z.x;
        if (r0 + 1ul < n)
            out[r0 + 1ul] = z.y;
    } else if ((ulong)g < n) {
        tn_core_pair p = tn_core_block(counter + first + (ulong)g, k, rounds);
        out[g] = op == 5u ? tn_core_uniform_f64(p.x, p.y, a, b, c)
                          : tn_core_exponential_f64(p.x, p.y, a);
    }
}
#endif
