/* _core.c - teanoise._core: the C core seen from Python. The public Python API (src/teanoise)
 * checks and converts arguments; this module keeps the checks that guard memory and turns every
 * tn_status into an exception with tn_strerror's text. The bulk work runs with the GIL
 * released. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>
#include <numpy/random/bitgen.h>

#include <errno.h>
#include <string.h>

#include "teanoise.h"

#ifndef TN_PY_HAVE_DIST
#define TN_PY_HAVE_DIST 0
#endif

/* ---- errors ------------------------------------------------------------------------------ */

/* The errno behind a file status, so that OSError picks its subclass (FileNotFoundError,
 * PermissionError, ...); 0 for the others. */
static int status_errno(tn_status st)
{
    switch (st) {
    case TN_ERR_DISK_FULL: return ENOSPC;
    case TN_ERR_NOT_FOUND: return ENOENT;
    case TN_ERR_PERMISSION: return EACCES;
    case TN_ERR_IS_DIRECTORY: return EISDIR;
    case TN_ERR_NOT_DIRECTORY: return ENOTDIR;
    case TN_ERR_READ_ONLY: return EROFS;
    case TN_ERR_NAME_TOO_LONG: return ENAMETOOLONG;
    case TN_ERR_NO_READER: return EPIPE;
    case TN_ERR_BAD_DESCRIPTOR: return EBADF;
    case TN_ERR_SYMLINK_LOOP: return ELOOP;
    case TN_ERR_FILE_TOO_LARGE: return EFBIG;
    default: return 0;
    }
}

/* Bad arguments are ValueError, file trouble OSError, a part not built NotImplementedError; the
 * status number rides along as the exception's `status` attribute. */
static PyObject *status_type(tn_status st)
{
    if (status_errno(st) != 0)
        return PyExc_OSError;
    switch (st) {
    case TN_ERR_INVALID_ARGUMENT:
    case TN_ERR_ROUNDS:
    case TN_ERR_OVERFLOW:
    case TN_ERR_FORMAT: return PyExc_ValueError;
    case TN_ERR_NOMEM: return PyExc_MemoryError;
    case TN_ERR_IO:
    case TN_ERR_LIBPNG:
    case TN_ERR_OPENEXR: return PyExc_OSError;
    case TN_ERR_UNSUPPORTED: return PyExc_NotImplementedError;
    default: return PyExc_RuntimeError;
    }
}

static PyObject *raise_text(tn_status st, const char *text)
{
    PyObject *type = status_type(st), *exc, *code;
    int err = status_errno(st);
    /* OSError(errno, text) becomes the subclass of that errno, with .errno and .strerror. */
    if (err != 0)
        exc = PyObject_CallFunction(type, "is", err, text);
    else
        exc = PyObject_CallFunction(type, "s", text);
    if (!exc)
        return NULL;
    code = PyLong_FromLong((long)st);
    if (!code || PyObject_SetAttrString(exc, "status", code) < 0) {
        Py_XDECREF(code);
        Py_DECREF(exc);
        return NULL;
    }
    Py_DECREF(code);
    PyErr_SetObject((PyObject *)Py_TYPE(exc), exc);
    Py_DECREF(exc);
    return NULL;
}

static PyObject *raise_status(tn_status st, const char *what)
{
    char text[256];
    PyOS_snprintf(text, sizeof text, "%s: %s", what, tn_strerror(st));
    return raise_text(st, text);
}

/* ---- argument converters (PyArg "O&") ---------------------------------------------------- */

static int conv_u64(PyObject *o, void *out)
{
    unsigned long long v;
    if (!PyLong_Check(o)) {
        PyErr_SetString(PyExc_TypeError, "expected an integer");
        return 0;
    }
    v = PyLong_AsUnsignedLongLong(o);
    if (v == (unsigned long long)-1 && PyErr_Occurred()) {
        PyErr_SetString(PyExc_ValueError, "expected an integer 0..2**64-1");
        return 0;
    }
    *(uint64_t *)out = (uint64_t)v;
    return 1;
}

static int conv_u32(PyObject *o, void *out)
{
    uint64_t v;
    if (!conv_u64(o, &v))
        return 0;
    if (v > UINT32_MAX) {
        PyErr_SetString(PyExc_ValueError, "expected an integer 0..2**32-1");
        return 0;
    }
    *(uint32_t *)out = (uint32_t)v;
    return 1;
}

static int conv_uint(PyObject *o, void *out)
{
    uint32_t v;
    if (!conv_u32(o, &v))
        return 0;
    *(unsigned *)out = (unsigned)v;
    return 1;
}

/* A key: a sequence of four 32-bit words, word 0 first. */
static int conv_key(PyObject *o, void *out)
{
    tn_key *k = out;
    PyObject *seq = PySequence_Fast(o, "a key is four 32-bit words");
    Py_ssize_t i;
    if (!seq)
        return 0;
    if (PySequence_Fast_GET_SIZE(seq) != 4) {
        Py_DECREF(seq);
        PyErr_SetString(PyExc_ValueError, "a key is four 32-bit words");
        return 0;
    }
    for (i = 0; i < 4; i++)
        if (!conv_u32(PySequence_Fast_GET_ITEM(seq, i), &k->k[i])) {
            Py_DECREF(seq);
            return 0;
        }
    Py_DECREF(seq);
    return 1;
}

static PyObject *key_tuple(const tn_key *k)
{
    return Py_BuildValue("(kkkk)", (unsigned long)k->k[0], (unsigned long)k->k[1],
                         (unsigned long)k->k[2], (unsigned long)k->k[3]);
}

/* Noise parameters: (key, rounds, octaves, lacunarity, gain, period, (px, py, pz, pw), fractal,
 * weighted, pingpong, warp_amp, warp_freq, warp_octaves, derivative, cell_return, distance,
 * jitter), checked by the library. */
static int conv_params(PyObject *o, void *out)
{
    tn_noise_params *p = out;
    tn_status st;
    unsigned fractal, cell_return, distance;
    tn_noise_params_default(p);
    if (!PyArg_ParseTuple(o, "O&O&O&ffO&(O&O&O&O&)O&ffffO&O&O&O&f;noise parameters", conv_key,
                          &p->key, conv_uint, &p->rounds, conv_uint, &p->octaves, &p->lacunarity,
                          &p->gain, conv_u32, &p->period, conv_u32, &p->periods[0], conv_u32,
                          &p->periods[1], conv_u32, &p->periods[2], conv_u32, &p->periods[3],
                          conv_uint, &fractal, &p->weighted, &p->pingpong, &p->warp_amp,
                          &p->warp_freq, conv_uint, &p->warp_octaves, conv_uint,
                          &p->derivative, conv_uint, &cell_return, conv_uint, &distance,
                          &p->jitter))
        return 0;
    p->fractal = (tn_fractal)(fractal > 4u ? 99u : fractal);
    p->cell_return = (tn_cell_return)(cell_return > 3u ? 99u : cell_return);
    p->distance = (tn_distance)(distance > 2u ? 99u : distance);
    st = tn_noise_params_check(p);
    if (st != TN_OK) {
        raise_status(st, "noise parameters");
        return 0;
    }
    return 1;
}

