/* mpi_out.c - the one file every teagen-mpi rank writes: rank 0's guarded temporary file
 * (teagen's tn_output, reserved to its size), opened by all with MPI-IO, written in collective
 * rounds, closed everywhere, checked and renamed by rank 0. */
/* fallocate(2): the reservation without glibc's emulation, which writes a byte per block. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mpi_util.h"

/* Reserve size bytes of fd's file: 0, or the errno of a real failure (a file system that cannot
 * reserve is no failure: the writes will tell). */
static int reserve(int fd, uint64_t size)
{
#if defined(__linux__)
    int err = 0;
    while (fallocate(fd, 0, 0, (off_t)size) != 0) {
        err = errno;
        if (err != EINTR)
            break;
        err = 0;
    }
    return err == EOPNOTSUPP || err == ENOSYS || err == EINVAL ? 0 : err;
#else
    (void)fd;
    (void)size;
    return 0;
#endif
}

int mpi_out_open(mpi_ctx *m, mpi_out *f, const char *path, uint64_t size)
{
    tn_status st;
    int rc = CLI_OK, fd;
    memset(f, 0, sizeof *f);
    f->path = path;
    if (m->rank == 0) {
        if ((st = cli_output_open(&f->o, path)) != TN_OK) {
            rc = cli_output_fail(path, st);
        } else if (!tn_output_temp_path(f->o) ||
                   strlen(tn_output_temp_path(f->o)) >= sizeof f->tmp) {
            cli_output_abort(f->o);
            f->o = NULL;
            rc = cli_fail("%s: teagen-mpi writes regular files (MPI-IO), not devices, FIFOs or "
                          "standard output", path);
        } else {
            strcpy(f->tmp, tn_output_temp_path(f->o));
        }
    }
    /* The whole size reserved first, where the file system can (a full disk, a quota or a
     * size limit fails here, before any rank writes): a collective write that fails on some
     * ranks only can leave MPI-IO's internal exchanges unmatched. */
    if (m->rank == 0 && rc == CLI_OK && size > 0) {
        if ((fd = open(f->tmp, O_WRONLY | O_CLOEXEC)) < 0) {
            rc = cli_fail("%s: %s", path, cli_strerror(errno));
        } else {
            int err = reserve(fd, size);
            if (err)
                rc = cli_fail("%s: %s", path, cli_strerror(err));
            if (close(fd) != 0 && rc == CLI_OK)
                rc = cli_fail("%s: %s", path, cli_strerror(errno));
        }
        if (rc != CLI_OK) {
            cli_output_abort(f->o);
            f->o = NULL;
        }
    }
    if ((rc = mpi_agree(m, rc)) != CLI_OK)
        return rc;
    rc = mpi_failed(MPI_Bcast(f->tmp, (int)sizeof f->tmp, MPI_CHAR, 0, m->comm), "MPI_Bcast");
    f->tmp[sizeof f->tmp - 1] = '\0';
    if (rc == CLI_OK && m->rank != 0)
        cli_guard_temp(f->tmp);
    /* Each rank tries the file first: a collective open that fails on some ranks only could
     * not be closed collectively. */
    if (rc == CLI_OK && m->rank != 0) {
        if ((fd = open(f->tmp, O_WRONLY | O_CLOEXEC)) < 0)
            rc = cli_fail("%s: %s", path, cli_strerror(errno));
        else if (close(fd) != 0)
            rc = cli_fail("%s: %s", path, cli_strerror(errno));
    }
    if ((rc = mpi_agree(m, rc)) == CLI_OK) {
        rc = mpi_failed(MPI_File_open(m->comm, f->tmp, MPI_MODE_WRONLY, MPI_INFO_NULL, &f->fh),
                        path);
        if ((rc = mpi_agree(m, rc)) == CLI_OK)
            f->opened = 1;
    }
    if (rc != CLI_OK) {
        if (m->rank == 0)
            cli_output_abort(f->o);
        f->o = NULL;
        cli_guard_temp(NULL);
    }
    return rc;
}

int mpi_out_write_all(mpi_out *f, uint64_t offset, const void *buf, size_t n)
{
    MPI_Status status;
    int done = 0;
    if (f->failed)
        n = 0;
    if (mpi_failed(MPI_File_write_at_all(f->fh, (MPI_Offset)offset, buf, (int)n, MPI_BYTE,
                                         &status), f->path) ||
        mpi_failed(MPI_Get_count(&status, MPI_BYTE, &done), f->path)) {
        f->failed = 1;
        return CLI_FAIL;
    }
    if (!f->failed && (size_t)done != n) {
        f->failed = 1;
        return cli_fail("%s: wrote %d of %lu bytes", f->path, done, (unsigned long)n);
    }
    return f->failed ? CLI_FAIL : CLI_OK;
}

int mpi_out_write_one(mpi_out *f, uint64_t offset, const void *buf, size_t n)
{
    MPI_Status status;
    int done = 0;
    if (mpi_failed(MPI_File_write_at(f->fh, (MPI_Offset)offset, buf, (int)n, MPI_BYTE, &status),
                   f->path) ||
        mpi_failed(MPI_Get_count(&status, MPI_BYTE, &done), f->path)) {
        f->failed = 1;
        return CLI_FAIL;
    }
    if ((size_t)done != n) {
        f->failed = 1;
        return cli_fail("%s: wrote %d of %lu bytes", f->path, done, (unsigned long)n);
    }
    return CLI_OK;
}

