/* Strong bisimulation in O(m log n): the C port of partition.refine_from.
 *
 * Paige-Tarjan with labels (Fernandez): blocks are a refinable partition (Valmari-
 * Lehtinen: one array of states, each block a slice, marked states at its front);
 * compound blocks are member lists; a count cell per (source, label, compound block of
 * the target) is shared by those transitions.  While a compound block holds two or more
 * blocks, the smaller B of two of them becomes a compound block of its own and every
 * block is split three ways per label (into B only, into both, neither), telling "both"
 * from "B only" by the count cells.  Each state lies in a processed B at most log2 n
 * times: O(m log n + n) time, O(m + n) memory.  The steps and their order are those of
 * the Python function, which the tests hold this one to.
 */
#include <stdlib.h>

#include "rs_native.h"

typedef struct {
    i32 *elems, *loc, *blk, *first, *end, *marked, *touched;
    i32 nblocks, ntouched;
    /* compound blocks: members[c] with pos_in[b] the place of block b in its list */
    i32 *comp_of, *pos_in, *stack;
    ivec *members;
    i32 ncomp, nstack;
    int registering;
} pt;

static void mark(pt *P, i32 s) {
    i32 b = P->blk[s], i = P->loc[s], j = P->first[b] + P->marked[b];
    if (i < j) return; /* already marked */
    i32 other = P->elems[j];
    P->elems[i] = other;
    P->loc[other] = i;
    P->elems[j] = s;
    P->loc[s] = j;
    if (P->marked[b]++ == 0) P->touched[P->ntouched++] = b;
}

/* Split every touched block into its marked and unmarked parts; the smaller part gets
 * a new block, which joins the compound block of the old one when registering. */
static int split(pt *P) {
    for (i32 w = 0; w < P->ntouched; w++) {
        i32 b = P->touched[w], k = P->marked[b];
        P->marked[b] = 0;
        i32 lo = P->first[b], hi = P->end[b];
        if (k == hi - lo) continue;
        i32 z = P->nblocks++;
        if (k <= hi - lo - k) {
            P->first[z] = lo;
            P->end[z] = lo + k;
            P->first[b] = lo + k;
        } else {
            P->first[z] = lo + k;
            P->end[z] = hi;
            P->end[b] = lo + k;
        }
        P->marked[z] = 0;
        for (i32 i = P->first[z]; i < P->end[z]; i++) P->blk[P->elems[i]] = z;
        if (P->registering) {
            i32 c = P->comp_of[b];
            P->comp_of[z] = c;
            P->pos_in[z] = P->members[c].n;
            if (ivec_push(&P->members[c], z)) return -1;
            if (P->members[c].n == 2) P->stack[P->nstack++] = c;
        }
    }
    P->ntouched = 0;
    return 0;
}

