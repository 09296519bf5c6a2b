/* io_file.c - atomic output files (tn__out, the public tn_output), format names and the image
 * dispatcher. */
#define _POSIX_C_SOURCE 200809L
#include "io_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define TN__MAX_LINKS 40 /* as Linux's own limit on a path's links */

tn_status tn__status_from_errno(int err)
{
#ifdef EDQUOT
    if (err == EDQUOT)
        return TN_ERR_DISK_FULL;
#endif
    if (err == ENOSPC)
        return TN_ERR_DISK_FULL;
    if (err == ENOMEM)
        return TN_ERR_NOMEM;
    if (err == ENOENT)
        return TN_ERR_NOT_FOUND;
    if (err == EACCES || err == EPERM)
        return TN_ERR_PERMISSION;
    if (err == EISDIR)
        return TN_ERR_IS_DIRECTORY;
    if (err == ENOTDIR)
        return TN_ERR_NOT_DIRECTORY;
    if (err == EROFS)
        return TN_ERR_READ_ONLY;
    if (err == ENAMETOOLONG)
        return TN_ERR_NAME_TOO_LONG;
    if (err == EPIPE)
        return TN_ERR_NO_READER;
    if (err == EBADF)
        return TN_ERR_BAD_DESCRIPTOR;
    if (err == ELOOP)
        return TN_ERR_SYMLINK_LOOP;
    if (err == EFBIG)
        return TN_ERR_FILE_TOO_LARGE;
    return TN_ERR_IO;
}

/* The process umask, without changing it if possible: umask() can only be read by setting it,
 * and a momentary umask(0) would let another thread create a world-writable file. Linux
 * reports it in /proc/self/status; elsewhere fall back to the set-and-restore pair. */
static mode_t current_umask(void)
{
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    long m = -1;
    if (f) {
        while (fgets(line, sizeof line, f))
            if (strncmp(line, "Umask:", 6) == 0) {
                char *end;
                m = strtol(line + 6, &end, 8);
                if (end == line + 6 || m < 0 || m > 0777)
                    m = -1;
                break;
            }
        fclose(f); /* read-only: nothing to lose on a failed close */
    }
    if (m < 0) {
        mode_t old = umask(077);
        umask(old);
        m = (long)old;
    }
    return (mode_t)(m & 0777);
}

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

static void out_release(tn__out *o)
{
    free(o->tmp);
    free(o->path);
    free(o->target);
    o->tmp = NULL;
    o->path = NULL;
    o->target = NULL;
}

/* A name for one of this process's descriptors: /dev/stdin, /dev/stdout, /dev/stderr,
 * /dev/fd/N or /proc/self/fd/N. Renaming over those would replace a link in /dev (or fail in
 * /proc) instead of writing to the descriptor. Returns 1 and sets *fd for such a name. */
static int descriptor_name(const char *p, int *fd)
{
    static const char *const std_names[] = {"/dev/stdin", "/dev/stdout", "/dev/stderr"};
    static const char *const dirs[] = {"/dev/fd/", "/proc/self/fd/"};
    size_t i;
    for (i = 0; i < 3; i++)
        if (strcmp(p, std_names[i]) == 0) {
            *fd = (int)i;
            return 1;
        }
    for (i = 0; i < 2; i++) {
        size_t n = strlen(dirs[i]);
        const char *q = p + n;
        long v = 0;
        if (strncmp(p, dirs[i], n) != 0 || *q == '\0')
            continue;
        for (; *q >= '0' && *q <= '9'; q++) {
            v = v * 10 + (*q - '0');
            if (v > INT_MAX)
                return 0;
        }
        if (*q != '\0')
            return 0;
        *fd = (int)v;
        return 1;
    }
    return 0;
}

