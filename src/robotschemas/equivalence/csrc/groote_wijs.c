/* Branching bisimulation in O(m (log n + log |Act|)): the C port of
 * groote_wijs._refine (divergence-blind stuttering equivalence on the Kripke structure
 * of _kripke.py).  The data structures, the steps, their order and the work count are
 * those of the Python function (its docstring has the algorithm and the complexity
 * argument); the tests hold the two to the same partitions and the same work counts.
 *
 * Naming follows the Python code: nodes are states of the Kripke structure, edges are
 * its transitions; blocks are slices perm[bstart..bend) with the bottom nodes first
 * (perm[bstart..bbot)); constellations are member lists of blocks; a slice holds the
 * edges of one (source block, target constellation), contiguous in tarr; a cell counts
 * one node's edges into one constellation.
 */
#include <stdlib.h>
#include <string.h>

#include "rs_native.h"

/* growable parallel arrays of the slices and of the cells */
typedef struct {
    i32 *start, *end, *block, *cons, *next, *prev, *hits, *bl, *partner;
    i64 *pstamp;
    uint8_t *checked;
    i32 n, cap;
} slices;

typedef struct {
    i32 *cnt, *state, *sl, *next, *prev;
    i32 n, cap;
} cells;

typedef struct {
    i32 n, m;
    const i64 *esrc64, *edst64;
    i32 *esrc, *edst;
    i32 *oarr, *ostart, *iarr, *istart;
    i32 *io_arr, *io_start, *io_cnt, *io_pos, *ii_arr, *ii_start, *ii_cnt, *ii_pos;
    /* blocks (at most n) */
    i32 *perm, *pos, *blk, *bstart, *bbot, *bend, *bcons, *bhead, *btail;
    uint8_t *pending;
    i32 nblocks;
    /* constellations (at most n) */
    ivec *cmem;
    i32 *cpos, *cstack, *pstack;
    i32 ncons, ncstack, npstack;
    /* edges in slices */
    i32 *tarr, *tpos, *tslice, *tcell;
    slices S;
    ivec sl_free;
    cells C;
    ivec cell_free;
    /* per node scratch */
    i64 *flag, *inpos, *rstamp, *cstamp;
    i32 *rem, *newcell, *oldcell;
    /* per block scratch: marked lists */
    i64 *bmark;
    i32 *mcount, *moff, *oslice;
    /* scratch lists */
    i32 *f1, *f2, *xs, *cross, *direct, *marked_states, *marked_list, *mblocks, *sources;
    ivec touched, moved_from, todo;
    i64 work, token, batch, split_id;
} gw;

static int slices_grow(slices *S) {
    i64 want = S->cap ? 2 * (i64)S->cap : 64;
    if (want > INT32_MAX) return -1;
    size_t w = (size_t)want;
    i32 **fields[] = {&S->start, &S->end, &S->block, &S->cons, &S->next,
                      &S->prev, &S->hits, &S->bl, &S->partner};
    for (size_t i = 0; i < sizeof(fields) / sizeof(fields[0]); i++) {
        i32 *a = realloc(*fields[i], w * sizeof(i32));
        if (!a) return -1;
        *fields[i] = a;
    }
    i64 *p = realloc(S->pstamp, w * sizeof(i64));
    if (!p) return -1;
    S->pstamp = p;
    uint8_t *c = realloc(S->checked, w);
    if (!c) return -1;
    S->checked = c;
    S->cap = (i32)want;
    return 0;
}

static int cells_grow(cells *C) {
    i64 want = C->cap ? 2 * (i64)C->cap : 64;
    if (want > INT32_MAX) return -1;
    size_t w = (size_t)want;
    i32 **fields[] = {&C->cnt, &C->state, &C->sl, &C->next, &C->prev};
    for (size_t i = 0; i < sizeof(fields) / sizeof(fields[0]); i++) {
        i32 *a = realloc(*fields[i], w * sizeof(i32));
        if (!a) return -1;
        *fields[i] = a;
    }
    C->cap = (i32)want;
    return 0;
}

static void link_cell(gw *G, i32 c, i32 sl) {
    i32 h = G->S.bl[sl];
    G->C.sl[c] = sl;
    G->C.prev[c] = -1;
    G->C.next[c] = h;
    if (h >= 0) G->C.prev[h] = c;
    G->S.bl[sl] = c;
    G->S.hits[sl]++;
}

static void unlink_cell(gw *G, i32 c) {
    i32 sl = G->C.sl[c], p = G->C.prev[c], q = G->C.next[c];
    if (p >= 0)
        G->C.next[p] = q;
    else
        G->S.bl[sl] = q;
    if (q >= 0) G->C.prev[q] = p;
    G->C.sl[c] = -1;
    G->S.hits[sl]--;
}