int rs_paige_tarjan(i32 n, i32 nlabels, i64 m, const i64 *src, const i64 *lab,
                    const i64 *dst, const i64 *start, i64 *out) {
    int rc = -1;
    pt P = {0};
    i32 nl = nlabels > 0 ? nlabels : 1;
    i32 k0 = 0;
    for (i32 s = 0; s < n; s++)
        if (start[s] + 1 > k0) k0 = (i32)(start[s] + 1);
    i32 *by_label = rs_alloc((size_t)m, sizeof(i32)), *label_off = rs_alloc((size_t)nl + 1, 4);
    i32 *out_order = rs_alloc((size_t)m, sizeof(i32)), *out_off = rs_alloc((size_t)n + 1, 4);
    i32 *incoming = rs_alloc((size_t)m, sizeof(i32)), *in_first = rs_alloc((size_t)n + 1, 4);
    i32 *tcell = rs_alloc((size_t)m, sizeof(i32)), *cnt = rs_alloc(2 * (size_t)m + 1, 4);
    i32 *cell_free = rs_alloc(2 * (size_t)m + 1, sizeof(i32));
    i32 *lstamp = rs_alloc((size_t)nl, sizeof(i32)), *lcell = rs_alloc((size_t)nl, 4);
    i32 *lhead = rs_alloc((size_t)nl, sizeof(i32)), *ltail = rs_alloc((size_t)nl, 4);
    i32 *lseen = rs_alloc((size_t)nl, sizeof(i32)), *tnext = rs_alloc((size_t)m, 4);
    i64 *stamp = rs_alloc((size_t)n, sizeof(i64));
    i32 *new_cell = rs_alloc((size_t)n, 4), *old_cell = rs_alloc((size_t)n, 4);
    i32 *sources = rs_alloc((size_t)n, sizeof(i32));
    i32 *init_order = rs_alloc((size_t)n, 4), *init_off = rs_alloc((size_t)k0 + 1, 4);
    P.elems = rs_alloc((size_t)n, 4);
    P.loc = rs_alloc((size_t)n, 4);
    P.blk = rs_alloc((size_t)n, 4);
    P.first = rs_alloc((size_t)n, 4);
    P.end = rs_alloc((size_t)n, 4);
    P.marked = rs_zalloc((size_t)n, 4);
    P.touched = rs_alloc((size_t)n, 4);
    P.comp_of = rs_zalloc((size_t)n, 4);
    P.pos_in = rs_alloc((size_t)n, 4);
    P.stack = rs_alloc((size_t)n + 1, 4);
    P.members = rs_zalloc((size_t)n, sizeof(ivec));
    if (!by_label || !label_off || !out_order || !out_off || !incoming || !in_first ||
        !tcell || !cnt || !cell_free || !lstamp || !lcell || !lhead || !ltail || !lseen ||
        !tnext || !stamp || !new_cell || !old_cell || !sources || !init_order || !init_off ||
        !P.elems || !P.loc || !P.blk || !P.first || !P.end || !P.marked || !P.touched ||
        !P.comp_of || !P.pos_in || !P.stack || !P.members)
        goto done;
    /* the blocks of start, each a slice in state order */
    if (rs_group(n, start, k0, init_order, init_off)) goto done;
    for (i32 i = 0; i < n; i++) {
        i32 s = init_order[i];
        P.elems[i] = s;
        P.loc[s] = i;
        P.blk[s] = (i32)start[s];
    }
    for (i32 b = 0; b < k0; b++) {
        P.first[b] = init_off[b];
        P.end[b] = init_off[b + 1];
    }
    P.nblocks = k0;
    /* stable with respect to the whole state set, label by label */
    if (rs_group(m, lab, nl, by_label, label_off)) goto done;
    for (i32 a = 0; a < nl; a++) {
        for (i32 j = label_off[a]; j < label_off[a + 1]; j++) mark(&P, (i32)src[by_label[j]]);
        if (split(&P)) goto done;
    }
    /* count cells: one per (source, label), all targets in the one compound block */
    if (rs_group(m, src, n, out_order, out_off)) goto done;
    for (i32 a = 0; a < nl; a++) lstamp[a] = -1;
    i32 ncells = 0;
    for (i32 s = 0; s < n; s++) {
        for (i32 j = out_off[s]; j < out_off[s + 1]; j++) {
            i32 t = out_order[j], a = (i32)lab[t];
            if (lstamp[a] != s) {
                lstamp[a] = s;
                lcell[a] = ncells;
                cnt[ncells++] = 0;
            }
            tcell[t] = lcell[a];
            cnt[lcell[a]]++;
        }
    }
    i32 nfree = 0;
    for (i32 c = 2 * (i32)m; c >= ncells; c--) cell_free[nfree++] = c;
    if (rs_group(m, dst, n, incoming, in_first)) goto done;
    /* one compound block holding every block */
    P.ncomp = 1;
    if (ivec_reserve(&P.members[0], P.nblocks)) goto done;
    for (i32 b = 0; b < P.nblocks; b++) {
        P.members[0].a[b] = b;
        P.pos_in[b] = b;
    }
    P.members[0].n = P.nblocks;
    if (P.nblocks > 1) P.stack[P.nstack++] = 0;
    P.registering = 1;
    for (i32 s = 0; s < n; s++) stamp[s] = 0;
    for (i32 a = 0; a < nl; a++) lstamp[a] = -1;
    i64 clock = 0;
    i32 round = 0;
    while (P.nstack) {
        i32 c = P.stack[P.nstack - 1];
        ivec *group = &P.members[c];
        if (group->n < 2) {
            P.nstack--;
            continue;
        }
        i32 g0 = group->a[0], g1 = group->a[1];
        i32 b = (P.end[g0] - P.first[g0] <= P.end[g1] - P.first[g1]) ? g0 : g1;
        i32 last = group->a[group->n - 1];
        group->a[P.pos_in[b]] = last;
        P.pos_in[last] = P.pos_in[b];
        group->n--;
        i32 nc = P.ncomp++;
        P.comp_of[b] = nc;
        P.pos_in[b] = 0;
        if (ivec_push(&P.members[nc], b)) goto done;
        /* the transitions into B grouped by label, in order of first use */
        i32 nseen = 0;
        round++;
        for (i32 i = P.first[b]; i < P.end[b]; i++) {
            i32 x = P.elems[i];
            for (i32 j = in_first[x]; j < in_first[x + 1]; j++) {
                i32 t = incoming[j], a = (i32)lab[t];
                tnext[t] = -1;
                if (lstamp[a] != round) {
                    lstamp[a] = round;
                    lhead[a] = t;
                    lseen[nseen++] = a;
                } else {
                    tnext[ltail[a]] = t;
                }
                ltail[a] = t;
            }
        }
        for (i32 q = 0; q < nseen; q++) {
            clock++;
            i32 ns = 0;
            for (i32 t = lhead[lseen[q]]; t >= 0; t = tnext[t]) {
                i32 s = (i32)src[t];
                if (stamp[s] != clock) {
                    stamp[s] = clock;
                    i32 fresh = cell_free[--nfree];
                    cnt[fresh] = 0;
                    new_cell[s] = fresh;
                    old_cell[s] = tcell[t];
                    sources[ns++] = s;
                }
                cnt[tcell[t]]--;
                cnt[new_cell[s]]++;
                tcell[t] = new_cell[s];
            }
            for (i32 i = 0; i < ns; i++) mark(&P, sources[i]);
            if (split(&P)) goto done;
            for (i32 i = 0; i < ns; i++)
                if (cnt[old_cell[sources[i]]] == 0) mark(&P, sources[i]); /* B only */
            if (split(&P)) goto done;
            for (i32 i = 0; i < ns; i++)
                if (cnt[old_cell[sources[i]]] == 0) cell_free[nfree++] = old_cell[sources[i]];
        }
    }
    for (i32 s = 0; s < n; s++) out[s] = P.blk[s];
    rc = 0;
done:
    if (P.members)
        for (i32 c = 0; c < P.ncomp && c < n; c++) free(P.members[c].a);
    void *all[] = {by_label, label_off, out_order, out_off, incoming, in_first, tcell, cnt,
                   cell_free, lstamp, lcell, lhead, ltail, lseen, tnext, stamp, new_cell,
                   old_cell, sources, init_order, init_off, P.elems, P.loc, P.blk, P.first,
                   P.end, P.marked, P.touched, P.comp_of, P.pos_in, P.stack, P.members};
    for (size_t i = 0; i < sizeof(all) / sizeof(all[0]); i++) free(all[i]);
    return rc;
}