/* The target of the link at `link`, resolved against the link's folder. */
static tn_status read_link(const char *link, off_t size_hint, char **out)
{
    size_t cap = size_hint > 0 ? (size_t)size_hint + 1 : 256, dirlen;
    const char *slash;
    char *buf, *joined;
    ssize_t n;
    for (;;) {
        buf = malloc(cap);
        if (!buf)
            return TN_ERR_NOMEM;
        n = readlink(link, buf, cap);
        if (n < 0) {
            int err = errno;
            free(buf);
            return tn__status_from_errno(err);
        }
        if ((size_t)n < cap)
            break;
        free(buf); /* truncated: the link grew since lstat, or no size was known */
        if (cap > ((size_t)1 << 20))
            return TN_ERR_NAME_TOO_LONG;
        cap *= 2;
    }
    buf[n] = '\0';
    slash = strrchr(link, '/');
    if (buf[0] == '/' || !slash) {
        *out = buf;
        return TN_OK;
    }
    dirlen = (size_t)(slash - link) + 1;
    joined = malloc(dirlen + (size_t)n + 1);
    if (!joined) {
        free(buf);
        return TN_ERR_NOMEM;
    }
    memcpy(joined, link, dirlen);
    memcpy(joined + dirlen, buf, (size_t)n + 1);
    free(buf);
    *out = joined;
    return TN_OK;
}

/* What path leads to, following the links of its last part: a descriptor (*fd >= 0), or the
 * file *target, which *exists (with *st) or not. Links in the folders on the way need no
 * resolving: the temporary file goes into the same folder either way. */
static tn_status resolve(const char *path, int *fd, char **target, int *exists, struct stat *st)
{
    char *cur = dup_str(path), *next = NULL;
    int hops;
    tn_status s;
    *fd = -1;
    *target = NULL;
    *exists = 0;
    if (!cur)
        return TN_ERR_NOMEM;
    for (hops = 0;; hops++) {
        if (descriptor_name(cur, fd)) {
            free(cur);
            return TN_OK;
        }
        if (lstat(cur, st) != 0) {
            int err = errno;
            if (err == ENOENT) { /* a new file (or a missing folder, which the open reports) */
                *target = cur;
                return TN_OK;
            }
            free(cur);
            return tn__status_from_errno(err);
        }
        if (!S_ISLNK(st->st_mode)) {
            *exists = 1;
            *target = cur;
            return TN_OK;
        }
        if (hops == TN__MAX_LINKS) {
            free(cur);
            return TN_ERR_SYMLINK_LOOP;
        }
        s = read_link(cur, st->st_size, &next);
        free(cur);
        if (s != TN_OK)
            return s;
        cur = next;
    }
}

/* Wrap an open descriptor (ours to close) in the output's stream. */
static tn_status adopt_fd(tn__out *o, int fd)
{
    int err;
    o->f = fdopen(fd, "wb");
    if (o->f) {
        o->direct = 1;
        return TN_OK;
    }
    err = errno;
    close(fd);
    return tn__status_from_errno(err);
}

/* A descriptor of this process, written through a duplicate so that closing the output leaves
 * the descriptor itself open. */
static tn_status open_descriptor(tn__out *o, int fd)
{
    int flags = fcntl(fd, F_GETFL), dup;
    if (flags < 0)
        return tn__status_from_errno(errno);
    if ((flags & O_ACCMODE) == O_RDONLY)
        return TN_ERR_BAD_DESCRIPTOR;
    dup = fcntl(fd, F_DUPFD_CLOEXEC, 3);
    if (dup < 0)
        return tn__status_from_errno(errno);
    return adopt_fd(o, dup);
}

/* A non-regular target (terminal, device, FIFO): open it in place. O_NONBLOCK makes opening a
 * FIFO that has no reader fail (ENXIO) instead of hanging; writes then block as usual. */
static tn_status open_direct(const char *target, int fifo, tn__out *o)
{
    int fd = open(target, O_WRONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    int flags, err;
    if (fd < 0) {
        err = errno;
        if (err == ENXIO && fifo)
            return TN_ERR_NO_READER;
        return tn__status_from_errno(err);
    }
    flags = fcntl(fd, F_GETFL);
    if (flags < 0 || fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) < 0) {
        err = errno;
        close(fd);
        return tn__status_from_errno(err);
    }
    return adopt_fd(o, fd);
}

/* A regular or new target: ".<name>.tmp.XXXXXX" in the same folder, so rename() stays within
 * one file system. The name part is shortened so the temporary name fits NAME_MAX. */
