/* mpi_util.h - what teagen-mpi's commands share: the ranks, agreeing on an outcome (one line
 * from rank 0, the same exit code everywhere), the seed, each rank's threads, and one output
 * file written by every rank through MPI-IO into a guarded temporary file. */
#ifndef TN_MPI_UTIL_H
#define TN_MPI_UTIL_H

#include <mpi.h>

#include "cli_opts.h"

typedef struct mpi_ctx {
    MPI_Comm comm; /* MPI_COMM_WORLD's duplicate, errors returned */
    int rank, size;
    int local_rank, local_size; /* on this node (MPI_COMM_TYPE_SHARED) */
    unsigned threads;           /* this rank's share of the node's cores */
    size_t chunk;               /* bytes per collective round; 0: $TEAGEN_MPI_CHUNK is bad */
} mpi_ctx;

/* MPI_Init and the context; prints and returns 1 on failure (then MPI may be unusable). */
int mpi_start(mpi_ctx *m, int *argc, char ***argv);
/* Finalize; returns rc (or 1 if finalizing failed). */
int mpi_finish(mpi_ctx *m, int rc);

/* Collective: every rank gives its outcome (0, 1 or 2, after a message through cli_usage,
 * cli_fail...); all get the worst, and rank 0 prints the message of the first rank that had
 * it ("teagen-mpi: rank R: ..." for another rank's). */
int mpi_agree(mpi_ctx *m, int rc);

/* An MPI call's error as a pending message ("WHAT: MPI's text"): returns 1, or 0 for success. */
int mpi_failed(int err, const char *what);

/* Collective: the key options made whole: without --seed, a derived key's seed (any key's when
 * always) drawn by rank 0 and broadcast (*os_seed says so, for the note). 0 or the agreed exit
 * code. */
int mpi_seed(mpi_ctx *m, cli_keyopt *ko, int always, int *os_seed);
/* Rank 0 prints the OS seed's note (as teagen's cli_announce) and the notes kept by
 * cli_note_later. */
void mpi_announce(const mpi_ctx *m, const cli_keyopt *ko, int os_seed);

/* --backend and --devices: teagen-mpi's ranks run the C core. 0 or 2 after the message. */
int mpi_cpu_only(const char *backend, const char *devices);

/* The lines of teagen-mpi noise's and sample's --help on the options the ranks take their own
 * way. */
#define MPI_RANK_OPTIONS_HELP                                                                   \
    "  --threads T     threads per rank (default: this rank's share of the node's cores)\n"    \
    "  --stats         print the slowest rank's compute and write times\n"                     \
    "  --backend B     cpu or auto (the ranks run the C core)\n"

/* The extra option --stats alone (teagen-mpi noise and sample): sets *stats to 1. */
cli_extra mpi_stats_extra(int *stats);

/* What every rank computes and writes at a time: 4 MiB (the fill's buffer stays in the cache
 * until it is written: larger rounds computed slower here), or $TEAGEN_MPI_CHUNK (64K..1G),
 * for fewer collective rounds on a large job. */
#define MPI_CHUNK_DEFAULT ((size_t)4 << 20)
#define MPI_CHUNK_MIN ((size_t)64 << 10)
#define MPI_CHUNK_MAX ((size_t)1 << 30)

/* Phase times of this rank, seconds. */
typedef struct mpi_times {
    double compute, write;
} mpi_times;
double mpi_now(void);
/* Collective: rank 0 prints the slowest rank's compute and write times and the whole time, and
 * the threads each rank ran. */
void mpi_print_times(mpi_ctx *m, const char *what, unsigned threads, const mpi_times *t,
                     double total, uint64_t bytes);

/* ---- mpi_out.c ---- */

/* One file written by all ranks. Rank 0 opens it through cli_output_open (a temporary file in
 * the target's folder, links followed, removed on a signal), every rank opens that temporary
 * file with MPI_File_open and writes its parts; mpi_out_close closes it on every rank and, when
 * every rank succeeded, rank 0 commits it (sync, rename over the target); otherwise it is
 * removed and the target left as it was. */
typedef struct mpi_out {
    const char *path;
    tn_output *o; /* rank 0 */
    MPI_File fh;
    int opened;  /* fh is open on every rank */
    int failed;  /* a write failed here: later rounds write nothing */
    char tmp[4096];
} mpi_out;
/* Collective: open for a file of size bytes (reserved where the file system can); 0 or the
 * agreed exit code (nothing is left behind on failure). */
int mpi_out_open(mpi_ctx *m, mpi_out *f, const char *path, uint64_t size);
/* Collective: every rank calls it the same number of times, with n = 0 when it has nothing
 * (n < 2^31). 0, or 1 with a pending message. */
int mpi_out_write_all(mpi_out *f, uint64_t offset, const void *buf, size_t n);
/* Rank 0 alone (before or after the collective writes): the header. 0 or 1 as above. */
int mpi_out_write_one(mpi_out *f, uint64_t offset, const void *buf, size_t n);
/* Collective: agree on rc, close, commit (when the file has size bytes) or remove. Returns the
 * agreed exit code. */
int mpi_out_close(mpi_ctx *m, mpi_out *f, int rc, uint64_t size);

/* Collective: units [first, first + count) of one size each, at base + unit * size of f, a
 * chunk of at most chunk units at a time: make() computes one (0, or an exit code after a
 * message), every rank writes its chunk with MPI_File_write_at_all, as many rounds as the
 * largest share needs; round r's outcome is agreed (MPI_Iallreduce) while round r + 1 is
 * computed, and no rank writes round r + 1 after a failure in round r anywhere. Times add up in
 * t. Returns 0 or a local exit code (agree afterwards). */
typedef int (*mpi_make_fn)(void *ctx, uint64_t first, size_t n, void *buf);
int mpi_write_units(mpi_ctx *m, mpi_out *f, uint64_t base, size_t size, uint64_t first,
                    uint64_t count, size_t chunk, mpi_make_fn make, void *ctx, mpi_times *t);

/* Collective: one file of total bytes written by every rank, as teagen-mpi raw, noise and sample
 * write theirs: opened (mpi_out_open), the OS seed's note (mpi_announce with ko, os_seed), rank
 * 0's header of hl bytes (none when hl is 0), this rank's units [first, first + count) of size
 * bytes after it (mpi_write_units, chunk units at a time), closed; with stats, the times under
 * the name what. Creating, reserving, syncing, closing and renaming count as writing. Returns
 * the agreed exit code. */
typedef struct mpi_file_job {
    const char *path, *what;
    const cli_keyopt *ko;
    int os_seed, stats;
    const unsigned char *head;
    size_t hl, size, chunk;
    uint64_t first, count, total;
    mpi_make_fn make;
    void *ctx;
    unsigned threads; /* for the times */
} mpi_file_job;
int mpi_write_file(mpi_ctx *m, const mpi_file_job *j);

/* The commands (each from its name on in argv), returning the exit code on every rank. */
int mpi_cmd_raw(mpi_ctx *m, int argc, char **argv);
int mpi_cmd_noise(mpi_ctx *m, int argc, char **argv);
int mpi_cmd_render(mpi_ctx *m, int argc, char **argv);
int mpi_cmd_sample(mpi_ctx *m, int argc, char **argv);

#endif
