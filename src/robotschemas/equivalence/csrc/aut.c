/* The .aut hot loops: cutting regular transition lines (_aut_fast._chunk) and writing
 * them (_aut_write.aut_chunks).  A line is regular when it is (S,"L",T) or (S,L,T)
 * followed by \n or \r\n, with no byte <= 32 inside, S and T of 1 to 16 digits, a
 * non-empty label without a double quote inside whose first and last bytes are ASCII;
 * any other line makes the whole chunk irregular, and the line reader (which reports
 * every error) takes it, exactly as the numpy reader does. */
#include <stdlib.h>
#include <string.h>

#include "rs_native.h"

static int is_digit(uint8_t c) { return c >= '0' && c <= '9'; }

static uint64_t hash_bytes(const uint8_t *p, i64 len) {
    uint64_t h = 0xcbf29ce484222325ULL ^ (uint64_t)len;
    for (i64 i = 0; i < len; i++) h = (h ^ p[i]) * 0x100000001b3ULL;
    h ^= h >> 29;
    return h * 0xbf58476d1ce4e5b9ULL;
}

i64 rs_aut_cut(const uint8_t *data, i64 first, const i64 *nl, i64 count, i64 *src, i64 *lab,
               i64 *dst, i64 *lab_lo, i64 *lab_hi) {
    i64 cap = 16;
    while (cap < 2 * count) cap <<= 1;
    i32 *table = rs_alloc((size_t)cap, sizeof(i32));
    if (!table) return -2;
    for (i64 i = 0; i < cap; i++) table[i] = -1;
    i64 labels = 0, rc = -1;
    i64 bs = first;
    for (i64 k = 0; k < count; k++) {
        i64 be = nl[k];
        if (be > bs && data[be - 1] == '\r') be--; /* one past the ')' */
        if (be - bs < 5 || data[bs] != '(' || data[be - 1] != ')') goto done;
        for (i64 i = bs; i < be; i++)
            if (data[i] <= 32) goto done;
        i64 c1 = bs + 1, v = 0;
        while (c1 < be && is_digit(data[c1])) v = 10 * v + (data[c1++] - '0');
        if (c1 - (bs + 1) < 1 || c1 - (bs + 1) > 16) goto done;
        src[k] = v;
        i64 c2 = be - 2;
        while (c2 > c1 && is_digit(data[c2])) c2--;
        if (be - 2 - c2 < 1 || be - 2 - c2 > 16) goto done;
        v = 0;
        for (i64 i = c2 + 1; i < be - 1; i++) v = 10 * v + (data[i] - '0');
        dst[k] = v;
        if (c2 <= c1 || data[c1] != ',' || data[c2] != ',') goto done;
        int quoted = data[c1 + 1] == '"' && data[c2 - 1] == '"' && c2 - c1 >= 4;
        i64 lo = c1 + 1 + quoted, hi = c2 - quoted;
        if (hi <= lo || data[lo] >= 127 || data[hi - 1] >= 127) goto done;
        if (memchr(data + lo, '"', (size_t)(hi - lo))) goto done;
        uint64_t h = hash_bytes(data + lo, hi - lo);
        i64 slot = (i64)(h & (uint64_t)(cap - 1));
        for (;;) {
            i32 j = table[slot];
            if (j < 0) {
                table[slot] = (i32)labels;
                lab_lo[labels] = lo;
                lab_hi[labels] = hi;
                lab[k] = labels++;
                break;
            }
            if (lab_hi[j] - lab_lo[j] == hi - lo &&
                memcmp(data + lab_lo[j], data + lo, (size_t)(hi - lo)) == 0) {
                lab[k] = j;
                break;
            }
            slot = (slot + 1) & (cap - 1);
        }
        bs = nl[k] + 1;
    }
    rc = labels;
done:
    free(table);
    return rc;
}

static i64 digits(i64 v) {
    i64 d = 1;
    while (v >= 10) {
        v /= 10;
        d++;
    }
    return d;
}

i64 rs_aut_size(i64 count, const i64 *src, const i64 *lab, const i64 *dst, const i64 *toff) {
    i64 size = 0;
    for (i64 k = 0; k < count; k++)
        size += digits(src[k]) + digits(dst[k]) + (toff[lab[k] + 1] - toff[lab[k]]) + 5;
    return size;
}

static uint8_t *put(uint8_t *p, i64 v) {
    uint8_t tmp[20];
    int k = 0;
    do {
        tmp[k++] = (uint8_t)('0' + v % 10);
        v /= 10;
    } while (v);
    while (k) *p++ = tmp[--k];
    return p;
}

void rs_aut_format(i64 count, const i64 *src, const i64 *lab, const i64 *dst,
                   const uint8_t *table, const i64 *toff, uint8_t *out) {
    uint8_t *p = out;
    for (i64 k = 0; k < count; k++) {
        *p++ = '(';
        p = put(p, src[k]);
        *p++ = ',';
        i64 a = lab[k], len = toff[a + 1] - toff[a];
        memcpy(p, table + toff[a], (size_t)len);
        p += len;
        *p++ = ',';
        p = put(p, dst[k]);
        *p++ = ')';
        *p++ = '\n';
    }
}
