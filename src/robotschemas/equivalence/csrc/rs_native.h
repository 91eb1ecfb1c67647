/* The native core of robotschemas.equivalence: shared declarations.
 *
 * Every function here is a C port of a pure-Python (or numpy) function of the package
 * that stays the reference: the tests run both on the same inputs and require the same
 * answers.  Inputs are arrays of int64 (the LTS's own arrays); the algorithms work on
 * int32 indices, so sizes are checked below INT32_MAX by the bindings (module.c).
 * Every function returns 0 on success and -1 when memory ran out (nothing leaks).
 */
#ifndef RS_NATIVE_H
#define RS_NATIVE_H

#include <stddef.h>
#include <stdint.h>

typedef int32_t i32;
typedef int64_t i64;

/* A growable array of i32 (data may be NULL while cap == 0). */
typedef struct {
    i32 *a;
    i32 n, cap;
} ivec;

int ivec_push(ivec *v, i32 x);
int ivec_reserve(ivec *v, i32 cap);

/* Allocate count elements of size bytes each (NULL on failure or overflow). */
void *rs_alloc(size_t count, size_t size);
void *rs_zalloc(size_t count, size_t size);

/* Counting sort: order[offset[k]..offset[k+1]) are the indices i with keys[i] == k, in
 * increasing i (stable); offset has nkeys + 1 entries. */
int rs_group(i64 count, const i64 *keys, i32 nkeys, i32 *order, i32 *offset);

/* graph.c */
int rs_reachable(i32 n, i32 initial, i64 m, const i64 *src, const i64 *dst, uint8_t *seen);
int rs_sccs(i32 n, i64 m, const i64 *src, const i64 *dst, i64 *comp);

/* paige_tarjan.c: the coarsest stable refinement of start (blocks 0..k-1). */
int rs_paige_tarjan(i32 n, i32 nlabels, i64 m, const i64 *src, const i64 *lab,
                    const i64 *dst, const i64 *start, i64 *out);

/* groote_wijs.c: stuttering classes of a Kripke structure; *work gets the step count. */
int rs_groote_wijs(i32 n, i64 m, const i64 *src, const i64 *dst, const uint8_t *cand,
                   const i64 *init, i64 *out, i64 *work);

/* aut.c: */
/* The bytes of the lines (S,"L",T)\n, label L quoted: table[toff[a]..toff[a+1]). */
i64 rs_aut_size(i64 count, const i64 *src, const i64 *lab, const i64 *dst, const i64 *toff);
void rs_aut_format(i64 count, const i64 *src, const i64 *lab, const i64 *dst,
                   const uint8_t *table, const i64 *toff, uint8_t *out);

#endif