static void slice_link(gw *G, i32 sl, i32 b, int at_head) {
    slices *S = &G->S;
    if (at_head) {
        i32 h = G->bhead[b];
        S->prev[sl] = -1;
        S->next[sl] = h;
        if (h >= 0)
            S->prev[h] = sl;
        else
            G->btail[b] = sl;
        G->bhead[b] = sl;
    } else {
        i32 t = G->btail[b];
        S->next[sl] = -1;
        S->prev[sl] = t;
        if (t >= 0)
            S->next[t] = sl;
        else
            G->bhead[b] = sl;
        G->btail[b] = sl;
    }
}

static void slice_unlink(gw *G, i32 sl) {
    slices *S = &G->S;
    i32 b = S->block[sl], p = S->prev[sl], q = S->next[sl];
    if (p >= 0)
        S->next[p] = q;
    else
        G->bhead[b] = q;
    if (q >= 0)
        S->prev[q] = p;
    else
        G->btail[b] = p;
}

/* a new empty slice of block b into constellation cons, at the end of parent's range */
static i32 new_slice(gw *G, i32 parent, i32 b, i32 cons) {
    slices *S = &G->S;
    i32 sl;
    if (G->sl_free.n) {
        sl = G->sl_free.a[--G->sl_free.n];
    } else {
        if (S->n == S->cap && slices_grow(S)) return -1;
        sl = S->n++;
        S->pstamp[sl] = 0;
        S->partner[sl] = 0;
    }
    S->start[sl] = S->end[sl] = S->end[parent];
    S->block[sl] = b;
    S->cons[sl] = cons;
    S->hits[sl] = 0;
    S->bl[sl] = -1;
    S->checked[sl] = S->checked[parent];
    slice_link(G, sl, b, !S->checked[sl]);
    return sl;
}

static int drop_empty(gw *G, ivec *list) {
    for (i32 i = 0; i < list->n; i++) {
        i32 sl = list->a[i];
        if (G->S.start[sl] == G->S.end[sl]) {
            slice_unlink(G, sl);
            if (ivec_push(&G->sl_free, sl)) return -1;
        }
    }
    return 0;
}

static void make_bottom(gw *G, i32 u) {
    i32 b = G->blk[u], p = G->pos[u], q = G->bbot[b];
    i32 v = G->perm[q];
    G->perm[p] = v;
    G->perm[q] = u;
    G->pos[v] = p;
    G->pos[u] = q;
    G->bbot[b] = q + 1;
    for (i32 j = G->ostart[u]; j < G->ostart[u + 1]; j++) {
        i32 e = G->oarr[j], c = G->tcell[e];
        if (G->C.sl[c] < 0) link_cell(G, c, G->tslice[e]);
    }
    G->work += G->ostart[u + 1] - G->ostart[u] + 1;
}

static int reset_checks(gw *G, i32 b) {
    i32 own = G->bcons[b];
    G->todo.n = 0;
    for (i32 sl = G->bhead[b]; sl >= 0; sl = G->S.next[sl])
        if (ivec_push(&G->todo, sl)) return -1;
    G->bhead[b] = G->btail[b] = -1;
    for (i32 i = 0; i < G->todo.n; i++) {
        i32 sl = G->todo.a[i];
        G->S.checked[sl] = G->S.cons[sl] == own;
        slice_link(G, sl, b, !G->S.checked[sl]);
    }
    G->work += G->todo.n;
    if (!G->pending[b]) {
        G->pending[b] = 1;
        G->pstack[G->npstack++] = b;
    }
    return 0;
}

