/* The .aut writer's hot loop (_aut_write.aut_chunks): the lines (S,"L",T)\n of a chunk
 * of transitions, the quoted labels taken from one table. */
#include <string.h>

#include "rs_native.h"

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
