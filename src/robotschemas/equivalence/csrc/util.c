/* Small helpers of the native core: allocation, growable arrays, counting sort. */
#include <stdlib.h>
#include <string.h>

#include "rs_native.h"

void *rs_alloc(size_t count, size_t size) {
    if (size && count > SIZE_MAX / size) return NULL;
    size_t total = count * size;
    return malloc(total ? total : 1);
}

void *rs_zalloc(size_t count, size_t size) {
    return calloc(count ? count : 1, size ? size : 1);
}

int ivec_reserve(ivec *v, i32 cap) {
    if (cap <= v->cap) return 0;
    i32 *a = realloc(v->a, (size_t)cap * sizeof(i32));
    if (!a) return -1;
    v->a = a;
    v->cap = cap;
    return 0;
}

int ivec_push(ivec *v, i32 x) {
    if (v->n == v->cap) {
        i64 want = v->cap ? 2 * (i64)v->cap : 4;
        if (want > INT32_MAX) want = INT32_MAX;
        if (want <= v->cap || ivec_reserve(v, (i32)want)) return -1;
    }
    v->a[v->n++] = x;
    return 0;
}

int rs_group(i64 count, const i64 *keys, i32 nkeys, i32 *order, i32 *offset) {
    i32 *next = rs_alloc((size_t)nkeys + 1, sizeof(i32));
    if (!next) return -1;
    memset(offset, 0, ((size_t)nkeys + 1) * sizeof(i32));
    for (i64 i = 0; i < count; i++) offset[keys[i] + 1]++;
    for (i32 k = 0; k < nkeys; k++) offset[k + 1] += offset[k];
    memcpy(next, offset, ((size_t)nkeys + 1) * sizeof(i32));
    for (i64 i = 0; i < count; i++) order[next[keys[i]]++] = (i32)i;
    free(next);
    return 0;
}