/* Move the nodes part[0..np) of block r into a new block z; *track follows a slice. */
static int block_split(gw *G, i32 r, const i32 *part, i32 np, i32 *track, int tracked_new,
                       i32 *z_out) {
    i32 z = G->nblocks++, c = G->bcons[r];
    G->bcons[z] = c;
    G->pending[z] = G->pending[r];
    if (G->pending[r]) G->pstack[G->npstack++] = z;
    G->bhead[z] = G->btail[z] = -1;
    G->cpos[z] = G->cmem[c].n;
    if (ivec_push(&G->cmem[c], z)) return -1;
    if (G->cmem[c].n == 2) G->cstack[G->ncstack++] = c;
    i32 end = G->bend[r], bb = G->bbot[r];
    i32 *perm = G->perm, *pos = G->pos;
    /* non-bottom nodes of part to the end, then the bottom ones just before them */
    i32 k = end, nlb = 0;
    for (i32 i = 0; i < np; i++) {
        i32 s = part[i];
        if (pos[s] >= bb) {
            k--;
            i32 p = pos[s], v = perm[k];
            perm[p] = v;
            perm[k] = s;
            pos[v] = p;
            pos[s] = k;
        }
    }
    i32 zs = k;
    for (i32 i = 0; i < np; i++) {
        i32 s = part[i];
        if (pos[s] < bb) { /* bottom (a part never mixes: checked before the moves) */
            nlb++;
        }
    }
    /* the bottom nodes of part, in part's order (as the Python list lb) */
    for (i32 i = 0; i < np; i++) {
        i32 s = part[i];
        if (pos[s] >= zs || pos[s] >= bb) continue;
        bb--;
        i32 p = pos[s], v = perm[bb];
        perm[p] = v;
        perm[bb] = s;
        pos[v] = p;
        pos[s] = bb;
        zs--;
        v = perm[zs];
        perm[bb] = v;
        perm[zs] = s;
        pos[v] = bb;
        pos[s] = zs;
    }
    G->bbot[r] = bb;
    G->bend[r] = zs;
    G->bstart[z] = zs;
    G->bbot[z] = zs + nlb;
    G->bend[z] = end;
    for (i32 i = 0; i < np; i++) G->blk[part[i]] = z;
    G->batch++;
    i64 batch = G->batch;
    G->touched.n = 0;
    i64 moved = 0;
    slices *S = &G->S;
    for (i32 i = 0; i < np; i++) {
        i32 s = part[i];
        for (i32 j = G->ostart[s]; j < G->ostart[s + 1]; j++) {
            i32 e = G->oarr[j], sl = G->tslice[e];
            if (S->pstamp[sl] != batch) {
                S->pstamp[sl] = batch;
                i32 fresh = new_slice(G, sl, z, S->cons[sl]);
                if (fresh < 0) return -1;
                S = &G->S;
                S->partner[sl] = fresh;
                if (ivec_push(&G->touched, sl)) return -1;
            }
            i32 to = S->partner[sl];
            i32 p = G->tpos[e], last = S->end[sl] - 1;
            i32 f = G->tarr[last];
            G->tarr[p] = f;
            G->tarr[last] = e;
            G->tpos[f] = p;
            G->tpos[e] = last;
            S->end[sl] = S->start[to] = last;
            G->tslice[e] = to;
            i32 ce = G->tcell[e];
            if (G->C.sl[ce] == sl) {
                unlink_cell(G, ce);
                link_cell(G, ce, to);
            }
        }
        moved += G->ostart[s + 1] - G->ostart[s] + 1;
    }
    G->work += moved;
    i32 t = *track;
    if (t >= 0) {
        if (tracked_new)
            t = S->pstamp[t] == batch ? S->partner[t] : -1;
        else if (S->start[t] == S->end[t])
            t = -1;
    }
    *track = t;
    if (drop_empty(G, &G->touched)) return -1;
    *z_out = z;
    return 0;
}

/* Split block r into (reaches a direct node, does not); see the Python docstring.
 * Direct nodes: seeds (flagged tok) or the sources of slice sig.  Results in out[0..2]:
 * the block of the first part without new bottom nodes (or -1), that of the second part
 * (or -1), and the slice track followed into the part named by track_pos. */
