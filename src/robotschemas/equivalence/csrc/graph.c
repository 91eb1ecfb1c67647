/* Graph searches: reachability (for _common.reachable) and strongly connected
 * components (for branching.tau_sccs, the same iterative Tarjan in the same order). */
#include <stdlib.h>

#include "rs_native.h"

int rs_reachable(i32 n, i32 initial, i64 m, const i64 *src, const i64 *dst, uint8_t *seen) {
    i32 *order = rs_alloc((size_t)m, sizeof(i32));
    i32 *off = rs_alloc((size_t)n + 1, sizeof(i32));
    i32 *queue = rs_alloc((size_t)n, sizeof(i32));
    int rc = -1;
    if (!order || !off || !queue || rs_group(m, src, n, order, off)) goto done;
    for (i32 s = 0; s < n; s++) seen[s] = 0;
    i32 head = 0, tail = 0;
    seen[initial] = 1;
    queue[tail++] = initial;
    while (head < tail) {
        i32 s = queue[head++];
        for (i32 j = off[s]; j < off[s + 1]; j++) {
            i32 t = (i32)dst[order[j]];
            if (!seen[t]) {
                seen[t] = 1;
                queue[tail++] = t;
            }
        }
    }
    rc = 0;
done:
    free(order);
    free(off);
    free(queue);
    return rc;
}

int rs_sccs(i32 n, i64 m, const i64 *src, const i64 *dst, i64 *comp) {
    i32 *order = rs_alloc((size_t)m, sizeof(i32));
    i32 *first = rs_alloc((size_t)n + 1, sizeof(i32));
    i32 *index = rs_alloc((size_t)n, sizeof(i32));
    i32 *low = rs_alloc((size_t)n, sizeof(i32));
    uint8_t *on_stack = rs_zalloc((size_t)n, 1);
    i32 *stack = rs_alloc((size_t)n, sizeof(i32));
    i32 *work_v = rs_alloc((size_t)n, sizeof(i32));
    i32 *work_i = rs_alloc((size_t)n, sizeof(i32));
    int rc = -1;
    if (!order || !first || !index || !low || !on_stack || !stack || !work_v || !work_i ||
        rs_group(m, src, n, order, first))
        goto done;
    for (i32 s = 0; s < n; s++) {
        index[s] = -1;
        comp[s] = -1;
    }
    i32 counter = 0, ncomp = 0, sp = 0;
    for (i32 root = 0; root < n; root++) {
        if (index[root] >= 0) continue;
        i32 wp = 0;
        work_v[wp] = root;
        work_i[wp++] = first[root];
        index[root] = low[root] = counter++;
        stack[sp++] = root;
        on_stack[root] = 1;
        while (wp) {
            i32 v = work_v[wp - 1], i = work_i[wp - 1];
            if (i < first[v + 1]) {
                work_i[wp - 1] = i + 1;
                i32 w = (i32)dst[order[i]];
                if (index[w] < 0) {
                    index[w] = low[w] = counter++;
                    stack[sp++] = w;
                    on_stack[w] = 1;
                    work_v[wp] = w;
                    work_i[wp++] = first[w];
                } else if (on_stack[w] && index[w] < low[v]) {
                    low[v] = index[w];
                }
                continue;
            }
            wp--;
            if (wp) {
                i32 u = work_v[wp - 1];
                if (low[v] < low[u]) low[u] = low[v];
            }
            if (low[v] == index[v]) {
                i32 w;
                do {
                    w = stack[--sp];
                    on_stack[w] = 0;
                    comp[w] = ncomp;
                } while (w != v);
                ncomp++;
            }
        }
    }
    rc = 0;
done:
    free(order);
    free(first);
    free(index);
    free(low);
    free(on_stack);
    free(stack);
    free(work_v);
    free(work_i);
    return rc;
}
