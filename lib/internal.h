/* internal.h - helpers shared by the library's sources; not installed. */
#ifndef TN_INTERNAL_H
#define TN_INTERNAL_H

#include <pthread.h>

#include "teanoise.h"
#include "teanoise_core.h"

/* Fail fast from a function returning tn_status. */
#define TN_TRY(expr)                                                                          \
    do {                                                                                      \
        tn_status tn_try_s_ = (expr);                                                         \
        if (tn_try_s_ != TN_OK)                                                               \
            return tn_try_s_;                                                                 \
    } while (0)

static inline tn_core_key tn__ckey(const tn_key *k)
{
    return tn_core_key_make(k->k[0], k->k[1], k->k[2], k->k[3]);
}

static inline int tn__rounds_ok(unsigned rounds)
{
    return rounds >= TN_ROUNDS_MIN && rounds <= TN_ROUNDS_MAX;
}

/* Whether items [offset, offset + n) of a stream of 2^64 items, `size` bytes each, are a
 * request: its end at most 2^64 (so that none wraps around) and n items at most SIZE_MAX
 * bytes (a larger count is no buffer, and would wrap the task counts). Else TN_ERR_OVERFLOW. */
static inline int tn__range_fits(uint64_t offset, uint64_t n, size_t size)
{
    return !(n > 0 && offset > UINT64_MAX - (n - 1)) && n <= SIZE_MAX / size;
}

/* Work split: fn(ctx, task) runs for every task in [0, ntasks) on up to `threads` threads
 * (0 = every core). Tasks are dealt round-robin, so which thread runs a task never changes
 * what it computes. Shares whose thread cannot be started run on the calling thread, so the
 * work always completes. */
typedef void (*tn__task_fn)(void *ctx, size_t task);
void tn__parallel(unsigned threads, size_t ntasks, tn__task_fn fn, void *ctx);

/* tn_progress behind a mutex, for reports from worker threads: init with the total, add as
 * units finish, end once (which reports done == total if the adds fell short); init fails
 * (TN_ERR_THREAD, nothing to end) only when the mutex cannot be made. */
typedef struct tn__prog {
    tn_progress_fn fn;
    void *ctx;
    uint64_t done, total;
    pthread_mutex_t m;
} tn__prog;
tn_status tn__prog_init(tn__prog *pr, const tn_progress *p, uint64_t total);
void tn__prog_add(tn__prog *pr, uint64_t n);
void tn__prog_end(tn__prog *pr);

#endif
