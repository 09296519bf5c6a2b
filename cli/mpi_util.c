/* mpi_util.c - teagen-mpi's ranks: agreement on outcomes, the seed, threads, phase times and
 * the one output file written through MPI-IO. */
/* fallocate(2): the reservation without glibc's emulation, which writes a byte per block. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "mpi_util.h"

/* ---- messages ---------------------------------------------------------------------------- */

/* This rank's first error line, kept until the ranks agree; notes go out at once from rank 0
 * and are dropped elsewhere (every rank would say the same). */
#define MSG_MAX 4096
static char pending[MSG_MAX];
static int my_rank;

static void keep_message(int kind, const char *line)
{
    if (kind == CLI_MSG_NOTE) {
        if (my_rank == 0)
            fprintf(stderr, "%s: %s\n", cli_program, line);
        return;
    }
    if (!pending[0])
        snprintf(pending, sizeof pending, "%s", line);
}

int mpi_failed(int err, const char *what)
{
    char text[MPI_MAX_ERROR_STRING];
    int len = 0;
    if (err == MPI_SUCCESS)
        return 0;
    if (MPI_Error_string(err, text, &len) != MPI_SUCCESS)
        snprintf(text, sizeof text, "MPI error %d", err);
    return cli_fail("%s: %s", what, text);
}

int mpi_agree(mpi_ctx *m, int rc)
{
    int worst = rc, first, who;
    char line[MSG_MAX];
    if (mpi_failed(MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, m->comm), "MPI_Allreduce"))
        return CLI_FAIL;
    if (worst == CLI_OK)
        return CLI_OK;
    who = rc == worst ? m->rank : m->size;
    if (mpi_failed(MPI_Allreduce(&who, &first, 1, MPI_INT, MPI_MIN, m->comm), "MPI_Allreduce"))
        return worst;
    if (m->rank == first)
        snprintf(line, sizeof line, "%s", pending);
    if (mpi_failed(MPI_Bcast(line, (int)sizeof line, MPI_CHAR, first, m->comm), "MPI_Bcast"))
        return worst;
    line[sizeof line - 1] = '\0';
    /* Nothing pending: that rank's failure was said when the ranks last agreed. */
    if (m->rank == 0 && line[0]) {
        if (first == 0)
            fprintf(stderr, "%s: %s\n", cli_program, line);
        else
            fprintf(stderr, "%s: rank %d: %s\n", cli_program, first, line);
    }
    pending[0] = '\0';
    return worst;
}

/* ---- start and end ----------------------------------------------------------------------- */

/* Cores of this node shared among its ranks, the first ones getting the remainder, but no more
 * than the CPUs this rank may run on: mpirun binds each rank to one core by default for up to
 * two ranks, and threads beyond the binding would only take turns. */
static unsigned share_cores(int local_rank, int local_size)
{
    unsigned cores = tn_default_threads(), n = (unsigned)local_size, r = (unsigned)local_rank;
    unsigned t;
#if defined(__linux__)
    cpu_set_t set;
#endif
    if (cores == 0)
        cores = 1;
    t = cores / n + (r < cores % n ? 1u : 0u);
#if defined(__linux__)
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0 &&
        (unsigned)CPU_COUNT(&set) < t)
        t = (unsigned)CPU_COUNT(&set);
#endif
    return t ? t : 1u;
}

/* $TEAGEN_MPI_CHUNK, else the default; 0 when it is not a size in range. */
static size_t chunk_size(void)
{
    const char *env = getenv("TEAGEN_MPI_CHUNK");
    uint64_t v;
    if (!env)
        return MPI_CHUNK_DEFAULT;
    if (cli_parse_size(env, &v) || v < MPI_CHUNK_MIN || v > MPI_CHUNK_MAX)
        return 0;
    return (size_t)v;
}