static int refine(gw *G, i32 r, const i32 *seeds, i32 nseeds, i32 sig, i64 tok, i32 track,
                  int track_pos, int isolate, i32 *out) {
    G->split_id++;
    i64 sid = G->split_id;
    i32 cons = -1, lo = 0, hi = 0;
    slices *S = &G->S;
    if (sig >= 0) {
        cons = S->cons[sig];
        for (i32 c = S->bl[sig]; c >= 0; c = G->C.next[c]) G->flag[G->C.state[c]] = tok;
        lo = S->start[sig];
        hi = S->end[sig];
    }
    i32 bs = G->bstart[r], bb = G->bbot[r], size = G->bend[r] - bs;
    i32 *f1 = G->f1, *f2 = G->f2;
    i32 n1 = 0, n2 = 0;
    i32 i1 = 0, q1 = 0, e1 = 0, e1end = 0, q2 = 0, e2 = 0, e2end = 0, k2 = bs;
    i64 w1 = 0, d1 = 0, w2 = 0, d2 = 0;
    int pos_done = 0;
    const i32 *esrc = G->esrc, *edst = G->edst;
    for (;;) {
        if (w1 <= w2) {
            if (d1) {
                i64 t = d1 < w2 - w1 + 1 ? d1 : w2 - w1 + 1;
                d1 -= t;
                w1 += t;
                continue;
            }
            w1++;
            i32 u;
            if (e1 < e1end) {
                u = esrc[G->ii_arr[e1++]];
            } else if (q1 < n1) {
                i32 v = f1[q1++];
                e1 = G->ii_start[v];
                e1end = e1 + G->ii_cnt[v];
                d1 = G->ostart[v + 1] - G->ostart[v];
                continue;
            } else if (i1 < nseeds) {
                u = seeds[i1++];
            } else if (lo < hi) {
                u = esrc[G->tarr[lo++]];
            } else {
                pos_done = 1;
                break;
            }
            if (G->inpos[u] != sid) {
                G->inpos[u] = sid;
                f1[n1++] = u;
            }
        } else {
            if (d2) {
                i64 t = d2 < w1 - w2 + 1 ? d2 : w1 - w2 + 1;
                d2 -= t;
                w2 += t;
                continue;
            }
            w2++;
            if (e2 < e2end) {
                i32 u = esrc[G->ii_arr[e2++]];
                if (G->rstamp[u] != sid) {
                    G->rstamp[u] = sid;
                    G->rem[u] = G->io_cnt[u];
                }
                if (--G->rem[u]) continue;
                if (cons < 0) {
                    if (G->flag[u] == tok) continue;
                } else {
                    i32 j = G->ostart[u], jend = G->ostart[u + 1];
                    while (j < jend && G->bcons[G->blk[edst[G->oarr[j]]]] != cons) j++;
                    w2 += j - G->ostart[u];
                    if (j < jend) continue;
                }
                f2[n2++] = u;
            } else if (q2 < n2) {
                i32 v = f2[q2++];
                e2 = G->ii_start[v];
                e2end = e2 + G->ii_cnt[v];
                d2 = G->ostart[v + 1] - G->ostart[v];
            } else if (k2 < bb) {
                i32 u = G->perm[k2++];
                if (G->flag[u] != tok) f2[n2++] = u;
            } else {
                break;
            }
        }
    }
    G->work += w1 + w2;
    const i32 *part = pos_done ? f1 : f2;
    i32 np = pos_done ? n1 : n2;
    if (np == 0 || np == size) {
        if (pos_done == (np > 0)) { /* everything reaches a direct node */
            out[0] = r;
            out[1] = -1;
            out[2] = track_pos ? track : -1;
        } else {
            out[0] = -1;
            out[1] = r;
            out[2] = track_pos ? -1 : track;
        }
        return 0;
    }
    i32 z;
    if (block_split(G, r, part, np, &track, pos_done == track_pos, &z)) return -1;
    i32 posb = pos_done ? z : r, negb = pos_done ? r : z;
    /* the edges from pos into neg are no longer inert */
    i32 ncross = 0;
    if (pos_done) {
        for (i32 i = 0; i < np; i++) {
            i32 v = part[i];
            for (i32 j = G->io_start[v]; j < G->io_start[v] + G->io_cnt[v]; j++) {
                i32 e = G->io_arr[j];
                if (G->blk[edst[e]] != z) G->cross[ncross++] = e;
            }
            G->work += G->io_cnt[v];
        }
    } else {
        for (i32 i = 0; i < np; i++) {
            i32 v = part[i];
            for (i32 j = G->ii_start[v]; j < G->ii_start[v] + G->ii_cnt[v]; j++) {
                i32 e = G->ii_arr[j];
                if (G->blk[esrc[e]] != z) G->cross[ncross++] = e;
            }
            G->work += G->ii_cnt[v];
        }
    }
    G->token++;
    i64 xtok = G->token;
    i32 nxs = 0;
    for (i32 i = 0; i < ncross; i++) {
        i32 e = G->cross[i], u = esrc[e], w = edst[e];
        i32 p = G->io_pos[e], last = G->io_start[u] + G->io_cnt[u] - 1;
        i32 f = G->io_arr[last];
        G->io_arr[p] = f;
        G->io_arr[last] = e;
        G->io_pos[f] = p;
        G->io_pos[e] = last;
        G->io_cnt[u]--;
        p = G->ii_pos[e];
        last = G->ii_start[w] + G->ii_cnt[w] - 1;
        f = G->ii_arr[last];
        G->ii_arr[p] = f;
        G->ii_arr[last] = e;
        G->ii_pos[f] = p;
        G->ii_pos[e] = last;
        G->ii_cnt[w]--;
        if (G->flag[u] != xtok) {
            G->flag[u] = xtok;
            G->xs[nxs++] = u;
        }
        if (G->io_cnt[u] == 0) make_bottom(G, u);
    }
    G->work += ncross;
    if (isolate && nxs) {
        i32 sub[3];
        if (refine(G, posb, G->xs, nxs, -1, xtok, track, 0, 0, sub)) return -1;
        if (sub[0] >= 0 && reset_checks(G, sub[0])) return -1;
        out[0] = sub[1];
        out[1] = negb;
        out[2] = sub[2];
        return 0;
    }
    out[0] = posb;
    out[1] = negb;
    out[2] = track;
    return 0;
}

