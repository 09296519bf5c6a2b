/* mpi_util.c - teagen-mpi's ranks: agreement on outcomes, the seed, threads and phase times
 * (mpi_out.c writes the one file). */
/* sched_getaffinity: the CPUs a rank is bound to. */
#define _GNU_SOURCE
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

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
    cli_announce(); /* the notes the options kept (rank 0's hook says them) */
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

void mpi_print_times(mpi_ctx *m, const char *what, unsigned threads, const mpi_times *t,
                     double total, uint64_t bytes)
{
    double mine[3], worst[3] = {0.0, 0.0, 0.0};
    mine[0] = t->compute;
    mine[1] = t->write;
    mine[2] = total;
    if (MPI_Reduce(mine, worst, 3, MPI_DOUBLE, MPI_MAX, 0, m->comm) != MPI_SUCCESS)
        return; /* statistics only */
    if (m->rank == 0)
        cli_note("%s: %d ranks x %u threads: compute %.3f s, write %.3f s (slowest rank), "
                 "%.3f s in all, %.1f MB/s", what, m->size, threads, worst[0], worst[1],
                 worst[2], worst[2] > 0.0 ? (double)bytes / worst[2] * 1e-6 : 0.0);
}

static int take_stats(void *ctx, int val, const char *arg)
{
    (void)arg;
    if (val != CLI_EXTRA_FIRST) /* --stats, the table's only entry */
        return CLI_USAGE;
    *(int *)ctx = 1;
    return CLI_OK;
}

cli_extra mpi_stats_extra(int *stats)
{
    static const struct option opts[] = {{"stats", no_argument, 0, CLI_EXTRA_FIRST}, {0, 0, 0, 0}};
    cli_extra x;
    x.opts = opts;
    x.take = take_stats;
    x.ctx = stats;
    return x;
}