int mpi_start(mpi_ctx *m, int *argc, char ***argv)
{
    MPI_Comm local = MPI_COMM_NULL;
    int err;
    memset(m, 0, sizeof *m);
    m->comm = MPI_COMM_NULL;
    cli_program = "teagen-mpi";
    if ((err = MPI_Init(argc, argv)) != MPI_SUCCESS) {
        fprintf(stderr, "teagen-mpi: MPI_Init failed (error %d)\n", err);
        return CLI_FAIL;
    }
    /* Errors come back as codes everywhere: on the world (before the duplicate exists), the
     * communicators made from it, and every file opened from now on. */
    if ((err = MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN)) != MPI_SUCCESS ||
        (err = MPI_Comm_dup(MPI_COMM_WORLD, &m->comm)) != MPI_SUCCESS ||
        (err = MPI_Comm_set_errhandler(m->comm, MPI_ERRORS_RETURN)) != MPI_SUCCESS ||
        (err = MPI_File_set_errhandler(MPI_FILE_NULL, MPI_ERRORS_RETURN)) != MPI_SUCCESS ||
        (err = MPI_Comm_rank(m->comm, &m->rank)) != MPI_SUCCESS ||
        (err = MPI_Comm_size(m->comm, &m->size)) != MPI_SUCCESS ||
        (err = MPI_Comm_split_type(m->comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local)) !=
            MPI_SUCCESS ||
        (err = MPI_Comm_rank(local, &m->local_rank)) != MPI_SUCCESS ||
        (err = MPI_Comm_size(local, &m->local_size)) != MPI_SUCCESS ||
        (err = MPI_Comm_free(&local)) != MPI_SUCCESS) {
        char text[MPI_MAX_ERROR_STRING];
        int len = 0;
        if (MPI_Error_string(err, text, &len) != MPI_SUCCESS)
            snprintf(text, sizeof text, "MPI error %d", err);
        fprintf(stderr, "teagen-mpi: setting up the ranks: %s\n", text);
        MPI_Abort(MPI_COMM_WORLD, CLI_FAIL);
        return CLI_FAIL;
    }
    my_rank = m->rank;
    cli_msg_hook = keep_message;
    m->threads = share_cores(m->local_rank, m->local_size);
    m->chunk = chunk_size();
    return CLI_OK;
}

int mpi_finish(mpi_ctx *m, int rc)
{
    int bad = 0;
    if (m->comm != MPI_COMM_NULL)
        bad = MPI_Comm_free(&m->comm) != MPI_SUCCESS;
    if (MPI_Finalize() != MPI_SUCCESS)
        bad = 1;
    if (bad && rc == CLI_OK) {
        fprintf(stderr, "teagen-mpi: MPI_Finalize failed\n");
        return CLI_FAIL;
    }
    return rc;
}

/* ---- options ----------------------------------------------------------------------------- */

int mpi_seed(mpi_ctx *m, cli_keyopt *ko, int always, int *os_seed)
{
    uint32_t seed = 0;
    int rc = CLI_OK;
    *os_seed = 0;
    if (ko->have_seed || !(always || cli_key_derives(ko)))
        return CLI_OK;
    if (m->rank == 0)
        rc = cli_os_seed(&seed);
    if ((rc = mpi_agree(m, rc)) != CLI_OK)
        return rc;
    rc = mpi_failed(MPI_Bcast(&seed, 1, MPI_UINT32_T, 0, m->comm), "MPI_Bcast");
    if ((rc = mpi_agree(m, rc)) != CLI_OK)
        return rc;
    ko->seed = seed;
    ko->have_seed = 1;
    *os_seed = 1;
    return CLI_OK;
}

void mpi_announce(const mpi_ctx *m, const cli_keyopt *ko, int os_seed)
{
    if (os_seed && m->rank == 0)
        cli_note("derived key: seed %lu (from the OS; repeat with --seed %lu)",
                 (unsigned long)ko->seed, (unsigned long)ko->seed);
}

