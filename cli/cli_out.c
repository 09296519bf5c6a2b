/* cli_out.c - what every teagen command that writes shares: safe standard descriptors, the one
 * signal handler that removes the current temporary file, guarded outputs, the check of
 * standard output at exit and the progress line. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

/* ---- signals ----------------------------------------------------------------------------- */

/* The temporary file to remove if a signal ends the run. It is copied here (every access
 * volatile, so the handler never sees half a name): the handler may run on any thread, even
 * while the output that owns the name is being freed. A name that mkstemp accepted is shorter
 * than PATH_MAX. */
#define GUARD_MAX 4096
static volatile char guard_path[GUARD_MAX];
static volatile sig_atomic_t guard_on;
/* While an output is being opened its temporary file may exist before its name is here. The
 * opening thread holds the signals, but another thread (an OpenCL runtime's) may take one:
 * the handler then leaves it to the opener, which raises it again once the name is set. */
static volatile sig_atomic_t opening, deferred;

static const int fatal_signals[] = {SIGINT, SIGTERM, SIGHUP};
#define NFATAL (sizeof fatal_signals / sizeof fatal_signals[0])

static void on_fatal(int sig)
{
    char path[GUARD_MAX];
    sigset_t set;
    size_t i;
    if (opening) {
        deferred = sig;
        return;
    }
    if (guard_on) {
        for (i = 0; i < GUARD_MAX - 1 && guard_path[i]; i++)
            path[i] = guard_path[i];
        path[i] = '\0';
        unlink(path);
    }
    /* Die of the signal itself, so the parent sees what happened. */
    signal(sig, SIG_DFL);
    sigemptyset(&set);
    sigaddset(&set, sig);
    sigprocmask(SIG_UNBLOCK, &set, NULL);
    raise(sig);
}

static void block_fatal(sigset_t *old);

static void guard_set(const char *tmp)
{
    size_t i, n = tmp ? strlen(tmp) : 0;
    guard_on = 0;
    if (n == 0 || n >= GUARD_MAX)
        return;
    for (i = 0; i <= n; i++)
        guard_path[i] = tmp[i];
    guard_on = 1;
}

void cli_guard_temp(const char *path)
{
    sigset_t old;
    block_fatal(&old);
    guard_set(path);
    sigprocmask(SIG_SETMASK, &old, NULL);
}

static void block_fatal(sigset_t *old)
{
    sigset_t set;
    size_t i;
    sigemptyset(&set);
    for (i = 0; i < NFATAL; i++)
        sigaddset(&set, fatal_signals[i]);
    sigprocmask(SIG_BLOCK, &set, old);
}

void cli_process_init(void)
{
    struct sigaction sa, old;
    size_t i;
    int fd;
    /* A closed 0, 1 or 2 would be handed to the next open(): an output file could become
     * "stderr" and receive our messages. /dev/null read-only keeps writes to them failing. */
    for (fd = 0; fd <= 2; fd++) {
        int got;
        if (fcntl(fd, F_GETFD) >= 0 || errno != EBADF)
            continue;
        got = open("/dev/null", O_RDONLY);
        if (got != fd)
            _exit(CLI_FAIL); /* nothing safe to print to */
    }
    memset(&sa, 0, sizeof sa);
    sigemptyset(&sa.sa_mask);
    sa.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &sa, NULL);
    sa.sa_handler = on_fatal;
    sa.sa_flags = SA_RESTART; /* a deferred signal returns: interrupt no call for it */
    for (i = 0; i < NFATAL; i++)
        sigaddset(&sa.sa_mask, fatal_signals[i]);
    for (i = 0; i < NFATAL; i++)
        if (sigaction(fatal_signals[i], NULL, &old) == 0 && old.sa_handler != SIG_IGN)
            sigaction(fatal_signals[i], &sa, NULL);
}

/* ---- outputs ----------------------------------------------------------------------------- */

tn_status cli_output_open(tn_output **o, const char *path)
{
    sigset_t old;
    tn_status st;
    /* Held from mkstemp until the name is registered, so no signal falls in between. */
    block_fatal(&old);
    opening = 1;
    if (strcmp(path, "-") == 0)
        st = tn_output_open_fd(o, STDOUT_FILENO);
    else
        st = tn_output_open(o, path);
    if (st == TN_OK)
        guard_set(tn_output_temp_path(*o));
    opening = 0;
    sigprocmask(SIG_SETMASK, &old, NULL);
    if (deferred) /* now the handler knows what to remove */
        raise(deferred);
    return st;
}