/* Any tn_noise_kind value; the library says which it computes (TN_ERR_UNSUPPORTED). */
static int conv_kind(PyObject *o, void *out)
{
    long v = PyLong_AsLong(o);
    if (v == -1 && PyErr_Occurred())
        return 0;
    if (v < 0 || v >= TN_NOISE_KIND_COUNT) {
        PyErr_SetString(PyExc_ValueError, "unknown noise kind");
        return 0;
    }
    *(tn_noise_kind *)out = (tn_noise_kind)v;
    return 1;
}

static int rounds_ok(unsigned r)
{
    return r >= TN_ROUNDS_MIN && r <= TN_ROUNDS_MAX;
}

/* Blocks of two words x, y into 64-bit values x | y << 32 (in place: already so on
 * little-endian hosts, which numpy's header names at compile time). */
static void words_to_blocks(uint64_t *b, size_t n)
{
#if NPY_BYTE_ORDER == NPY_LITTLE_ENDIAN
    (void)b;
    (void)n;
#else
    size_t i;
    for (i = 0; i < n; i++) {
        uint32_t w[2];
        memcpy(w, &b[i], 8);
        b[i] = (uint64_t)w[1] << 32 | w[0];
    }
#endif
}

/* ---- the BitGenerator's core ------------------------------------------------------------- */

/* Blocks per refill: 8 KiB, in L1, many vector steps per call of the fill. */
#define TEA_BUF 1024

/* buf holds blocks s.counter .. s.counter + len - 1 (len is 0 or TEA_BUF) and next points at
 * the first unused one, so the next 64-bit value is block s.counter + (next - buf) (mod 2^64).
 * A pointer that runs up to end keeps the per-value path to a load, a compare and a store of
 * state, with no stack frame (the refill is a tail call): numpy calls it once per value.
 * has_uint32 / uinteger follow numpy's own bit generators: a 32-bit draw takes word x of a
 * fresh block and keeps y for the next one. buf is the 64-byte-aligned start of store, so
 * that the vector fill's stores never split a cache line. */
typedef struct TeaCore {
    PyObject_HEAD
    const uint64_t *next, *end;
    tn_stream s;
    size_t len;
    int has_uint32;
    uint32_t uinteger;
    bitgen_t bitgen;
    PyObject *capsule;
    uint64_t *buf;
    uint64_t store[TEA_BUF + 8];
} TeaCore;

static uint64_t tea_counter(const TeaCore *t)
{
    return t->s.counter + (uint64_t)(t->next - t->buf);
}

/* TN_LINE: a per-value function starts a 64-byte line, so that the whole leaf (under 64
 * bytes) is one instruction-fetch line; left to the linker, tea_next_double straddled two, and
 * numpy's loop ran slower by an amount that changed from build to build. */
#if defined(__GNUC__)
#define TN_COLD __attribute__((noinline, cold))
#define TN_LIKELY(x) __builtin_expect(!!(x), 1)
#define TN_LINE __attribute__((aligned(64)))
#else
#define TN_COLD
#define TN_LIKELY(x) (x)
#define TN_LINE
#endif

/* The next TEA_BUF blocks into buf; the first of them is returned and consumed. Rounds are
 * checked whenever they are set and buf is never NULL, so the fill cannot fail. Out of line,
 * so that the per-value paths below stay leaves. */
static TN_COLD uint64_t tea_refill(TeaCore *t)
{
    t->s.counter += (uint64_t)t->len;
    (void)tn_fill_u32(&t->s, 0, (uint32_t *)(void *)t->buf, 2 * TEA_BUF, 1);
    words_to_blocks(t->buf, TEA_BUF);
    t->len = TEA_BUF;
    t->end = t->buf + TEA_BUF;
    t->next = t->buf + 1;
    return t->buf[0];
}

/* The same 53 bits as tn_fill_double (tn_u64_to_double, written out here so that the
 * per-value call inlines it). */
static double block_double(uint64_t v)
{
    return (double)(v >> 11) * 0x1p-53;
}

static TN_COLD double tea_refill_double(TeaCore *t)
{
    return block_double(tea_refill(t));
}

TN_LINE static uint64_t tea_next64(void *st)
{
    TeaCore *t = st;
    const uint64_t *p = t->next;
    if (TN_LIKELY(p != t->end)) {
        t->next = p + 1;
        return *p;
    }
    return tea_refill(t);
}

TN_LINE static double tea_next_double(void *st)
{
    TeaCore *t = st;
    const uint64_t *p = t->next;
    if (TN_LIKELY(p != t->end)) {
        t->next = p + 1;
        return block_double(*p);
    }
    return tea_refill_double(t);
}

TN_LINE static uint32_t tea_next32(void *st)
{
    TeaCore *t = st;
    uint64_t v;
    if (t->has_uint32) {
        t->has_uint32 = 0;
        return t->uinteger;
    }
    v = tea_next64(t);
    t->has_uint32 = 1;
    t->uinteger = (uint32_t)(v >> 32);
    return (uint32_t)v;
}

static void tea_set(TeaCore *t, const tn_key *key, unsigned rounds, uint64_t counter)
{
    t->s.key = *key;
    t->s.rounds = rounds;
    t->s.counter = counter;
    t->len = 0;
    t->next = t->end = t->buf;
}

static int TeaCore_init(TeaCore *t, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"key", "rounds", "counter", NULL};
    tn_key key;
    unsigned rounds;
    uint64_t counter;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O&O&O&", kwlist, conv_key, &key, conv_uint,
                                     &rounds, conv_u64, &counter))
        return -1;
    if (!rounds_ok(rounds)) {
        raise_status(TN_ERR_ROUNDS, "TEA");
        return -1;
    }
    tea_set(t, &key, rounds, counter);
    t->has_uint32 = 0;
    t->uinteger = 0;
    return 0;
}

static PyObject *TeaCore_new(PyTypeObject *type, PyObject *args, PyObject *kw)
{
    TeaCore *t = (TeaCore *)type->tp_alloc(type, 0);
    (void)args;
    (void)kw;
    if (!t)
        return NULL;
    t->s.key = TN_KEY_FIXED;
    t->s.rounds = TN_ROUNDS_STREAM_DEFAULT;
    t->buf = t->store + ((64 - ((uintptr_t)t->store & 63)) & 63) / sizeof *t->store;
    t->next = t->end = t->buf;
    t->bitgen.state = t;
    t->bitgen.next_uint64 = tea_next64;
    t->bitgen.next_uint32 = tea_next32;
    t->bitgen.next_double = tea_next_double;
    t->bitgen.next_raw = tea_next64;
    /* The capsule points into this object; Generator keeps the Python TEA (and so this) alive
     * for as long as it uses the pointer. */
    t->capsule = PyCapsule_New(&t->bitgen, "BitGenerator", NULL);
    if (!t->capsule) {
        Py_DECREF(t);
        return NULL;
    }
    return (PyObject *)t;
}

static void TeaCore_dealloc(TeaCore *t)
{
    Py_XDECREF(t->capsule);
    Py_TYPE(t)->tp_free((PyObject *)t);
}

static PyObject *TeaCore_get_state(TeaCore *t, PyObject *unused)
{
    PyObject *key = key_tuple(&t->s.key);
    (void)unused;
    if (!key)
        return NULL;
    return Py_BuildValue("(NIKik)", key, t->s.rounds, (unsigned long long)tea_counter(t),
                         t->has_uint32, (unsigned long)t->uinteger);
}