static tn_status open_temp(tn__out *o)
{
    const char *t = o->target, *slash = strrchr(t, '/');
    size_t dirlen = slash ? (size_t)(slash - t) + 1 : 0;
    size_t baselen = strlen(t + dirlen);
    int fd, err;
    if (baselen == 0) /* "folder/" names no file */
        return TN_ERR_IS_DIRECTORY;
    if (baselen > 200)
        baselen = 200;
    o->tmp = malloc(dirlen + baselen + 16);
    if (!o->tmp)
        return TN_ERR_NOMEM;
    memcpy(o->tmp, t, dirlen);
    o->tmp[dirlen] = '.';
    memcpy(o->tmp + dirlen + 1, t + dirlen, baselen);
    strcpy(o->tmp + dirlen + 1 + baselen, ".tmp.XXXXXX");
    fd = mkstemp(o->tmp);
    if (fd < 0) {
        err = errno;
        free(o->tmp);
        o->tmp = NULL;
        return tn__status_from_errno(err);
    }
    o->f = fdopen(fd, "wb");
    if (!o->f) {
        err = errno;
        close(fd);
        unlink(o->tmp);
        free(o->tmp);
        o->tmp = NULL;
        return tn__status_from_errno(err);
    }
    return TN_OK;
}

static tn_status out_start(tn__out *o, const char *path)
{
    if (!o)
        return TN_ERR_INVALID_ARGUMENT;
    memset(o, 0, sizeof *o);
    o->err = TN_OK;
    if (!path)
        return TN_ERR_INVALID_ARGUMENT;
    o->path = dup_str(path);
    return o->path ? TN_OK : TN_ERR_NOMEM;
}

tn_status tn__out_open(tn__out *o, const char *path)
{
    struct stat st;
    int fd, exists;
    char *target;
    tn_status s;
    if (path && !*path)
        path = NULL;
    TN_TRY(out_start(o, path));
    s = resolve(path, &fd, &target, &exists, &st);
    if (s == TN_OK) {
        if (fd >= 0) {
            s = open_descriptor(o, fd);
        } else if (exists && S_ISDIR(st.st_mode)) {
            s = TN_ERR_IS_DIRECTORY;
        } else if (exists && !S_ISREG(st.st_mode)) {
            s = open_direct(target, S_ISFIFO(st.st_mode), o);
        } else {
            o->target = target;
            target = NULL;
            o->replace = exists;
            o->mode = exists ? (unsigned)(st.st_mode & 0777) : (unsigned)(0666 & ~current_umask());
            o->uid = exists ? (unsigned long)st.st_uid : 0;
            o->gid = exists ? (unsigned long)st.st_gid : 0;
            s = open_temp(o);
        }
    }
    free(target);
    if (s != TN_OK)
        out_release(o);
    return s;
}

tn_status tn__out_open_fd(tn__out *o, int fd)
{
    tn_status s;
    TN_TRY(out_start(o, ""));
    s = fd >= 0 ? open_descriptor(o, fd) : TN_ERR_BAD_DESCRIPTOR;
    if (s != TN_OK)
        out_release(o);
    return s;
}

tn_status tn__out_write(tn__out *o, const void *p, size_t n)
{
    if (!o)
        return TN_ERR_INVALID_ARGUMENT;
    if (o->err != TN_OK)
        return o->err;
    if (!o->f || (!p && n))
        return TN_ERR_INVALID_ARGUMENT;
    if (n == 0)
        return TN_OK;
    errno = 0;
    if (fwrite(p, 1, n, o->f) != n)
        o->err = errno ? tn__status_from_errno(errno) : TN_ERR_IO;
    return o->err;
}

/* The new file's mode (mkstemp made it 0600) and, replacing another user's file, its owner
 * where we may set it (as sed -i does: not being allowed to is no failure). */
static tn_status set_attributes(tn__out *o, int fd)
{
    if (o->replace && (o->uid != (unsigned long)geteuid() || o->gid != (unsigned long)getegid()) &&
        fchown(fd, (uid_t)o->uid, (gid_t)o->gid) != 0 && errno != EPERM)
        return tn__status_from_errno(errno);
    if (fchmod(fd, (mode_t)o->mode) != 0)
        return tn__status_from_errno(errno);
    return TN_OK;
}

