"""Keys and argument checks shared by the public functions."""

import operator

from . import _core

_MASK32 = 0xFFFFFFFF
FIXED = _core.fixed_key()


def words_of(key):
    """The four 32-bit words (word 0 first) of a key given as "fixed", text of 32 hex digits
    (tn_key_parse: optional 0x, optional ',' or ':' between the words), an int in [0, 2**128)
    whose most significant 32 bits are word 0 (so int(hexkey, 16) is the same key), or a
    sequence of four 32-bit words."""
    if isinstance(key, str):
        if key == "fixed":
            return FIXED
        return _core.key_parse(key)
    if isinstance(key, (bool, bytes, bytearray, memoryview)):
        # bytes would otherwise pass as a sequence of small ints: b"abcd" as four words
        raise TypeError("key: expected 'fixed', 32 hex digits, an int or four words, got %r"
                        % (key,))
    try:
        v = operator.index(key)
    except TypeError:
        pass
    else:
        if not 0 <= v < 1 << 128:
            raise ValueError("key: an integer key must lie in [0, 2**128)")
        return tuple((v >> (96 - 32 * i)) & _MASK32 for i in range(4))
    try:
        words = tuple(operator.index(w) for w in key)
    except TypeError:
        raise TypeError("key: expected 'fixed', 32 hex digits, an int or four 32-bit words, "
                        "got %r" % (key,)) from None
    if len(words) != 4 or not all(0 <= w <= _MASK32 for w in words):
        raise ValueError("key: expected four 32-bit words")
    return words


def int_of(words):
    v = 0
    for w in words:
        v = v << 32 | w
    return v


def hex_of(words):
    return _core.key_format(words)


def uint(name, value, bits):
    """value as a Python int in [0, 2**bits); TypeError for non-integers (bools included)."""
    if isinstance(value, bool):
        raise TypeError("%s: expected an integer, got a bool" % name)
    try:
        v = operator.index(value)
    except TypeError:
        raise TypeError("%s: expected an integer, got %r" % (name, value)) from None
    if not 0 <= v < 1 << bits:
        raise ValueError("%s: expected an integer 0..2**%d-1, got %d" % (name, bits, v))
    return v


def rounds_of(rounds):
    r = uint("rounds", rounds, 32)
    if not _core.ROUNDS_MIN <= r <= _core.ROUNDS_MAX:
        raise ValueError("%s, got %d" % (_core.strerror(2), r))
    return r


def threads_of(threads):
    """0 means every core; at most 256, as the library allows."""
    t = uint("threads", threads, 32)
    if t > 256:
        raise ValueError("threads: expected 0 (every core) .. 256, got %d" % t)
    return t


def real(name, value):
    """value as a Python float: a real number (numpy scalars and 0-d arrays included), not text,
    which float() would parse."""
    if isinstance(value, (str, bytes, bytearray)):
        raise TypeError("%s: expected a number, got %r" % (name, value))
    try:
        return float(value)
    except TypeError:
        raise TypeError("%s: expected a number, got %r" % (name, value)) from None