static PyObject *TeaCore_set_state(TeaCore *t, PyObject *args)
{
    tn_key key;
    unsigned rounds;
    uint64_t counter;
    int has;
    uint32_t uinteger;
    if (!PyArg_ParseTuple(args, "O&O&O&pO&", conv_key, &key, conv_uint, &rounds, conv_u64,
                          &counter, &has, conv_u32, &uinteger))
        return NULL;
    if (!rounds_ok(rounds))
        return raise_status(TN_ERR_ROUNDS, "state");
    tea_set(t, &key, rounds, counter);
    t->has_uint32 = has;
    t->uinteger = uinteger;
    Py_RETURN_NONE;
}

/* Move the next block by delta (mod 2^64) from where it is now; the kept 32-bit half goes, as
 * in numpy's Philox. */
static PyObject *TeaCore_advance(TeaCore *t, PyObject *args)
{
    uint64_t delta;
    if (!PyArg_ParseTuple(args, "O&", conv_u64, &delta))
        return NULL;
    tea_set(t, &t->s.key, t->s.rounds, tea_counter(t) + delta);
    t->has_uint32 = 0;
    t->uinteger = 0;
    Py_RETURN_NONE;
}

/* The next n 64-bit values into out (a writable, aligned, contiguous uint64 array): what is left
 * of the buffer, then the rest straight from the vector fill, on `threads` threads. */
static PyObject *TeaCore_fill_raw(TeaCore *t, PyObject *args)
{
    PyArrayObject *out;
    unsigned threads;
    uint64_t *o;
    size_t n, take;
    tn_status st = TN_OK;
    if (!PyArg_ParseTuple(args, "O!O&", &PyArray_Type, &out, conv_uint, &threads))
        return NULL;
    if (PyArray_TYPE(out) != NPY_UINT64 || !PyArray_ISCARRAY(out)) {
        PyErr_SetString(PyExc_ValueError, "out must be a writable C-contiguous uint64 array");
        return NULL;
    }
    o = PyArray_DATA(out);
    n = (size_t)PyArray_SIZE(out);
    Py_BEGIN_ALLOW_THREADS
    take = (size_t)(t->end - t->next);
    if (take > n)
        take = n;
    memcpy(o, t->next, take * sizeof *o);
    t->next += take;
    if (n > take) {
        tn_stream s = t->s;
        s.counter = tea_counter(t);
        /* 2 * (n - take) words: n is an array size, far below 2^62. */
        st = tn_fill_u32(&s, 0, (uint32_t *)(void *)(o + take), 2 * (n - take), threads);
        if (st == TN_OK) {
            words_to_blocks(o + take, n - take);
            tea_set(t, &t->s.key, t->s.rounds, s.counter + (uint64_t)(n - take));
        }
    }
    Py_END_ALLOW_THREADS
    if (st != TN_OK)
        return raise_status(st, "random_raw");
    Py_RETURN_NONE;
}

/* The next out.size values of Generator(TEA).random into out, in bulk: float64 (a block a value,
 * as tea_next_double) or float32 (a word a value, as numpy's next_float over tea_next32: the kept
 * word first, then x and y of each block, the last block's y kept when the count ends inside
 * it; uinteger keeps the last y taken, as there). What is left of the buffer goes first, the
 * rest comes from tn_fill_double or tn_fill_float, and the state ends where the per-value calls
 * would leave it. */
static PyObject *TeaCore_fill_random(TeaCore *t, PyObject *args)
{
    PyArrayObject *out;
    unsigned threads;
    size_t n, i = 0, k, take;
    tn_status st = TN_OK;
    int f64;
    if (!PyArg_ParseTuple(args, "O!O&", &PyArray_Type, &out, conv_uint, &threads))
        return NULL;
    f64 = PyArray_TYPE(out) == NPY_FLOAT64;
    if ((!f64 && PyArray_TYPE(out) != NPY_FLOAT32) || !PyArray_ISCARRAY(out)) {
        PyErr_SetString(PyExc_ValueError,
                        "out must be a writable C-contiguous float64 or float32 array");
        return NULL;
    }
    n = (size_t)PyArray_SIZE(out);
    Py_BEGIN_ALLOW_THREADS
    if (f64) {
        double *o = PyArray_DATA(out);
        take = (size_t)(t->end - t->next);
        if (take > n)
            take = n;
        for (k = 0; k < take; k++)
            o[k] = block_double(t->next[k]);
        t->next += take;
        if (n > take) {
            tn_stream s = t->s;
            s.counter = tea_counter(t);
            st = tn_fill_double(&s, 0, o + take, n - take, threads);
            if (st == TN_OK)
                tea_set(t, &t->s.key, t->s.rounds, s.counter + (uint64_t)(n - take));
        }
    } else {
        float *o = PyArray_DATA(out);
        size_t whole;
        if (t->has_uint32 && n > 0) {
            o[i++] = tn_u32_to_float(t->uinteger);
            t->has_uint32 = 0;
        }
        whole = (n - i) / 2;
        take = (size_t)(t->end - t->next);
        if (take > whole)
            take = whole;
        for (k = 0; k < take; k++) {
            o[i++] = tn_u32_to_float((uint32_t)t->next[k]);
            o[i++] = tn_u32_to_float((uint32_t)(t->next[k] >> 32));
        }
        t->next += take;
        if (take > 0)
            t->uinteger = (uint32_t)(t->next[-1] >> 32);
        if (whole > take) {
            tn_stream s = t->s;
            size_t m = 2 * (whole - take);
            s.counter = tea_counter(t);
            st = tn_fill_float(&s, 0, o + i, m, threads);
            if (st == TN_OK) {
                tea_set(t, &t->s.key, t->s.rounds, s.counter + (uint64_t)(whole - take));
                t->uinteger = tn_stream_word(&s, m - 1);
                i += m;
            }
        }
        if (st == TN_OK && i < n) {
            uint64_t v = tea_next64(t);
            o[i] = tn_u32_to_float((uint32_t)v);
            t->has_uint32 = 1;
            t->uinteger = (uint32_t)(v >> 32);
        }
    }
    Py_END_ALLOW_THREADS
    if (st != TN_OK)
        return raise_status(st, "random");
    Py_RETURN_NONE;
}

/* numpy's BitGenerator._benchmark: cnt per-value calls of next_uint64 (or next_double), the
 * loop numpy times; the state moves on as they would move it. */
static PyObject *TeaCore_benchmark(TeaCore *t, PyObject *args)
{
    Py_ssize_t cnt, i;
    int dbl;
    if (!PyArg_ParseTuple(args, "np", &cnt, &dbl))
        return NULL;
    Py_BEGIN_ALLOW_THREADS
    for (i = 0; i < cnt; i++) {
        if (dbl)
            (void)t->bitgen.next_double(t->bitgen.state);
        else
            (void)t->bitgen.next_uint64(t->bitgen.state);
    }
    Py_END_ALLOW_THREADS
    Py_RETURN_NONE;
}

static PyObject *TeaCore_get_capsule(TeaCore *t, void *closure)
{
    (void)closure;
    Py_INCREF(t->capsule);
    return t->capsule;
}

static PyMethodDef TeaCore_methods[] = {
    {"get_state", (PyCFunction)TeaCore_get_state, METH_NOARGS,
     "(key words, rounds, next block, has_uint32, uinteger)"},
    {"set_state", (PyCFunction)TeaCore_set_state, METH_VARARGS,
     "set_state(key, rounds, counter, has_uint32, uinteger)"},
    {"advance", (PyCFunction)TeaCore_advance, METH_VARARGS, "advance(delta): blocks mod 2**64"},
    {"fill_raw", (PyCFunction)TeaCore_fill_raw, METH_VARARGS,
     "fill_raw(out, threads): the next out.size 64-bit values"},
    {"fill_random", (PyCFunction)TeaCore_fill_random, METH_VARARGS,
     "fill_random(out, threads): the next out.size values of Generator(TEA).random"},
    {"benchmark", (PyCFunction)TeaCore_benchmark, METH_VARARGS,
     "benchmark(cnt, double): cnt calls of next_uint64 or next_double"},
    {NULL, NULL, 0, NULL}};

