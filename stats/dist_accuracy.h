/* dist_accuracy.h - the accuracy of teanoise_core.h's log, sqrt, sin/cos and normals against
 * libm, in units in the last place (ulp) of the result's type: shared by tn_dist_accuracy (the
 * exhaustive and long runs of docs/QUALITY.md) and test_dist (a sampled run with bounds). */
#ifndef ST_DIST_ACCURACY_H
#define ST_DIST_ACCURACY_H

#include <stdint.h>

/* The largest error found over a set of inputs, and the input it was found at (as bits). */
typedef struct st_acc {
    double max_ulp;
    uint64_t at;
    uint64_t count; /* inputs tried */
} st_acc;

/* The functions measured. */
typedef enum st_acc_fn {
    ST_ACC_LOG_F32 = 0,  /* tn_core_log_f32 against log() on every input in the set */
    ST_ACC_SQRT_F32 = 1, /* tn_core_sqrt_f32 against sqrt() */
    ST_ACC_SIN_F32 = 2,  /* tn_core_sincos_turn_f32 against sinl/cosl of the exact angle */
    ST_ACC_COS_F32 = 3,
    ST_ACC_NORMAL_F32 = 4, /* r cos and r sin of tn_core_normal_f32, against the same formula in
                              long double from the same u and angle */
    ST_ACC_LOG_F64 = 5,    /* against logl() */
    ST_ACC_SQRT_F64 = 6,
    ST_ACC_SIN_F64 = 7,
    ST_ACC_COS_F64 = 8,
    ST_ACC_NORMAL_F64 = 9,
    ST_ACC_COUNT = 10
} st_acc_fn;

const char *st_acc_name(st_acc_fn f);

/* What st_acc_run covers. Floats: `exhaustive` visits every float of the function's input range
 * (log: every positive normal float, or [2^-33, 1] with `used_range`; sqrt: 0 and every
 * positive normal float; sin, cos:
 * all 2^27 angles), else `samples` inputs. Doubles and normals are always sampled: inputs from a
 * TEA stream under `seed`, plus the ends of the range. */
typedef struct st_acc_opts {
    int exhaustive;
    int used_range; /* log: only [2^-33, 1] (f32) / [2^-65, 1] (f64), what the variates use */
    uint64_t samples;
    uint32_t seed;
    unsigned threads; /* 0: every core */
} st_acc_opts;

/* Measure f into *out (parts whose thread cannot start run on the calling thread). */
void st_acc_run(st_acc_fn f, const st_acc_opts *o, st_acc *out);

#endif
