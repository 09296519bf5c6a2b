/* io_internal.h - atomic output files and the per-format image encoders; not installed.
 *
 * Every writer goes through tn__out (the body of the public tn_output), so that a failure never
 * leaves a partial file at the target: data goes to a temporary file beside the target (links
 * resolved first) that is renamed over it only once it is complete and on disk. Descriptor
 * names (/dev/stdout, /dev/fd/N, ...) and targets that exist but are not regular files (a
 * terminal, a FIFO, /dev/null) are written in place, since renaming over them would replace
 * the device node or the link instead of writing where it leads. */
#ifndef TN_IO_INTERNAL_H
#define TN_IO_INTERNAL_H

#include <stdio.h>

#include "internal.h"

typedef struct tn__out {
    FILE *f;         /* the stream being written, NULL once closed */
    char *tmp;       /* temporary path (NULL when direct) */
    char *path;      /* the path as given ("" for a descriptor): formats and messages */
    char *target;    /* the resolved file the temporary file replaces (NULL when direct) */
    int direct;      /* writing in place: a descriptor or a non-regular target */
    int replace;     /* target exists: give the new file its mode (and owner) */
    unsigned mode;   /* permission bits for the new file */
    unsigned long uid, gid; /* the replaced file's owner */
    tn_status err;   /* first write error, sticky: later writes and the commit return it */
} tn__out;

/* Open an output for path, or for descriptor fd. On failure nothing is left behind and *o
 * needs no abort. */
tn_status tn__out_open(tn__out *o, const char *path);
tn_status tn__out_open_fd(tn__out *o, int fd);

/* Append n bytes. Short writes map through tn__status_from_errno. */
tn_status tn__out_write(tn__out *o, const void *p, size_t n);

/* Flush, sync, close and rename into place. On any failure the temporary file is removed and
 * the status returned; either way *o is released. */
tn_status tn__out_commit(tn__out *o);

/* Close and remove the temporary file, if any; releases *o. Safe after a commit or twice. */
void tn__out_abort(tn__out *o);

/* The status that errno describes after a failed open, write, flush, sync, close or rename. */
tn_status tn__status_from_errno(int err);

/* Rows encoded so far, for the encoders' progress reports (single-threaded: no lock). */
typedef struct tn__rows {
    const tn_progress *p; /* NULL or p->fn NULL: silent */
    uint64_t done, total;
} tn__rows;

static inline void tn__rows_at(tn__rows *r, uint64_t rows)
{
    if (!r || !r->p || !r->p->fn)
        return;
    if (rows > r->total)
        rows = r->total;
    if (rows > r->done) {
        r->done = rows;
        r->p->fn(r->p->ctx, r->done, r->total);
    }
}

/* Encoders: write a complete file of their format to o, which the caller commits or aborts, and
 * report rows to r. img was validated by the dispatcher, bits too. */
tn_status tn__write_png(tn__out *o, const tn_image *img, unsigned bits, tn__rows *r);
tn_status tn__write_exr(tn__out *o, const tn_image *img, tn__rows *r);
tn_status tn__write_pgm(tn__out *o, const tn_image *img, unsigned bits, tn__rows *r);
tn_status tn__write_npy(tn__out *o, const tn_image *img, tn__rows *r);
tn_status tn__write_raw(tn__out *o, const tn_image *img, tn__rows *r);

/* Integer quantisation shared by PNG and PGM: NaN -> 0, clamp to [0, 1], then
 * floor(v * maxval + 0.5). For a float v and maxval <= 65535 the double product is exact and
 * the sum rounds the right way, so this equals round-half-up on the real value. */
static inline unsigned tn__quantise(float v, unsigned maxval)
{
    if (!(v > 0.0f)) /* also NaN */
        return 0;
    if (v >= 1.0f)
        return maxval;
    return (unsigned)((double)v * (double)maxval + 0.5);
}

#endif