static PyGetSetDef TeaCore_getset[] = {
    {"capsule", (getter)TeaCore_get_capsule, NULL, "the bitgen_t capsule", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

static PyTypeObject TeaCoreType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "teanoise._core.TeaCore",
    .tp_basicsize = sizeof(TeaCore),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "TeaCore(key, rounds, counter): the buffered stream behind teanoise.TEA",
    .tp_new = TeaCore_new,
    .tp_init = (initproc)TeaCore_init,
    .tp_dealloc = (destructor)TeaCore_dealloc,
    .tp_methods = TeaCore_methods,
    .tp_getset = TeaCore_getset,
};

/* ---- outputs ----------------------------------------------------------------------------- */

/* The bytes object for n bytes of stream s from offset, after the checks that come before the
 * allocation, with the library's own statuses (NULL with the exception set). */
static PyObject *stream_bytes_new(const tn_stream *s, uint64_t offset, uint64_t n)
{
    if (n > (uint64_t)PY_SSIZE_T_MAX)
        return raise_status(TN_ERR_OVERFLOW, "stream_bytes");
    if (!rounds_ok(s->rounds))
        return raise_status(TN_ERR_ROUNDS, "stream_bytes");
    if (n > 0 && offset > UINT64_MAX - (n - 1))
        return raise_status(TN_ERR_OVERFLOW, "stream_bytes");
    return PyBytes_FromStringAndSize(NULL, (Py_ssize_t)n);
}

/* A filled output (a new reference) returned, or on failure dropped for the exception of st. */
static PyObject *filled(PyObject *out, tn_status st, const char *what)
{
    if (st == TN_OK)
        return out;
    Py_DECREF(out);
    return raise_status(st, what);
}

/* ---- streams and keys -------------------------------------------------------------------- */

static PyObject *py_fill_bytes(PyObject *self, PyObject *args)
{
    tn_stream s;
    uint64_t offset, n;
    unsigned threads;
    PyObject *out;
    tn_status st;
    (void)self;
    if (!PyArg_ParseTuple(args, "O&O&O&O&O&O&", conv_key, &s.key, conv_uint, &s.rounds, conv_u64,
                          &s.counter, conv_u64, &offset, conv_u64, &n, conv_uint, &threads))
        return NULL;
    if (!(out = stream_bytes_new(&s, offset, n)))
        return NULL;
    /* Not yet visible to any other thread: safe to fill without the GIL. */
    Py_BEGIN_ALLOW_THREADS
    st = tn_fill_bytes(&s, offset, PyBytes_AS_STRING(out), (size_t)n, threads);
    Py_END_ALLOW_THREADS
    return filled(out, st, "stream_bytes");
}

static PyObject *py_generate_key(PyObject *self, PyObject *args)
{
    tn_key ik, k;
    uint32_t d0, d1;
    (void)self;
    if (!PyArg_ParseTuple(args, "O&O&O&", conv_key, &ik, conv_u32, &d0, conv_u32, &d1))
        return NULL;
    k = tn_generate_key(ik, d0, d1);
    return key_tuple(&k);
}

static PyObject *py_device_id(PyObject *self, PyObject *args)
{
    const char *identity;
    (void)self;
    if (!PyArg_ParseTuple(args, "s", &identity))
        return NULL;
    return PyLong_FromUnsignedLong((unsigned long)tn_device_id(identity));
}

static PyObject *py_key_parse(PyObject *self, PyObject *args)
{
    const char *text;
    tn_key k;
    tn_status st;
    (void)self;
    if (!PyArg_ParseTuple(args, "s", &text))
        return NULL;
    st = tn_key_parse(text, &k);
    if (st != TN_OK)
        return raise_status(st, "key: expected \"fixed\", 32 hex digits or an integer");
    return key_tuple(&k);
}

static PyObject *py_key_format(PyObject *self, PyObject *args)
{
    tn_key k;
    char hex[33];
    (void)self;
    if (!PyArg_ParseTuple(args, "O&", conv_key, &k))
        return NULL;
    tn_key_format(&k, hex);
    return PyUnicode_FromString(hex);
}

static PyObject *py_fixed_key(PyObject *self, PyObject *unused)
{
    (void)self;
    (void)unused;
    return key_tuple(&TN_KEY_FIXED);
}

/* ---- noise ------------------------------------------------------------------------------- */

/* tn_noise_fill's limits are checked before the image is allocated. */

/* (kind, params, width, height, x0, y0, dx, dy, dims, z, w, threads, out): the origin (x0, y0,
 * z, w) in double precision, split by tn_grid_origin into cell offsets and float remainders;
 * for simplex noise, whose skewed lattice takes no cell offsets, kept in float, as teagen
 * noise does. */

static int grid_args(PyObject *args, tn_noise_params *p, tn_noise_kind *kind, tn_grid *g,
                     unsigned *threads, PyObject **out)
{
    double x0, y0, z, w;
    tn_status st;
    *g = tn_grid_make(1, 1, 1.0f);
    if (!PyArg_ParseTuple(args, "O&O&O&O&ddffiddO&O", conv_kind, kind, conv_params, p, conv_u32,
                          &g->width, conv_u32, &g->height, &x0, &y0, &g->dx, &g->dy, &g->dims,
                          &z, &w, conv_uint, threads, out))
        return 0;
    if (g->dims < 2 || g->dims > 4) {
        PyErr_SetString(PyExc_ValueError, "dims must be 2, 3 or 4");
        return 0;
    }
    if (g->width == 0 || g->height == 0) {
        raise_status(TN_ERR_INVALID_ARGUMENT, "noise_grid: width and height must be positive");
        return 0;
    }
    if (g->width > TN_GRID_SIDE_MAX || g->height > TN_GRID_SIDE_MAX ||
        (uint64_t)g->width * g->height > TN_GRID_SAMPLES_MAX) {
        raise_status(TN_ERR_OVERFLOW, "noise_grid: at most 2**24 a side, 2**34 samples");
        return 0;
    }
    if ((st = tn_grid_origin(g, x0, y0, z, w)) != TN_OK) {
        raise_status(st, "noise_grid: the origin must be finite and within +-2**31");
        return 0;
    }
    if (*kind == TN_NOISE_SIMPLEX) {
        int a;
        g->x0 = (float)x0;
        g->y0 = (float)y0;
        g->z = (float)z;
        g->w = (float)w;
        for (a = 0; a < 4; a++)
            g->cell[a] = 0;
    }
    return 1;
}

/* out: None (a new array) or a C-contiguous writable float32 array of height x width. */
static PyArrayObject *grid_out(PyObject *out, const tn_grid *g)
{
    npy_intp dims[2];
    dims[0] = (npy_intp)g->height;
    dims[1] = (npy_intp)g->width;
    if (out == Py_None)
        return (PyArrayObject *)PyArray_SimpleNew(2, dims, NPY_FLOAT32);
    if (!PyArray_Check(out) || PyArray_TYPE((PyArrayObject *)out) != NPY_FLOAT32 ||
        !PyArray_ISCARRAY((PyArrayObject *)out) || PyArray_NDIM((PyArrayObject *)out) != 2 ||
        PyArray_DIM((PyArrayObject *)out, 0) != dims[0] ||
        PyArray_DIM((PyArrayObject *)out, 1) != dims[1]) {
        PyErr_SetString(PyExc_ValueError,
                        "out must be a writable C-contiguous float32 array of (height, width)");
        return NULL;
    }
    Py_INCREF(out);
    return (PyArrayObject *)out;
}

static PyObject *py_noise_fill(PyObject *self, PyObject *args)
{
    tn_noise_params p;
    tn_noise_kind kind;
    tn_grid g;
    unsigned threads;
    PyObject *outarg;
    PyArrayObject *out;
    tn_status st;
    (void)self;
    if (!grid_args(args, &p, &kind, &g, &threads, &outarg))
        return NULL;
    out = grid_out(outarg, &g);
    if (!out)
        return NULL;
    Py_BEGIN_ALLOW_THREADS
    st = tn_noise_fill(&p, kind, &g, PyArray_DATA(out), threads);
    Py_END_ALLOW_THREADS
    return filled((PyObject *)out, st, "noise_grid");
}

/* tn_noise_point over broadcast coordinate arrays x, y[, z[, w]] (any real dtype, cast to
 * float32 as C would) with the lattice cell offsets `cell` (4 ints), into a new float32 array
 * of the broadcast shape. */
static PyObject *py_noise_points(PyObject *self, PyObject *args)
{
    tn_noise_params p;
    tn_noise_kind kind;
    PyObject *xo, *yo, *zo, *wo;
    PyArrayObject *ops[5] = {NULL, NULL, NULL, NULL, NULL}, *result;
    PyArray_Descr *dt[5];
    npy_uint32 op_flags[5];
    NpyIter *it;
    NpyIter_IterNextFunc *next;
    char **data;
    npy_intp *strides, *inner;
    long long cl[4];
    int64_t cell[4];
    int nops, dims, i;
    float probe[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    tn_status st;
    NPY_BEGIN_THREADS_DEF;
    (void)self;
    if (!PyArg_ParseTuple(args, "O&O&OOOO(LLLL)", conv_kind, &kind, conv_params, &p, &xo, &yo,
                          &zo, &wo, &cl[0], &cl[1], &cl[2], &cl[3]))
        return NULL;
    dims = wo != Py_None ? 4 : zo != Py_None ? 3 : 2;
    for (i = 0; i < 4; i++) {
        if (cl[i] <= -2147483648LL || cl[i] >= 2147483648LL) {
            PyErr_SetString(PyExc_ValueError, "cell: offsets within +-2**31");
            return NULL;
        }
        cell[i] = cl[i];
    }
    /* The same checks as a fill of these parameters (kind, dims, derivative, cell offsets). */
    {
        tn_grid g1 = tn_grid_make(1, 1, 1.0f);
        g1.dims = dims;
        for (i = 0; i < 4; i++)
            g1.cell[i] = cell[i];
        st = tn_noise_fill(&p, kind, &g1, probe, 1);
        if (st != TN_OK)
            return raise_status(st, "noise");
    }
    nops = dims + 1;
    for (i = 0; i < dims; i++) {
        PyObject *o = i == 0 ? xo : i == 1 ? yo : i == 2 ? zo : wo;
        ops[i] = (PyArrayObject *)PyArray_FROM_O(o);
        if (!ops[i])
            goto fail;
        op_flags[i] = NPY_ITER_READONLY | NPY_ITER_NBO | NPY_ITER_ALIGNED;
    }
    op_flags[dims] = NPY_ITER_WRITEONLY | NPY_ITER_ALLOCATE | NPY_ITER_NBO | NPY_ITER_ALIGNED;
    for (i = 0; i < nops; i++)
        dt[i] = PyArray_DescrFromType(NPY_FLOAT32);
    it = NpyIter_MultiNew(nops, ops, NPY_ITER_EXTERNAL_LOOP | NPY_ITER_BUFFERED |
                          NPY_ITER_GROWINNER | NPY_ITER_ZEROSIZE_OK, NPY_KEEPORDER,
                          NPY_SAME_KIND_CASTING, op_flags, dt);
    for (i = 0; i < nops; i++)
        Py_DECREF(dt[i]);
    if (!it)
        goto fail;
    if (NpyIter_GetIterSize(it) > 0) {
        next = NpyIter_GetIterNext(it, NULL);
        if (!next) {
            NpyIter_Deallocate(it);
            goto fail;
        }
        data = NpyIter_GetDataPtrArray(it);
        strides = NpyIter_GetInnerStrideArray(it);
        inner = NpyIter_GetInnerLoopSizePtr(it);
        if (!NpyIter_IterationNeedsAPI(it))
            NPY_BEGIN_THREADS;
        do {
            char *ptr[5];
            npy_intp k, n = *inner;
            int a;
            for (a = 0; a <= dims; a++)
                ptr[a] = data[a];
            for (k = 0; k < n; k++) {
                float xs[4] = {0.0f, 0.0f, 0.0f, 0.0f};
                for (a = 0; a < dims; a++) {
                    xs[a] = *(const float *)ptr[a];
                    ptr[a] += strides[a];
                }
                *(float *)ptr[dims] = tn_noise_point(&p, kind, dims, xs, cell);
                ptr[dims] += strides[dims];
            }
        } while (next(it));
        NPY_END_THREADS;
    }
    result = NpyIter_GetOperandArray(it)[dims];
    Py_INCREF(result);
    if (NpyIter_Deallocate(it) != NPY_SUCCEED) {
        Py_DECREF(result);
        goto fail;
    }
    for (i = 0; i < dims; i++)
        Py_DECREF(ops[i]);
    return (PyObject *)result;
fail:
    for (i = 0; i < 5; i++)
        Py_XDECREF(ops[i]);
    return NULL;
}

/* ---- distributions (where the C library has them: TN_PY_HAVE_DIST from setup.py) -------- */

#if TN_PY_HAVE_DIST
static const int dist_npy[4] = {NPY_FLOAT32, NPY_FLOAT64, NPY_INT32, NPY_INT64};

/* (key, rounds, counter, offset, kind, type, p0, p1, low, high, n): checked, with the
 * library's statuses, before the output is allocated. */
static int dist_args(PyObject *args, Py_ssize_t first, tn_stream *s, tn_dist *d,
                     uint64_t *offset, uint64_t *n)
{
    PyObject *rest = PyTuple_GetSlice(args, first, PyTuple_GET_SIZE(args));
    int kind, type, ok;
    long long low, high;
    tn_status st;
    if (!rest)
        return 0;
    ok = PyArg_ParseTuple(rest, "O&O&O&O&iiddLLO&", conv_key, &s->key, conv_uint, &s->rounds,
                          conv_u64, &s->counter, conv_u64, offset, &kind, &type, &d->p0, &d->p1,
                          &low, &high, conv_u64, n);
    Py_DECREF(rest);
    if (!ok)
        return 0;
    d->kind = (tn_dist_kind)kind;
    d->type = (tn_dist_type)type;
    d->low = (int64_t)low;
    d->high = (int64_t)high;
    if (!rounds_ok(s->rounds)) {
        raise_status(TN_ERR_ROUNDS, "distribution");
        return 0;
    }
    st = type < 0 || type > 3 ? TN_ERR_INVALID_ARGUMENT : tn_dist_check(d);
    if (st != TN_OK) {
        raise_status(st, "distribution parameters");
        return 0;
    }
    if (*n > (uint64_t)NPY_MAX_INTP / 8 || (*n > 0 && *offset > UINT64_MAX - (*n - 1))) {
        raise_status(TN_ERR_OVERFLOW, "distribution");
        return 0;
    }
    return 1;
}

/* The new array for n values of d's type. */
static PyArrayObject *dist_array_new(const tn_dist *d, uint64_t n)
{
    npy_intp dims[1];
    dims[0] = (npy_intp)n;
    return (PyArrayObject *)PyArray_SimpleNew(1, dims, dist_npy[d->type]);
}

static PyObject *py_fill_dist(PyObject *self, PyObject *args)
{
    tn_stream s;
    tn_dist d;
    uint64_t offset, n;
    unsigned threads;
    PyArrayObject *out;
    tn_status st;
    (void)self;
    if (PyTuple_GET_SIZE(args) < 1)
        return PyErr_Format(PyExc_TypeError, "fill_dist(threads, ...)");
    if (!conv_uint(PyTuple_GET_ITEM(args, 0), &threads) || !dist_args(args, 1, &s, &d, &offset, &n))
        return NULL;
    if (!(out = dist_array_new(&d, n)))
        return NULL;
    Py_BEGIN_ALLOW_THREADS
    st = tn_fill_dist(&s, &d, offset, PyArray_DATA(out), (size_t)n, threads);
    Py_END_ALLOW_THREADS
    return filled((PyObject *)out, st, "distribution");
}
#endif

/* ---- files ------------------------------------------------------------------------------- */

static PyObject *py_write_image(PyObject *self, PyObject *args)
{
    PyObject *pathobj, *bytes;
    PyArrayObject *arr;
    int format;
    unsigned bits;
    tn_image img;
    tn_status st;
    char what[512];
    (void)self;
    if (!PyArg_ParseTuple(args, "OO!iI", &pathobj, &PyArray_Type, &arr, &format, &bits))
        return NULL;
    if (PyArray_TYPE(arr) != NPY_FLOAT32 || !PyArray_ISCARRAY_RO(arr) ||
        (PyArray_NDIM(arr) != 2 && PyArray_NDIM(arr) != 3) ||
        (PyArray_NDIM(arr) == 3 && PyArray_DIM(arr, 2) != 3) ||
        (uint64_t)PyArray_DIM(arr, 0) > UINT32_MAX || (uint64_t)PyArray_DIM(arr, 1) > UINT32_MAX) {
        PyErr_SetString(PyExc_ValueError,
                        "image must be a C-contiguous float32 array (height, width[, 3])");
        return NULL;
    }
    if (!PyUnicode_FSConverter(pathobj, &bytes))
        return NULL;
    img.height = (uint32_t)PyArray_DIM(arr, 0);
    img.width = (uint32_t)PyArray_DIM(arr, 1);
    img.channels = PyArray_NDIM(arr) == 3 ? 3 : 1;
    img.data = PyArray_DATA(arr);
    Py_BEGIN_ALLOW_THREADS
    st = tn_write_image(PyBytes_AS_STRING(bytes), (tn_format)format, &img, bits);
    Py_END_ALLOW_THREADS
    if (st != TN_OK) {
        PyOS_snprintf(what, sizeof what, "%s", PyBytes_AS_STRING(bytes));
        Py_DECREF(bytes);
        return raise_status(st, what);
    }
    Py_DECREF(bytes);
    Py_RETURN_NONE;
}

/* ---- vector variants --------------------------------------------------------------------- */

static PyObject *py_isa(PyObject *self, PyObject *unused)
{
    (void)self;
    (void)unused;
    return PyUnicode_FromString(tn_isa_name());
}

static PyObject *py_isa_variants(PyObject *self, PyObject *unused)
{
    PyObject *list = PyList_New(0);
    unsigned i;
    (void)self;
    (void)unused;
    if (!list)
        return NULL;
    for (i = 0; i <= 8; i++) {
        const char *name = tn_isa_variant(i);
        PyObject *s;
        if (!name)
            continue;
        s = Py_BuildValue("(si)", name, tn_isa_available(name));
        if (!s || PyList_Append(list, s) < 0) {
            Py_XDECREF(s);
            Py_DECREF(list);
            return NULL;
        }
        Py_DECREF(s);
    }
    return list;
}

static PyObject *py_isa_select(PyObject *self, PyObject *args)
{
    PyObject *o;
    tn_status st;
    (void)self;
    if (!PyArg_ParseTuple(args, "O", &o))
        return NULL;
    if (o != Py_None && !PyUnicode_Check(o)) {
        PyErr_SetString(PyExc_TypeError, "expected a variant name or None");
        return NULL;
    }
    st = tn_isa_select(o == Py_None ? NULL : PyUnicode_AsUTF8(o));
    if (st != TN_OK) {
        if (PyErr_Occurred())
            return NULL;
        return raise_status(st, "select_isa");
    }
    Py_RETURN_NONE;
}

/* ---- OpenCL ------------------------------------------------------------------------------ */

/* d[name] = v, stealing v (NULL: a failure already raised). */
static int put(PyObject *d, const char *name, PyObject *v)
{
    int r;
    if (!v)
        return -1;
    r = PyDict_SetItemString(d, name, v);
    Py_DECREF(v);
    return r;
}

static PyObject *opt_text(int has, const char *text)
{
    if (!has)
        Py_RETURN_NONE;
    return PyUnicode_FromString(text);
}

static PyObject *device_dict(const tn_cl_device_info *d)
{
    static const char *const sources[] = {"uuid", "pci", "name", "index"};
    char uuid[40] = "", pci[32] = "";
    const uint8_t *u = d->uuid;
    PyObject *r = PyDict_New();
    if (!r)
        return NULL;
    if (d->has_uuid)
        PyOS_snprintf(uuid, sizeof uuid,
                      "%02x%02x%02x%02x-%02x%02x-%02x%02x-%02x%02x-%02x%02x%02x%02x%02x%02x", u[0],
                      u[1], u[2], u[3], u[4], u[5], u[6], u[7], u[8], u[9], u[10], u[11], u[12],
                      u[13], u[14], u[15]);
    if (d->has_pci)
        PyOS_snprintf(pci, sizeof pci, "%04x:%02x:%02x.%x", (unsigned)d->pci_domain,
                      (unsigned)d->pci_bus, (unsigned)d->pci_device, (unsigned)d->pci_function);
    if (put(r, "index", PyLong_FromUnsignedLong(d->index)) < 0 ||
        put(r, "platform_index", PyLong_FromUnsignedLong(d->platform_index)) < 0 ||
        put(r, "platform", PyUnicode_FromString(d->platform)) < 0 ||
        put(r, "name", PyUnicode_FromString(d->name)) < 0 ||
        put(r, "vendor", PyUnicode_FromString(d->vendor)) < 0 ||
        put(r, "version", PyUnicode_FromString(d->version)) < 0 ||
        put(r, "driver", PyUnicode_FromString(d->driver)) < 0 ||
        put(r, "vendor_id", PyLong_FromUnsignedLong(d->vendor_id)) < 0 ||
        put(r, "type", PyUnicode_FromString(d->is_gpu ? "GPU" : d->is_cpu ? "CPU" : "other")) < 0 ||
        put(r, "compute_units", PyLong_FromUnsignedLong(d->compute_units)) < 0 ||
        put(r, "global_mem", PyLong_FromUnsignedLongLong(d->global_mem)) < 0 ||
        put(r, "max_alloc", PyLong_FromUnsignedLongLong(d->max_alloc)) < 0 ||
        put(r, "host_unified", PyBool_FromLong(d->host_unified)) < 0 ||
        put(r, "uuid", opt_text(d->has_uuid, uuid)) < 0 ||
        put(r, "pci", opt_text(d->has_pci, pci)) < 0 ||
        put(r, "identity", PyUnicode_FromString(d->identity)) < 0 ||
        put(r, "id_source", PyUnicode_FromString((unsigned)d->id_source < 4
                                                     ? sources[d->id_source] : "?")) < 0 ||
        put(r, "d0", PyLong_FromUnsignedLong(d->d0)) < 0) {
        Py_DECREF(r);
        return NULL;
    }
    return r;
}

static PyObject *py_cl_available(PyObject *self, PyObject *unused)
{
    (void)self;
    (void)unused;
    return PyBool_FromLong(tn_cl_available());
}

static PyObject *py_cl_devices(PyObject *self, PyObject *args)
{
    int index_ids;
    unsigned n = 0, got, i;
    tn_cl_device_info *list = NULL;
    PyObject *result;
    tn_status st;
    (void)self;
    if (!PyArg_ParseTuple(args, "p", &index_ids))
        return NULL;
    Py_BEGIN_ALLOW_THREADS
    st = tn_cl_list_devices(index_ids ? TN_CL_IDS_INDEX : TN_CL_IDS_AUTO, NULL, 0, &n);
    Py_END_ALLOW_THREADS
    if (st != TN_OK)
        return raise_status(st, "devices");
    if (n > 0) {
        list = PyMem_Calloc(n, sizeof *list);
        if (!list)
            return PyErr_NoMemory();
        got = n;
        Py_BEGIN_ALLOW_THREADS
        st = tn_cl_list_devices(index_ids ? TN_CL_IDS_INDEX : TN_CL_IDS_AUTO, list, got, &n);
        Py_END_ALLOW_THREADS
        if (st != TN_OK) {
            PyMem_Free(list);
            return raise_status(st, "devices");
        }
        if (n > got)
            n = got;
    }
    result = PyList_New(n);
    for (i = 0; result && i < n; i++) {
        PyObject *d = device_dict(&list[i]);
        if (!d) {
            Py_CLEAR(result);
            break;
        }
        PyList_SET_ITEM(result, i, d);
    }
    PyMem_Free(list);
    return result;
}

/* An open tn_cl_context. One call at a time: the Python layer holds a lock around each. */
typedef struct ClContext {
    PyObject_HEAD
    tn_cl_context *ctx;
} ClContext;

static PyObject *cl_raise(const ClContext *c, tn_status st, const char *what)
{
    char text[16384];
    const char *call = "";
    int code;
    if (st == TN_ERR_OPENCL && c->ctx) {
        code = tn_cl_last_error(c->ctx, &call);
        PyOS_snprintf(text, sizeof text, "%s: %s (%s: %s)", what, tn_strerror(st), call,
                      tn_cl_error_name(code));
        return raise_text(st, text);
    }
    if (st == TN_ERR_CL_BUILD && c->ctx) {
        /* The compiler's log is what one needs to fix a build: it goes with the message. */
        PyOS_snprintf(text, sizeof text, "%s: %s\n%s", what, tn_strerror(st),
                      tn_cl_build_log(c->ctx));
        return raise_text(st, text);
    }
    return raise_status(st, what);
}

static int ClContext_init(ClContext *c, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"devices", NULL};
    PyObject *devs = Py_None, *seq;
    unsigned *idx = NULL;
    Py_ssize_t n = 0, i;
    tn_cl_params p;
    tn_status st;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|O", kwlist, &devs))
        return -1;
    if (c->ctx) {
        PyErr_SetString(PyExc_RuntimeError, "context already open");
        return -1;
    }
    tn_cl_params_default(&p);
    if (devs != Py_None) {
        seq = PySequence_Fast(devs, "devices: a sequence of device indices");
        if (!seq)
            return -1;
        n = PySequence_Fast_GET_SIZE(seq);
        idx = PyMem_Calloc(n > 0 ? (size_t)n : 1, sizeof *idx);
        if (!idx) {
            Py_DECREF(seq);
            PyErr_NoMemory();
            return -1;
        }
        for (i = 0; i < n; i++)
            if (!conv_u32(PySequence_Fast_GET_ITEM(seq, i), &idx[i])) {
                PyMem_Free(idx);
                Py_DECREF(seq);
                return -1;
            }
        Py_DECREF(seq);
        p.devices = idx;
        p.ndevices = (unsigned)n;
    }
    Py_BEGIN_ALLOW_THREADS
    st = tn_cl_context_create(&c->ctx, &p);
    Py_END_ALLOW_THREADS
    PyMem_Free(idx);
    if (st != TN_OK) {
        c->ctx = NULL;
        raise_status(st, "OpenCL context");
        return -1;
    }
    return 0;
}

static void ClContext_dealloc(ClContext *c)
{
    tn_cl_context_free(c->ctx);
    Py_TYPE(c)->tp_free((PyObject *)c);
}

static int cl_open(const ClContext *c)
{
    if (!c->ctx) {
        PyErr_SetString(PyExc_RuntimeError, "OpenCL context not open");
        return 0;
    }
    return 1;
}

/* filled() with the OpenCL details of c's failure. */
static PyObject *cl_filled(const ClContext *c, PyObject *out, tn_status st, const char *what)
{
    if (st == TN_OK)
        return out;
    Py_DECREF(out);
    return cl_raise(c, st, what);
}

/* The device index that leads a method's arguments (usage names the method when there is
 * none): 1, or 0 with the exception set. */
static int cl_lead_device(PyObject *args, const char *usage, long *device)
{
    if (PyTuple_GET_SIZE(args) < 1) {
        PyErr_Format(PyExc_TypeError, "%s", usage);
        return 0;
    }
    *device = PyLong_AsLong(PyTuple_GET_ITEM(args, 0));
    return !(*device == -1 && PyErr_Occurred());
}

static PyObject *ClContext_device_count(ClContext *c, PyObject *unused)
{
    (void)unused;
    if (!cl_open(c))
        return NULL;
    return PyLong_FromUnsignedLong(tn_cl_device_count(c->ctx));
}

/* device: an index into the context, or -1 for every device (TN_CL_ALL). */
static unsigned cl_device(long d)
{
    return d < 0 ? TN_CL_ALL : (unsigned)d;
}

static PyObject *ClContext_fill_bytes(ClContext *c, PyObject *args)
{
    long device;
    tn_stream s;
    uint64_t offset, n;
    PyObject *out;
    tn_status st;
    if (!PyArg_ParseTuple(args, "lO&O&O&O&O&", &device, conv_key, &s.key, conv_uint, &s.rounds,
                          conv_u64, &s.counter, conv_u64, &offset, conv_u64, &n))
        return NULL;
    if (!cl_open(c) || !(out = stream_bytes_new(&s, offset, n)))
        return NULL;
    Py_BEGIN_ALLOW_THREADS
    st = tn_cl_fill_bytes(c->ctx, cl_device(device), &s, offset, PyBytes_AS_STRING(out),
                          (size_t)n);
    Py_END_ALLOW_THREADS
    return cl_filled(c, out, st, "stream_bytes (OpenCL)");
}

static PyObject *ClContext_noise_fill(ClContext *c, PyObject *args)
{
    tn_noise_params p;
    tn_noise_kind kind;
    tn_grid g;
    unsigned threads;
    long device;
    PyObject *outarg, *rest;
    PyArrayObject *out;
    tn_status st;
    if (!cl_lead_device(args, "noise_fill(device, ...)", &device))
        return NULL;
    rest = PyTuple_GetSlice(args, 1, PyTuple_GET_SIZE(args));
    if (!rest)
        return NULL;
    if (!grid_args(rest, &p, &kind, &g, &threads, &outarg)) {
        Py_DECREF(rest);
        return NULL;
    }
    if (!cl_open(c) || !(out = grid_out(outarg, &g))) {
        Py_DECREF(rest);
        return NULL;
    }
    Py_DECREF(rest);
    Py_BEGIN_ALLOW_THREADS
    st = tn_cl_noise_fill(c->ctx, cl_device(device), &p, kind, &g, PyArray_DATA(out));
    Py_END_ALLOW_THREADS
    return cl_filled(c, (PyObject *)out, st, "noise_grid (OpenCL)");
}

#if TN_PY_HAVE_DIST
static PyObject *ClContext_fill_dist(ClContext *c, PyObject *args)
{
    tn_stream s;
    tn_dist d;
    uint64_t offset, n;
    long device;
    PyArrayObject *out;
    tn_status st;
    if (!cl_lead_device(args, "fill_dist(device, ...)", &device) ||
        !dist_args(args, 1, &s, &d, &offset, &n) || !cl_open(c) || !(out = dist_array_new(&d, n)))
        return NULL;
    Py_BEGIN_ALLOW_THREADS
    st = tn_cl_fill_dist(c->ctx, cl_device(device), &s, &d, offset, PyArray_DATA(out), (size_t)n);
    Py_END_ALLOW_THREADS
    return cl_filled(c, (PyObject *)out, st, "distribution (OpenCL)");
}
#endif

static PyMethodDef ClContext_methods[] = {
    {"device_count", (PyCFunction)ClContext_device_count, METH_NOARGS, "devices opened"},
    {"fill_bytes", (PyCFunction)ClContext_fill_bytes, METH_VARARGS,
     "fill_bytes(device, key, rounds, counter, offset, n) -> bytes"},
    {"noise_fill", (PyCFunction)ClContext_noise_fill, METH_VARARGS,
     "noise_fill(device, kind, params, width, height, x0, y0, dx, dy, dims, z, w, threads, out)"},
#if TN_PY_HAVE_DIST
    {"fill_dist", (PyCFunction)ClContext_fill_dist, METH_VARARGS,
     "fill_dist(device, key, rounds, counter, offset, kind, type, p0, p1, low, high, n)"},
#endif
    {NULL, NULL, 0, NULL}};

static PyTypeObject ClContextType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "teanoise._core.ClContext",
    .tp_basicsize = sizeof(ClContext),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "ClContext(devices=None): an open set of OpenCL devices",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)ClContext_init,
    .tp_dealloc = (destructor)ClContext_dealloc,
    .tp_methods = ClContext_methods,
};