static i64 new_token(gw *G) { return ++G->token; }

/* One round: split off the smaller of two blocks of a compound constellation. */
static int round_of(gw *G, i32 big) {
    ivec *members = &G->cmem[big];
    i32 b0 = members->a[0], b1 = members->a[1];
    i32 small = (G->bend[b0] - G->bstart[b0] <= G->bend[b1] - G->bstart[b1]) ? b0 : b1;
    i32 last = members->a[members->n - 1];
    members->a[G->cpos[small]] = last;
    G->cpos[last] = G->cpos[small];
    members->n--;
    i32 new_c = G->ncons++;
    if (ivec_push(&G->cmem[new_c], small)) return -1;
    G->cpos[small] = 0;
    G->bcons[small] = new_c;
    /* move the edges into the small block to new cells and slices; mark sources */
    i64 batch = ++G->batch;
    i64 mtok = new_token(G);
    i32 nsources = 0, nmarked = 0, nmblocks = 0;
    G->moved_from.n = 0;
    for (i32 i = G->bstart[small]; i < G->bend[small]; i++) {
        i32 x = G->perm[i];
        for (i32 j = G->istart[x]; j < G->istart[x + 1]; j++) {
            i32 e = G->iarr[j], s = G->esrc[e], sl = G->tslice[e];
            if (G->S.pstamp[sl] != batch) {
                G->S.pstamp[sl] = batch;
                i32 fresh = new_slice(G, sl, G->S.block[sl], new_c);
                if (fresh < 0 || ivec_push(&G->moved_from, sl)) return -1;
                G->S.partner[sl] = fresh;
            }
            i32 to = G->S.partner[sl];
            i32 p = G->tpos[e], lastpos = G->S.end[sl] - 1;
            i32 f = G->tarr[lastpos];
            G->tarr[p] = f;
            G->tarr[lastpos] = e;
            G->tpos[f] = p;
            G->tpos[e] = lastpos;
            G->S.end[sl] = G->S.start[to] = lastpos;
            G->tslice[e] = to;
            i32 c = G->tcell[e];
            if (G->cstamp[s] != batch) {
                G->cstamp[s] = batch;
                i32 nc;
                if (G->cell_free.n) {
                    nc = G->cell_free.a[--G->cell_free.n];
                } else {
                    if (G->C.n == G->C.cap && cells_grow(&G->C)) return -1;
                    nc = G->C.n++;
                }
                G->C.cnt[nc] = 0;
                G->C.state[nc] = s;
                G->C.sl[nc] = -1;
                G->newcell[s] = nc;
                G->oldcell[s] = c;
                G->sources[nsources++] = s;
                if (G->pos[s] < G->bbot[G->blk[s]]) link_cell(G, nc, to);
            }
            i32 nc = G->newcell[s];
            G->C.cnt[c]--;
            G->C.cnt[nc]++;
            G->tcell[e] = nc;
            i32 rb = G->blk[s];
            if (rb != small && G->flag[s] != mtok) {
                G->flag[s] = mtok;
                if (G->bmark[rb] != batch) {
                    G->bmark[rb] = batch;
                    G->mcount[rb] = 0;
                    G->oslice[rb] = sl;
                    G->mblocks[nmblocks++] = rb;
                }
                G->mcount[rb]++;
                G->marked_list[nmarked++] = s;
            }
        }
        G->work += G->istart[x + 1] - G->istart[x] + 1;
    }
    for (i32 i = 0; i < nsources; i++) {
        i32 c = G->oldcell[G->sources[i]];
        if (G->C.cnt[c] == 0) {
            if (G->C.sl[c] >= 0) unlink_cell(G, c);
            if (ivec_push(&G->cell_free, c)) return -1;
        }
    }
    /* the marked nodes grouped by block, blocks in order of first marking */
    i32 at = 0;
    for (i32 i = 0; i < nmblocks; i++) {
        i32 rb = G->mblocks[i];
        G->moff[rb] = at;
        at += G->mcount[rb];
        G->mcount[rb] = 0;
        i32 sl = G->oslice[rb];
        if (G->S.start[sl] == G->S.end[sl]) G->oslice[rb] = -1;
    }
    for (i32 i = 0; i < nmarked; i++) {
        i32 s = G->marked_list[i], rb = G->blk[s];
        G->marked_states[G->moff[rb] + G->mcount[rb]++] = s;
    }
    if (drop_empty(G, &G->moved_from)) return -1;
    /* the small block under the rest of its old constellation */
    i64 btok = new_token(G);
    i32 ndirect = 0;
    for (i32 i = G->bstart[small]; i < G->bend[small]; i++) {
        i32 s = G->perm[i];
        for (i32 j = G->ostart[s]; j < G->ostart[s + 1]; j++) {
            if (G->bcons[G->blk[G->edst[G->oarr[j]]]] == big) {
                G->flag[s] = btok;
                G->direct[ndirect++] = s;
                break;
            }
        }
        G->work += G->ostart[s + 1] - G->ostart[s] + 1;
    }
    i32 res[3];
    if (ndirect && refine(G, small, G->direct, ndirect, -1, btok, -1, 1, 1, res)) return -1;
    /* every marked block under the small block, and (if outside) under the rest */
    for (i32 i = 0; i < nmblocks; i++) {
        i32 rb = G->mblocks[i];
        int outside = G->bcons[rb] != big;
        i32 track = outside ? G->oslice[rb] : -1;
        if (refine(G, rb, G->marked_states + G->moff[rb], G->mcount[rb], -1, mtok, track, 1,
                   1, res))
            return -1;
        i32 posb = res[0];
        track = res[2];
        if (outside && posb >= 0 && track >= 0 &&
            refine(G, posb, NULL, 0, track, new_token(G), -1, 1, 1, res))
            return -1;
    }
    /* stabilise the blocks with new bottom nodes */
    while (G->npstack) {
        i32 q = G->pstack[--G->npstack];
        while (G->pending[q]) {
            i32 h = G->bhead[q];
            if (h < 0 || G->S.checked[h]) {
                G->pending[q] = 0;
                break;
            }
            G->work++;
            if (G->S.hits[h] == G->bbot[q] - G->bstart[q]) {
                G->S.checked[h] = 1;
                slice_unlink(G, h);
                slice_link(G, h, q, 0);
                continue;
            }
            if (refine(G, q, NULL, 0, h, new_token(G), -1, 1, 1, res)) return -1;
            if (res[0] == q && res[1] < 0) return -2; /* would be a bug */
        }
    }
    return 0;
}