tn_status tn__out_commit(tn__out *o)
{
    tn_status s;
    if (!o)
        return TN_ERR_INVALID_ARGUMENT;
    s = o->err;
    if (!o->f && s == TN_OK)
        s = TN_ERR_INVALID_ARGUMENT;
    if (s == TN_OK && fflush(o->f) != 0)
        s = tn__status_from_errno(errno);
    /* fsync before the rename, or a crash could leave an empty file under the target's name. */
    if (s == TN_OK && !o->direct) {
        s = set_attributes(o, fileno(o->f));
        if (s == TN_OK && fsync(fileno(o->f)) != 0)
            s = tn__status_from_errno(errno);
    }
    if (o->f) {
        if (fclose(o->f) != 0 && s == TN_OK)
            s = tn__status_from_errno(errno);
        o->f = NULL;
    }
    if (s == TN_OK && !o->direct && rename(o->tmp, o->target) != 0)
        s = tn__status_from_errno(errno);
    if (s != TN_OK) {
        tn__out_abort(o);
        return s;
    }
    out_release(o);
    return TN_OK;
}

void tn__out_abort(tn__out *o)
{
    if (!o)
        return;
    if (o->f) {
        fclose(o->f); /* the data is being thrown away: its close status does not matter */
        o->f = NULL;
    }
    if (o->tmp)
        unlink(o->tmp);
    out_release(o);
}

/* ---- the public handle ------------------------------------------------------------------- */

struct tn_output {
    tn__out o;
};

/* A handle for path, or for descriptor fd when path is NULL. */
static tn_status output_new(tn_output **out, const char *path, int fd)
{
    tn_output *h;
    tn_status s;
    if (!out)
        return TN_ERR_INVALID_ARGUMENT;
    *out = NULL;
    h = malloc(sizeof *h);
    if (!h)
        return TN_ERR_NOMEM;
    s = path ? tn__out_open(&h->o, path) : tn__out_open_fd(&h->o, fd);
    if (s != TN_OK) {
        free(h);
        return s;
    }
    *out = h;
    return TN_OK;
}

tn_status tn_output_open(tn_output **out, const char *path)
{
    if (!path || !*path) {
        if (out)
            *out = NULL;
        return TN_ERR_INVALID_ARGUMENT;
    }
    return output_new(out, path, -1);
}

tn_status tn_output_open_fd(tn_output **out, int fd)
{
    return output_new(out, NULL, fd);
}

tn_status tn_output_write(tn_output *o, const void *data, size_t n)
{
    return o ? tn__out_write(&o->o, data, n) : TN_ERR_INVALID_ARGUMENT;
}

tn_status tn_output_commit(tn_output *o)
{
    tn_status s;
    if (!o)
        return TN_ERR_INVALID_ARGUMENT;
    s = tn__out_commit(&o->o);
    free(o);
    return s;
}

void tn_output_abort(tn_output *o)
{
    if (!o)
        return;
    tn__out_abort(&o->o);
    free(o);
}

const char *tn_output_temp_path(const tn_output *o)
{
    return o ? o->o.tmp : NULL;
}

/* ---- formats and dispatch ------------------------------------------------------------------ */

static int ext_is(const char *ext, const char *want)
{
    for (; *ext && *want; ++ext, ++want) {
        char c = *ext;
        if (c >= 'A' && c <= 'Z')
            c = (char)(c - 'A' + 'a');
        if (c != *want)
            return 0;
    }
    return *ext == '\0' && *want == '\0';
}

tn_format tn_format_from_path(const char *path)
{
    const char *dot, *slash;
    if (!path)
        return TN_FORMAT_NONE;
    dot = strrchr(path, '.');
    slash = strrchr(path, '/');
    if (!dot || (slash && dot < slash))
        return TN_FORMAT_NONE;
    ++dot;
    if (ext_is(dot, "png"))
        return TN_FORMAT_PNG;
    if (ext_is(dot, "exr"))
        return TN_FORMAT_EXR;
    if (ext_is(dot, "pgm"))
        return TN_FORMAT_PGM;
    if (ext_is(dot, "npy"))
        return TN_FORMAT_NPY;
    if (ext_is(dot, "raw"))
        return TN_FORMAT_RAW;
    return TN_FORMAT_NONE;
}

/* Sizes and channel counts every format needs; samples * 4 bytes must fit size_t. */
static tn_status check_image(const tn_image *img)
{
    size_t n;
    if (!img || !img->data || img->width == 0 || img->height == 0)
        return TN_ERR_INVALID_ARGUMENT;
    if (img->channels != 1 && img->channels != 3)
        return TN_ERR_INVALID_ARGUMENT;
    n = img->width;
    if (img->height > SIZE_MAX / n)
        return TN_ERR_OVERFLOW;
    n *= img->height;
    if (img->channels > SIZE_MAX / 4 / n)
        return TN_ERR_OVERFLOW;
    return TN_OK;
}