/* ---- the module -------------------------------------------------------------------------- */

static PyObject *py_strerror(PyObject *self, PyObject *args)
{
    int st;
    (void)self;
    if (!PyArg_ParseTuple(args, "i", &st))
        return NULL;
    return PyUnicode_FromString(tn_strerror((tn_status)st));
}

static PyMethodDef module_methods[] = {
    {"fill_bytes", py_fill_bytes, METH_VARARGS,
     "fill_bytes(key, rounds, counter, offset, n, threads) -> bytes"},
    {"generate_key", py_generate_key, METH_VARARGS, "generate_key(ik, d0, d1) -> key words"},
    {"device_id", py_device_id, METH_VARARGS, "device_id(identity) -> d0 (tn_device_id)"},
    {"key_parse", py_key_parse, METH_VARARGS, "key_parse(text) -> key words"},
    {"key_format", py_key_format, METH_VARARGS, "key_format(words) -> 32 hex digits"},
    {"fixed_key", py_fixed_key, METH_NOARGS, "TN_KEY_FIXED as words"},
    {"noise_fill", py_noise_fill, METH_VARARGS,
     "noise_fill(kind, params, width, height, x0, y0, dx, dy, dims, z, w, threads, out) -> "
     "float32 (h, w)"},
    {"noise_points", py_noise_points, METH_VARARGS,
     "noise_points(kind, params, x, y, z or None, w or None, cell) -> float32 array"},
    {"write_image", py_write_image, METH_VARARGS, "write_image(path, array, format, bits)"},
#if TN_PY_HAVE_DIST
    {"fill_dist", py_fill_dist, METH_VARARGS,
     "fill_dist(threads, key, rounds, counter, offset, kind, type, p0, p1, low, high, n)"},
#endif
    {"isa", py_isa, METH_NOARGS, "the vector variant in use"},
    {"isa_variants", py_isa_variants, METH_NOARGS, "[(name, available)] built in"},
    {"isa_select", py_isa_select, METH_VARARGS, "isa_select(name or None)"},
    {"cl_available", py_cl_available, METH_NOARGS, "built with OpenCL"},
    {"cl_devices", py_cl_devices, METH_VARARGS, "cl_devices(index_ids) -> [dict]"},
    {"strerror", py_strerror, METH_VARARGS, "tn_strerror(status)"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module_def = {PyModuleDef_HEAD_INIT, "teanoise._core",
                                        "The teanoise C core.", -1, module_methods,
                                        NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__core(void)
{
    PyObject *m;
    import_array();
    if (PyType_Ready(&TeaCoreType) < 0 || PyType_Ready(&ClContextType) < 0)
        return NULL;
    m = PyModule_Create(&module_def);
    if (!m)
        return NULL;
    Py_INCREF(&TeaCoreType);
    if (PyModule_AddObject(m, "TeaCore", (PyObject *)&TeaCoreType) < 0) {
        Py_DECREF(&TeaCoreType);
        Py_DECREF(m);
        return NULL;
    }
    Py_INCREF(&ClContextType);
    if (PyModule_AddObject(m, "ClContext", (PyObject *)&ClContextType) < 0) {
        Py_DECREF(&ClContextType);
        Py_DECREF(m);
        return NULL;
    }
    if (PyModule_AddStringConstant(m, "version", tn_version_string()) < 0 ||
        PyModule_AddIntConstant(m, "ROUNDS_MIN", TN_ROUNDS_MIN) < 0 ||
        PyModule_AddIntConstant(m, "ROUNDS_MAX", TN_ROUNDS_MAX) < 0 ||
        PyModule_AddIntConstant(m, "ROUNDS_NOISE_DEFAULT", TN_ROUNDS_NOISE_DEFAULT) < 0 ||
        PyModule_AddIntConstant(m, "ROUNDS_WHITE_DEFAULT", TN_ROUNDS_WHITE_DEFAULT) < 0 ||
        PyModule_AddObject(m, "GRID_SIDE_MAX", PyLong_FromUnsignedLong(TN_GRID_SIDE_MAX)) < 0 ||
        PyModule_AddObject(m, "GRID_SAMPLES_MAX",
                           PyLong_FromUnsignedLongLong(TN_GRID_SAMPLES_MAX)) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