static void gw_free(gw *G) {
    void *all[] = {G->esrc, G->edst, G->oarr, G->ostart, G->iarr, G->istart, G->io_arr,
                   G->io_start, G->io_cnt, G->io_pos, G->ii_arr, G->ii_start, G->ii_cnt,
                   G->ii_pos, G->perm, G->pos, G->blk, G->bstart, G->bbot, G->bend, G->bcons,
                   G->bhead, G->btail, G->pending, G->cpos, G->cstack, G->pstack, G->tarr,
                   G->tpos, G->tslice, G->tcell, G->flag, G->inpos, G->rstamp, G->cstamp,
                   G->rem, G->newcell, G->oldcell, G->bmark, G->mcount, G->moff, G->oslice,
                   G->f1, G->f2, G->xs, G->cross, G->direct, G->marked_states,
                   G->marked_list, G->mblocks, G->sources, G->sl_free.a, G->cell_free.a,
                   G->touched.a, G->moved_from.a, G->todo.a, G->S.start, G->S.end,
                   G->S.block, G->S.cons, G->S.next, G->S.prev, G->S.hits, G->S.bl,
                   G->S.partner, G->S.pstamp, G->S.checked, G->C.cnt, G->C.state, G->C.sl,
                   G->C.next, G->C.prev};
    if (G->cmem)
        for (i32 c = 0; c < G->ncons; c++) free(G->cmem[c].a);
    free(G->cmem);
    for (size_t i = 0; i < sizeof(all) / sizeof(all[0]); i++) free(all[i]);
}