int mpi_out_close(mpi_ctx *m, mpi_out *f, int rc, uint64_t size)
{
    struct stat sb;
    tn_status st;
    int r3 = CLI_OK;
    rc = mpi_agree(m, rc);
    if (f->opened) {
        int r2 = CLI_OK;
        /* The data reaches storage from every rank before rank 0 renames (on a parallel file
         * system one rank's fsync need not cover another's writes). */
        if (rc == CLI_OK)
            r2 = mpi_failed(MPI_File_sync(f->fh), f->path);
        if (mpi_failed(MPI_File_close(&f->fh), f->path))
            r2 = CLI_FAIL;
        f->opened = 0;
        r2 = mpi_agree(m, r2);
        if (rc == CLI_OK)
            rc = r2;
    }
    if (m->rank == 0 && f->o) {
        /* MPI-IO may take a short write (a file size limit, say) for a whole one: the file
         * must have every byte before it replaces the target. */
        if (rc == CLI_OK && stat(f->tmp, &sb) != 0)
            rc = r3 = cli_fail("%s: %s", f->path, cli_strerror(errno));
        else if (rc == CLI_OK && (uint64_t)sb.st_size != size)
            rc = r3 = cli_fail("%s: %llu of %llu bytes reached the file", f->path,
                               (unsigned long long)sb.st_size, (unsigned long long)size);
        if (rc == CLI_OK) {
            if ((st = cli_output_commit(f->o)) != TN_OK)
                r3 = cli_output_fail(f->path, st);
        } else {
            cli_output_abort(f->o);
        }
        f->o = NULL;
    }
    cli_guard_temp(NULL);
    /* The commit's outcome reaches every rank. */
    r3 = mpi_agree(m, r3);
    return rc != CLI_OK ? rc : r3;
}

/* Round r's outcome everywhere: *any is 1 when some rank failed (or the agreement did). */
static int round_wait(MPI_Request *req, const int *any, int *rc)
{
    if (*req == MPI_REQUEST_NULL)
        return 0;
    if (mpi_failed(MPI_Wait(req, MPI_STATUS_IGNORE), "MPI_Wait")) {
        *req = MPI_REQUEST_NULL;
        if (*rc == CLI_OK)
            *rc = CLI_FAIL;
        return 1;
    }
    return *any;
}

int mpi_write_units(mpi_ctx *m, mpi_out *f, uint64_t base, size_t size, uint64_t first,
                    uint64_t count, size_t chunk, mpi_make_fn make, void *ctx, mpi_times *t)
{
    uint64_t rounds = (count + chunk - 1) / chunk, most = 0, r, done = 0;
    unsigned char *buf = NULL;
    MPI_Request req = MPI_REQUEST_NULL;
    int rc = CLI_OK, wrc, bad = 0, any = 0, stop = 0;
    double tw;
    if (mpi_failed(MPI_Allreduce(&rounds, &most, 1, MPI_UINT64_T, MPI_MAX, m->comm),
                   "MPI_Allreduce"))
        return CLI_FAIL; /* every rank fails here alike */
    if (count > 0 && !(buf = malloc(chunk * size)))
        rc = cli_fail("out of memory for %lu bytes", (unsigned long)(chunk * size));
    for (r = 0; r < most && !stop; r++) {
        size_t n = 0;
        double t0 = mpi_now(), t1;
        /* The chunk is computed while the other ranks may still be writing the last round (a
         * rank's own buffer is free again once its collective write has returned): on one node
         * one rank computes while another copies into the file. */
        if (rc == CLI_OK && done < count) {
            n = count - done < chunk ? (size_t)(count - done) : chunk;
            if ((rc = make(ctx, first + done, n, buf)) != CLI_OK)
                n = 0;
        }
        t1 = mpi_now();
        t->compute += t1 - t0;
        /* A collective write that failed on one rank may leave the others' next one without a
         * partner: no rank starts round r until every rank's round r - 1 is known to have
         * succeeded. */
        if (round_wait(&req, &any, &rc)) {
            t->write += mpi_now() - t1;
            break;
        }
        /* Every rank takes part in every round, with nothing once it has failed. */
        wrc = mpi_out_write_all(f, base + (first + done) * size, buf, rc == CLI_OK ? n * size : 0);
        if (rc == CLI_OK)
            rc = wrc;
        done += n;
        bad = rc != CLI_OK;
        if (mpi_failed(MPI_Iallreduce(&bad, &any, 1, MPI_INT, MPI_MAX, m->comm, &req),
                       "MPI_Iallreduce")) {
            req = MPI_REQUEST_NULL;
            rc = rc != CLI_OK ? rc : CLI_FAIL;
            stop = 1;
        }
        t->write += mpi_now() - t1;
    }
    /* The last round's outcome (mpi_out_close agrees on it). */
    tw = mpi_now();
    round_wait(&req, &any, &rc);
    t->write += mpi_now() - tw;
    free(buf);
    return rc;
}

int mpi_write_file(mpi_ctx *m, const mpi_file_job *j)
{
    mpi_out f;
    mpi_times t = {0.0, 0.0};
    double t0 = mpi_now(), t1;
    int rc = mpi_out_open(m, &f, j->path, j->total), wrc;
    t.write += mpi_now() - t0;
    if (rc != CLI_OK)
        return rc;
    mpi_announce(m, j->ko, j->os_seed);
    if (m->rank == 0 && j->hl)
        rc = mpi_out_write_one(&f, 0, j->head, j->hl);
    /* Every rank takes part in the collective writes, a failed one with nothing. */
    wrc = mpi_write_units(m, &f, j->hl, j->size, j->first, j->count, j->chunk, j->make, j->ctx,
                          &t);
    rc = rc != CLI_OK ? rc : wrc;
    t1 = mpi_now();
    rc = mpi_out_close(m, &f, rc, j->total);
    t.write += mpi_now() - t1;
    if (rc == CLI_OK && j->stats)
        mpi_print_times(m, j->what, j->threads, &t, mpi_now() - t0, j->total);
    return rc;
}
