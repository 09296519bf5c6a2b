/* progress.c - serialised progress reports from worker threads (tn_progress). */
#include "internal.h"

tn_status tn__prog_init(tn__prog *pr, const tn_progress *p, uint64_t total)
{
    pr->fn = (p && p->fn) ? p->fn : 0;
    pr->ctx = p ? p->ctx : 0;
    pr->done = 0;
    pr->total = total;
    if (pr->fn && pthread_mutex_init(&pr->m, 0) != 0) {
        pr->fn = 0;
        return TN_ERR_THREAD;
    }
    return TN_OK;
}

void tn__prog_add(tn__prog *pr, uint64_t n)
{
    if (!pr || !pr->fn)
        return;
    pthread_mutex_lock(&pr->m);
    pr->done += n;
    if (pr->done > pr->total)
        pr->done = pr->total;
    pr->fn(pr->ctx, pr->done, pr->total);
    pthread_mutex_unlock(&pr->m);
}

void tn__prog_end(tn__prog *pr)
{
    if (!pr->fn)
        return;
    if (pr->done < pr->total) {
        pr->done = pr->total;
        pr->fn(pr->ctx, pr->done, pr->total);
    }
    pthread_mutex_destroy(&pr->m);
}