int rs_groote_wijs(i32 n, i64 m64, const i64 *src, const i64 *dst, const uint8_t *cand,
                   const i64 *init, i64 *out, i64 *work) {
    gw G0 = {0}, *G = &G0;
    i32 m = (i32)m64;
    int rc = -1;
    G->n = n;
    G->m = m;
    size_t N = (size_t)n, M = (size_t)m;
    i32 k0 = 0;
    for (i32 s = 0; s < n; s++)
        if (init[s] + 1 > k0) k0 = (i32)(init[s] + 1);
    i64 *cand_src = rs_alloc(M, sizeof(i64)), *cand_dst = rs_alloc(M, sizeof(i64));
    i32 *cidx = rs_alloc(M, sizeof(i32)), *order = rs_alloc(N > M ? N : M, sizeof(i32));
    i32 *off = rs_alloc(2 * (size_t)k0 + 1, sizeof(i32));
    i64 *keys = rs_alloc(N > M ? N : M, sizeof(i64));
    G->esrc = rs_alloc(M, 4);
    G->edst = rs_alloc(M, 4);
    G->oarr = rs_alloc(M, 4);
    G->ostart = rs_alloc(N + 1, 4);
    G->iarr = rs_alloc(M, 4);
    G->istart = rs_alloc(N + 1, 4);
    G->io_arr = rs_alloc(M, 4);
    G->io_start = rs_alloc(N + 1, 4);
    G->io_cnt = rs_alloc(N, 4);
    G->io_pos = rs_zalloc(M, 4);
    G->ii_arr = rs_alloc(M, 4);
    G->ii_start = rs_alloc(N + 1, 4);
    G->ii_cnt = rs_alloc(N, 4);
    G->ii_pos = rs_zalloc(M, 4);
    G->perm = rs_alloc(N, 4);
    G->pos = rs_alloc(N, 4);
    G->blk = rs_alloc(N, 4);
    G->bstart = rs_alloc(N, 4);
    G->bbot = rs_alloc(N, 4);
    G->bend = rs_alloc(N, 4);
    G->bcons = rs_zalloc(N, 4);
    G->bhead = rs_alloc(N, 4);
    G->btail = rs_alloc(N, 4);
    G->pending = rs_zalloc(N, 1);
    G->cmem = rs_zalloc(N, sizeof(ivec));
    G->cpos = rs_alloc(N, 4);
    G->cstack = rs_alloc(N + 1, 4);
    G->pstack = rs_alloc(N + 1, 4);
    G->tarr = rs_alloc(M, 4);
    G->tpos = rs_alloc(M, 4);
    G->tslice = rs_alloc(M, 4);
    G->tcell = rs_alloc(M, 4);
    G->flag = rs_zalloc(N, 8);
    G->inpos = rs_zalloc(N, 8);
    G->rstamp = rs_zalloc(N, 8);
    G->cstamp = rs_zalloc(N, 8);
    G->rem = rs_zalloc(N, 4);
    G->newcell = rs_zalloc(N, 4);
    G->oldcell = rs_zalloc(N, 4);
    G->bmark = rs_zalloc(N, 8);
    G->mcount = rs_zalloc(N, 4);
    G->moff = rs_zalloc(N, 4);
    G->oslice = rs_zalloc(N, 4);
    G->f1 = rs_alloc(N, 4);
    G->f2 = rs_alloc(N, 4);
    G->xs = rs_alloc(N, 4);
    G->cross = rs_alloc(M, 4);
    G->direct = rs_alloc(N, 4);
    G->marked_states = rs_alloc(N, 4);
    G->marked_list = rs_alloc(N, 4);
    G->mblocks = rs_alloc(N, 4);
    G->sources = rs_alloc(N, 4);
    if (!cand_src || !cand_dst || !cidx || !order || !off || !keys || !G->esrc || !G->edst ||
        !G->oarr || !G->ostart || !G->iarr || !G->istart || !G->io_arr || !G->io_start ||
        !G->io_cnt || !G->io_pos || !G->ii_arr || !G->ii_start || !G->ii_cnt || !G->ii_pos ||
        !G->perm || !G->pos || !G->blk || !G->bstart || !G->bbot || !G->bend || !G->bcons ||
        !G->bhead || !G->btail || !G->pending || !G->cmem || !G->cpos || !G->cstack ||
        !G->pstack || !G->tarr || !G->tpos || !G->tslice || !G->tcell || !G->flag ||
        !G->inpos || !G->rstamp || !G->cstamp || !G->rem || !G->newcell || !G->oldcell ||
        !G->bmark || !G->mcount || !G->moff || !G->oslice || !G->f1 || !G->f2 || !G->xs ||
        !G->cross || !G->direct || !G->marked_states || !G->marked_list || !G->mblocks ||
        !G->sources)
        goto done;
    for (i32 e = 0; e < m; e++) {
        G->esrc[e] = (i32)src[e];
        G->edst[e] = (i32)dst[e];
    }
    G->esrc64 = src;
    G->edst64 = dst;
    if (rs_group(m, src, n, G->oarr, G->ostart) || rs_group(m, dst, n, G->iarr, G->istart))
        goto done;
    /* inert candidates: per node, its inert out-edges (and in-edges) */
    i32 nc = 0;
    for (i32 e = 0; e < m; e++)
        if (cand[e]) {
            cidx[nc] = e;
            cand_src[nc] = src[e];
            cand_dst[nc++] = dst[e];
        }
    if (rs_group(nc, cand_src, n, order, G->io_start)) goto done;
    for (i32 j = 0; j < nc; j++) G->io_arr[j] = cidx[order[j]];
    if (rs_group(nc, cand_dst, n, order, G->ii_start)) goto done;
    for (i32 j = 0; j < nc; j++) G->ii_arr[j] = cidx[order[j]];
    for (i32 s = 0; s < n; s++) {
        G->io_cnt[s] = G->io_start[s + 1] - G->io_start[s];
        G->ii_cnt[s] = G->ii_start[s + 1] - G->ii_start[s];
    }
    for (i32 j = 0; j < nc; j++) {
        G->io_pos[G->io_arr[j]] = j;
        G->ii_pos[G->ii_arr[j]] = j;
    }
    /* blocks: by initial block, bottom nodes first (stable) */
    for (i32 s = 0; s < n; s++) keys[s] = 2 * init[s] + (G->io_cnt[s] > 0);
    if (rs_group(n, keys, 2 * k0, order, off)) goto done;
    for (i32 i = 0; i < n; i++) {
        G->perm[i] = order[i];
        G->pos[order[i]] = i;
    }
    for (i32 s = 0; s < n; s++) G->blk[s] = (i32)init[s];
    for (i32 b = 0; b < k0; b++) {
        G->bstart[b] = off[2 * b];
        G->bbot[b] = off[2 * b + 1];
        G->bend[b] = off[2 * b + 2];
        G->bhead[b] = G->btail[b] = -1;
    }
    G->nblocks = k0;
    G->ncons = 1;
    if (ivec_reserve(&G->cmem[0], k0)) goto done;
    for (i32 b = 0; b < k0; b++) {
        G->cmem[0].a[b] = b;
        G->cpos[b] = b;
    }
    G->cmem[0].n = k0;
    if (k0 > 1) G->cstack[G->ncstack++] = 0;
    /* slices: the edges of one source block, in edge order */
    for (i32 e = 0; e < m; e++) keys[e] = init[src[e]];
    if (rs_group(m, keys, k0, G->tarr, off)) goto done;
    for (i32 i = 0; i < m; i++) G->tpos[G->tarr[i]] = i;
    for (i32 b = 0; b < k0; b++) {
        if (off[b + 1] == off[b]) continue;
        if (G->S.n == G->S.cap && slices_grow(&G->S)) goto done;
        i32 sl = G->S.n++;
        G->S.start[sl] = off[b];
        G->S.end[sl] = off[b + 1];
        G->S.block[sl] = b;
        G->S.cons[sl] = 0;
        G->S.next[sl] = G->S.prev[sl] = -1;
        G->S.checked[sl] = 0;
        G->S.hits[sl] = 0;
        G->S.bl[sl] = -1;
        G->S.pstamp[sl] = 0;
        G->S.partner[sl] = 0;
        G->bhead[b] = G->btail[b] = sl;
        off[b] = sl; /* from here on: the slice of block b */
    }
    for (i32 e = 0; e < m; e++) G->tslice[e] = off[init[src[e]]];
    /* cells: one per node, shared by its edges (all into the one constellation) */
    while (G->C.cap < n) {
        if (cells_grow(&G->C)) goto done;
    }
    G->C.n = n;
    for (i32 e = 0; e < m; e++) G->tcell[e] = G->esrc[e];
    for (i32 s = 0; s < n; s++) {
        G->C.cnt[s] = G->ostart[s + 1] - G->ostart[s];
        G->C.state[s] = s;
        G->C.sl[s] = G->C.next[s] = G->C.prev[s] = -1;
    }
    for (i32 s = 0; s < n; s++)
        if (G->io_cnt[s] == 0 && G->C.cnt[s]) link_cell(G, s, G->tslice[G->oarr[G->ostart[s]]]);
    G->work = (i64)n + m;
    while (G->ncstack) {
        i32 big = G->cstack[G->ncstack - 1];
        if (G->cmem[big].n < 2) {
            G->ncstack--;
            continue;
        }
        rc = round_of(G, big);
        if (rc) goto done;
    }
    for (i32 s = 0; s < n; s++) out[s] = G->blk[s];
    *work = G->work;
    rc = 0;
done:
    free(cand_src);
    free(cand_dst);
    free(cidx);
    free(order);
    free(off);
    free(keys);
    gw_free(G);
    return rc;
}