/* Signals are not held here: a signal during the sync removes the temporary file and the
 * target stays as it was; one after the rename finds no file under the old name. */
tn_status cli_output_commit(tn_output *o)
{
    tn_status st = tn_output_commit(o);
    guard_on = 0;
    return st;
}

void cli_output_abort(tn_output *o)
{
    tn_output_abort(o);
    guard_on = 0;
}

const char *cli_strerror(int err)
{
    static char buf[128];
    const char *m;
    size_t n;
    /* the two the library words differently from libc */
    if (err == EBADF)
        return tn_strerror(TN_ERR_BAD_DESCRIPTOR);
    if (err == EPIPE)
        return tn_strerror(TN_ERR_NO_READER);
    m = strerror(err);
    n = strlen(m);
    if (n >= sizeof buf)
        n = sizeof buf - 1;
    memcpy(buf, m, n);
    buf[n] = '\0';
    if (buf[0] >= 'A' && buf[0] <= 'Z' && !(buf[1] >= 'A' && buf[1] <= 'Z'))
        buf[0] = (char)(buf[0] - 'A' + 'a'); /* not an acronym ("EOF ...") */
    return buf;
}

int cli_output_fail(const char *path, tn_status st)
{
    return cli_fail("%s: %s", strcmp(path, "-") == 0 ? "standard output" : path,
                    tn_strerror(st));
}

int cli_refuse_terminal(int force)
{
    if (!force && isatty(STDOUT_FILENO))
        return cli_usage("stdout is a terminal; use -o FILE or pipe it (--force writes there)");
    return CLI_OK;
}

/* ---- standard output at exit ------------------------------------------------------------- */

/* A pipe or FIFO whose reader is gone (poll says POLLERR for it on Linux). */
static int reader_gone(int fd)
{
    struct stat st;
    struct pollfd p;
    if (fstat(fd, &st) != 0 || !S_ISFIFO(st.st_mode))
        return 0;
    p.fd = fd;
    p.events = POLLOUT;
    p.revents = 0;
    return poll(&p, 1, 0) == 1 && (p.revents & POLLERR);
}

int cli_exit(int rc)
{
    int err = 0;
    errno = 0;
    if (fflush(stdout) != 0)
        err = errno ? errno : EIO;
    else if (ferror(stdout))
        err = EIO; /* an earlier write failed; its errno is gone */
    if (!err || err == EPIPE || reader_gone(STDOUT_FILENO))
        return rc;
    if (rc != CLI_OK) /* already failed, and said why */
        return rc;
    return cli_fail("standard output: %s", cli_strerror(err));
}

/* ---- progress ---------------------------------------------------------------------------- */

static double now(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0)
        return 0.0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_progress_begin(cli_progress *p, const char *label)
{
    const char *env = getenv("TEAGEN_PROGRESS_AFTER");
    float after;
    memset(p, 0, sizeof *p);
    p->on = isatty(STDERR_FILENO);
    p->after = env && cli_parse_float(env, &after) == 0 && after >= 0.0f ? after : 1.0;
    p->t0 = now();
    cli_progress_label(p, label);
}

void cli_progress_label(cli_progress *p, const char *label)
{
    snprintf(p->label, sizeof p->label, "%s", label);
}

void cli_progress_report(void *ctx, uint64_t done, uint64_t total)
{
    cli_progress *p = ctx;
    char line[160];
    double t = now(), pct;
    int n;
    if (!p->on || t - p->t0 < p->after)
        return;
    if (p->shown && t - p->last < 0.2 && done < total) /* a few redraws a second */
        return;
    pct = total ? 100.0 * (double)done / (double)total : 100.0;
    n = snprintf(line, sizeof line, "teagen: %s: %3.0f%% (%.1f s)", p->label, pct, t - p->t0);
    if (n < 0)
        return;
    if (n >= (int)sizeof line)
        n = (int)sizeof line - 1;
    fprintf(stderr, "\r%s%*s", line, p->width > n ? p->width - n : 0, "");
    p->width = n;
    p->shown = 1;
    p->last = t;
}

tn_progress cli_progress_fn(cli_progress *p)
{
    tn_progress pr;
    pr.fn = cli_progress_report;
    pr.ctx = p;
    return pr;
}

void cli_progress_end(cli_progress *p)
{
    if (p->shown)
        fprintf(stderr, "\r%*s\r", p->width, "");
    p->shown = 0;
    p->width = 0;
}