int mpi_cpu_only(const char *backend, const char *devices)
{
    if (strcmp(backend, "cpu") != 0 && strcmp(backend, "auto") != 0)
        return cli_usage("--backend: teagen-mpi's ranks run the C core (cpu), got '%s'", backend);
    if (strcmp(devices, "all") != 0)
        return cli_usage("--devices: teagen-mpi's ranks run the C core; drop --devices");
    return CLI_OK;
}

/* ---- times ------------------------------------------------------------------------------- */

double mpi_now(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0)
        return 0.0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void mpi_print_times(mpi_ctx *m, const char *what, const mpi_times *t, double total,
                     uint64_t bytes)
{
    double mine[3], worst[3] = {0.0, 0.0, 0.0};
    mine[0] = t->compute;
    mine[1] = t->write;
    mine[2] = total;
    if (MPI_Reduce(mine, worst, 3, MPI_DOUBLE, MPI_MAX, 0, m->comm) != MPI_SUCCESS)
        return; /* statistics only */
    if (m->rank == 0)
        cli_note("%s: %d ranks x %u threads: compute %.3f s, write %.3f s (slowest rank), "
                 "%.3f s in all, %.1f MB/s", what, m->size, m->threads, worst[0], worst[1],
                 worst[2], worst[2] > 0.0 ? (double)bytes / worst[2] * 1e-6 : 0.0);
}

/* ---- the one output ---------------------------------------------------------------------- */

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
            rc = cli_fail("%s: %s", path, strerror(errno));
        } else {
            int err = reserve(fd, size);
            if (err)
                rc = cli_fail("%s: %s", path, strerror(err));
            if (close(fd) != 0 && rc == CLI_OK)
                rc = cli_fail("%s: %s", path, strerror(errno));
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
            rc = cli_fail("%s: %s", path, strerror(errno));
        else if (close(fd) != 0)
            rc = cli_fail("%s: %s", path, strerror(errno));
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
            rc = r3 = cli_fail("%s: %s", f->path, strerror(errno));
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

int mpi_write_units(mpi_ctx *m, mpi_out *f, uint64_t base, size_t size, uint64_t first,
                    uint64_t count, size_t chunk, mpi_make_fn make, void *ctx, mpi_times *t)
{
    uint64_t rounds = (count + chunk - 1) / chunk, most = 0, r, done = 0;
    unsigned char *buf = NULL;
    int rc = CLI_OK, wrc, bad, any = 0;
    if (mpi_failed(MPI_Allreduce(&rounds, &most, 1, MPI_UINT64_T, MPI_MAX, m->comm),
                   "MPI_Allreduce"))
        return CLI_FAIL; /* every rank fails here alike */
    if (count > 0 && !(buf = malloc(chunk * size)))
        rc = cli_fail("out of memory for %lu bytes", (unsigned long)(chunk * size));
    for (r = 0; r < most; r++) {
        size_t n = 0;
        double t0 = mpi_now(), t1;
        if (rc == CLI_OK && done < count) {
            n = count - done < chunk ? (size_t)(count - done) : chunk;
            if ((rc = make(ctx, first + done, n, buf)) != CLI_OK)
                n = 0;
        }
        t1 = mpi_now();
        t->compute += t1 - t0;
        /* Every rank takes part in every round, with nothing once it has failed. */
        wrc = mpi_out_write_all(f, base + (first + done) * size, buf, rc == CLI_OK ? n * size : 0);
        if (rc == CLI_OK)
            rc = wrc;
        done += n;
        /* A collective write that failed on one rank may leave the others' next one without a
         * partner: after a failure anywhere, no rank starts another round. */
        bad = rc != CLI_OK;
        if (mpi_failed(MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_MAX, m->comm), "MPI_Allreduce"))
            any = 1, rc = rc != CLI_OK ? rc : CLI_FAIL;
        t->write += mpi_now() - t1;
        if (any)
            break;
    }
    free(buf);
    return rc;
}