static tn_status check_format(tn_format format, const tn_image *img, unsigned bits)
{
    switch (format) {
    case TN_FORMAT_PNG:
        if (img->width > 0x7FFFFFFFu || img->height > 0x7FFFFFFFu) /* the PNG limit */
            return TN_ERR_OVERFLOW;
        if (img->channels == 3)
            return bits == 8 ? TN_OK : TN_ERR_INVALID_ARGUMENT;
        return bits == 8 || bits == 16 ? TN_OK : TN_ERR_INVALID_ARGUMENT;
    case TN_FORMAT_PGM:
        if (img->channels != 1) /* PGM is grey only */
            return TN_ERR_INVALID_ARGUMENT;
        return bits == 8 || bits == 16 ? TN_OK : TN_ERR_INVALID_ARGUMENT;
    case TN_FORMAT_EXR: /* sizes and the line stride in bytes are int32 */
        if (img->height > (uint32_t)INT32_MAX ||
            img->width > (uint32_t)INT32_MAX / (img->channels * sizeof(float)))
            return TN_ERR_OVERFLOW;
        return TN_OK;
    case TN_FORMAT_NPY:
    case TN_FORMAT_RAW:
        return TN_OK;
    case TN_FORMAT_NONE:
        break;
    }
    return TN_ERR_FORMAT;
}

/* Encode img into o (validated) and report its rows. On failure o is marked failed, so that
 * a commit cannot put a partial file in place. */
static tn_status encode(tn__out *o, tn_format format, const tn_image *img, unsigned bits,
                        const tn_progress *progress)
{
    tn__rows rows;
    tn_status s = TN_ERR_FORMAT;
    rows.p = progress;
    rows.done = 0;
    rows.total = img->height;
    switch (format) {
    case TN_FORMAT_PNG: s = tn__write_png(o, img, bits, &rows); break;
    case TN_FORMAT_EXR: s = tn__write_exr(o, img, &rows); break;
    case TN_FORMAT_PGM: s = tn__write_pgm(o, img, bits, &rows); break;
    case TN_FORMAT_NPY: s = tn__write_npy(o, img, &rows); break;
    case TN_FORMAT_RAW: s = tn__write_raw(o, img, &rows); break;
    case TN_FORMAT_NONE: break;
    }
    if (s != TN_OK) {
        if (o->err == TN_OK)
            o->err = s;
        return s;
    }
    tn__rows_at(&rows, rows.total);
    return TN_OK;
}

tn_status tn_write_image_progress(const char *path, tn_format format, const tn_image *img,
                                  unsigned bits, const tn_progress *progress)
{
    tn__out o;
    tn_status s;
    if (!path || !*path || !img)
        return TN_ERR_INVALID_ARGUMENT;
    if (format == TN_FORMAT_NONE)
        format = tn_format_from_path(path);
    /* Everything is validated before the target is touched. */
    TN_TRY(check_image(img));
    TN_TRY(check_format(format, img, bits));
    TN_TRY(tn__out_open(&o, path));
    s = encode(&o, format, img, bits, progress);
    if (s != TN_OK) {
        tn__out_abort(&o);
        return s;
    }
    return tn__out_commit(&o);
}

tn_status tn_write_image(const char *path, tn_format format, const tn_image *img, unsigned bits)
{
    return tn_write_image_progress(path, format, img, bits, NULL);
}

tn_status tn_output_write_image(tn_output *o, tn_format format, const tn_image *img,
                                unsigned bits, const tn_progress *progress)
{
    tn_status s;
    if (!o || !img)
        return TN_ERR_INVALID_ARGUMENT;
    if (format == TN_FORMAT_NONE)
        format = tn_format_from_path(o->o.path);
    s = check_image(img);
    if (s == TN_OK)
        s = check_format(format, img, bits);
    if (s == TN_OK && o->o.err != TN_OK)
        s = o->o.err;
    if (s != TN_OK) {
        if (o->o.err == TN_OK)
            o->o.err = s;
        return s;
    }
    return encode(&o->o, format, img, bits, progress);
}
