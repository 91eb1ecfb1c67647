/* robotschemas.equivalence._native: the Python bindings of the native core.
 *
 * Arrays come in through the buffer protocol (C-contiguous numpy arrays): int64 for
 * states, labels and block ids, one byte per flag; results go into arrays the caller
 * allocated.  Every argument is checked here (lengths, ranges, sizes below INT32_MAX),
 * so a wrong call raises ValueError instead of touching memory it must not; the work
 * itself runs without the GIL.  The Python modules that call these functions
 * (partition, groote_wijs, branching, _common, _aut_write) keep their own
 * implementation as the fallback and the reference.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include "rs_native.h"

#define LIMIT ((i64)INT32_MAX / 4)

typedef struct {
    Py_buffer view;
    i64 len;
} arg;

static int get(PyObject *obj, arg *a, int writable, size_t item, const char *name) {
    if (PyObject_GetBuffer(obj, &a->view, (writable ? PyBUF_WRITABLE : 0) | PyBUF_C_CONTIGUOUS)) {
        PyErr_Format(PyExc_TypeError, "%s must be a contiguous%s buffer", name,
                     writable ? " writable" : "");
        return -1;
    }
    if (a->view.len % (Py_ssize_t)item) {
        PyBuffer_Release(&a->view);
        PyErr_Format(PyExc_ValueError, "%s must hold %d-byte items", name, (int)item);
        return -1;
    }
    a->len = (i64)(a->view.len / (Py_ssize_t)item);
    return 0;
}

static void release(arg *args, int count) {
    for (int i = 0; i < count; i++)
        if (args[i].view.obj) PyBuffer_Release(&args[i].view);
}

static int in_range(const arg *a, i64 hi, const char *name) {
    const i64 *v = a->view.buf;
    for (i64 i = 0; i < a->len; i++)
        if (v[i] < 0 || v[i] >= hi) {
            PyErr_Format(PyExc_ValueError, "%s[%lld] = %lld is outside 0..%lld", name,
                         (long long)i, (long long)v[i], (long long)hi - 1);
            return -1;
        }
    return 0;
}

static int same_len(i64 want, const arg *a, const char *name) {
    if (a->len != want) {
        PyErr_Format(PyExc_ValueError, "%s must have %lld items, not %lld", name,
                     (long long)want, (long long)a->len);
        return -1;
    }
    return 0;
}

static int small_enough(i64 n, i64 m) {
    if (n < 1 || n > LIMIT || m > LIMIT) {
        PyErr_SetString(PyExc_ValueError, "the native core takes 1 to 536870911 states and "
                        "at most 536870911 transitions");
        return -1;
    }
    return 0;
}

static PyObject *failed(int rc) {
    if (rc == -2) return PyErr_Format(PyExc_RuntimeError, "native refinement: an unstable "
                                      "slice did not split its block (a bug)");
    return PyErr_NoMemory();
}

PyDoc_STRVAR(reachable_doc, "reachable(initial, src, dst, seen)\n\n"
             "Set seen[s] (one byte per state) for every state reachable from initial.");

static PyObject *py_reachable(PyObject *self, PyObject *args) {
    long long initial;
    PyObject *o[3];
    arg a[3] = {0};
    if (!PyArg_ParseTuple(args, "LOOO", &initial, &o[0], &o[1], &o[2])) return NULL;
    PyObject *res = NULL;
    if (get(o[0], &a[0], 0, 8, "src") || get(o[1], &a[1], 0, 8, "dst") ||
        get(o[2], &a[2], 1, 1, "seen"))
        goto done;
    i64 n = a[2].len, m = a[0].len;
    if (small_enough(n, m) || same_len(m, &a[1], "dst") || in_range(&a[0], n, "src") ||
        in_range(&a[1], n, "dst"))
        goto done;
    if (initial < 0 || initial >= n) {
        PyErr_SetString(PyExc_ValueError, "initial is not a state");
        goto done;
    }
    int rc;
    Py_BEGIN_ALLOW_THREADS
    rc = rs_reachable((i32)n, (i32)initial, m, a[0].view.buf, a[1].view.buf, a[2].view.buf);
    Py_END_ALLOW_THREADS
    if (rc) {
        failed(rc);
        goto done;
    }
    res = Py_NewRef(Py_None);
done:
    release(a, 3);
    return res;
}

PyDoc_STRVAR(sccs_doc, "sccs(src, dst, comp)\n\n"
             "Strongly connected components (iterative Tarjan): comp[s] per node.");

static PyObject *py_sccs(PyObject *self, PyObject *args) {
    PyObject *o[3];
    arg a[3] = {0};
    if (!PyArg_ParseTuple(args, "OOO", &o[0], &o[1], &o[2])) return NULL;
    PyObject *res = NULL;
    if (get(o[0], &a[0], 0, 8, "src") || get(o[1], &a[1], 0, 8, "dst") ||
        get(o[2], &a[2], 1, 8, "comp"))
        goto done;
    i64 n = a[2].len, m = a[0].len;
    if (small_enough(n, m) || same_len(m, &a[1], "dst") || in_range(&a[0], n, "src") ||
        in_range(&a[1], n, "dst"))
        goto done;
    int rc;
    Py_BEGIN_ALLOW_THREADS
    rc = rs_sccs((i32)n, m, a[0].view.buf, a[1].view.buf, a[2].view.buf);
    Py_END_ALLOW_THREADS
    if (rc) {
        failed(rc);
        goto done;
    }
    res = Py_NewRef(Py_None);
done:
    release(a, 3);
    return res;
}

PyDoc_STRVAR(pt_doc, "paige_tarjan(labels, src, lab, dst, start, out)\n\n"
             "The coarsest stable refinement of the partition start (block ids 0..k-1)\n"
             "into out (block id per state, not canonical).");

static PyObject *py_paige_tarjan(PyObject *self, PyObject *args) {
    long long labels;
    PyObject *o[5];
    arg a[5] = {0};
    if (!PyArg_ParseTuple(args, "LOOOOO", &labels, &o[0], &o[1], &o[2], &o[3], &o[4]))
        return NULL;
    PyObject *res = NULL;
    if (get(o[0], &a[0], 0, 8, "src") || get(o[1], &a[1], 0, 8, "lab") ||
        get(o[2], &a[2], 0, 8, "dst") || get(o[3], &a[3], 0, 8, "start") ||
        get(o[4], &a[4], 1, 8, "out"))
        goto done;
    i64 n = a[3].len, m = a[0].len;
    if (small_enough(n, m) || labels < 0 || labels > LIMIT) {
        if (!PyErr_Occurred()) PyErr_SetString(PyExc_ValueError, "bad label count");
        goto done;
    }
    if (same_len(m, &a[1], "lab") || same_len(m, &a[2], "dst") || same_len(n, &a[4], "out") ||
        in_range(&a[0], n, "src") || in_range(&a[1], labels ? labels : 1, "lab") ||
        in_range(&a[2], n, "dst") || in_range(&a[3], n, "start"))
        goto done;
    int rc;
    Py_BEGIN_ALLOW_THREADS
    rc = rs_paige_tarjan((i32)n, (i32)labels, m, a[0].view.buf, a[1].view.buf, a[2].view.buf,
                         a[3].view.buf, a[4].view.buf);
    Py_END_ALLOW_THREADS
    if (rc) {
        failed(rc);
        goto done;
    }
    res = Py_NewRef(Py_None);
done:
    release(a, 5);
    return res;
}

PyDoc_STRVAR(gw_doc, "groote_wijs(src, dst, candidate, initial, out) -> work\n\n"
             "Divergence-blind stuttering classes of the Kripke structure (edges src ->\n"
             "dst, candidate: one byte per edge, initial: block per node) into out;\n"
             "returns the count of elementary steps.");

static PyObject *py_groote_wijs(PyObject *self, PyObject *args) {
    PyObject *o[5];
    arg a[5] = {0};
    if (!PyArg_ParseTuple(args, "OOOOO", &o[0], &o[1], &o[2], &o[3], &o[4])) return NULL;
    PyObject *res = NULL;
    if (get(o[0], &a[0], 0, 8, "src") || get(o[1], &a[1], 0, 8, "dst") ||
        get(o[2], &a[2], 0, 1, "candidate") || get(o[3], &a[3], 0, 8, "initial") ||
        get(o[4], &a[4], 1, 8, "out"))
        goto done;
    i64 n = a[3].len, m = a[0].len;
    if (small_enough(n, m) || same_len(m, &a[1], "dst") || same_len(m, &a[2], "candidate") ||
        same_len(n, &a[4], "out") || in_range(&a[0], n, "src") || in_range(&a[1], n, "dst") ||
        in_range(&a[3], n, "initial"))
        goto done;
    int rc;
    i64 work = 0;
    Py_BEGIN_ALLOW_THREADS
    rc = rs_groote_wijs((i32)n, m, a[0].view.buf, a[1].view.buf, a[2].view.buf,
                        a[3].view.buf, a[4].view.buf, &work);
    Py_END_ALLOW_THREADS
    if (rc) {
        failed(rc);
        goto done;
    }
    res = PyLong_FromLongLong(work);
done:
    release(a, 5);
    return res;
}

PyDoc_STRVAR(lines_doc, "aut_lines(src, lab, dst, table, offsets) -> bytes\n\n"
             "The lines (S,L,T)\\n of the transitions; label a is table[offsets[a]:\n"
             "offsets[a + 1]] (already quoted).");

static PyObject *py_aut_lines(PyObject *self, PyObject *args) {
    PyObject *o[5];
    arg a[5] = {0};
    if (!PyArg_ParseTuple(args, "OOOOO", &o[0], &o[1], &o[2], &o[3], &o[4])) return NULL;
    PyObject *res = NULL;
    if (get(o[0], &a[0], 0, 8, "src") || get(o[1], &a[1], 0, 8, "lab") ||
        get(o[2], &a[2], 0, 8, "dst") || get(o[3], &a[3], 0, 1, "table") ||
        get(o[4], &a[4], 0, 8, "offsets"))
        goto done;
    i64 m = a[0].len, k = a[4].len - 1;
    if (k < 0) {
        PyErr_SetString(PyExc_ValueError, "offsets must not be empty");
        goto done;
    }
    const i64 *off = a[4].view.buf;
    for (i64 i = 0; i <= k; i++)
        if (off[i] < 0 || off[i] > a[3].len || (i && off[i] < off[i - 1])) {
            PyErr_SetString(PyExc_ValueError, "offsets must increase, within table");
            goto done;
        }
    const i64 *src = a[0].view.buf, *dst = a[2].view.buf;
    for (i64 i = 0; i < m; i++)
        if (src[i] < 0 || dst[i] < 0) {
            PyErr_SetString(PyExc_ValueError, "state numbers must not be negative");
            goto done;
        }
    if (same_len(m, &a[1], "lab") || same_len(m, &a[2], "dst") || in_range(&a[1], k, "lab"))
        goto done;
    i64 size = rs_aut_size(m, src, a[1].view.buf, dst, off);
    res = PyBytes_FromStringAndSize(NULL, (Py_ssize_t)size);
    if (!res) goto done;
    rs_aut_format(m, src, a[1].view.buf, dst, a[3].view.buf, off,
                  (uint8_t *)PyBytes_AS_STRING(res));
done:
    release(a, 5);
    return res;
}

static PyMethodDef methods[] = {
    {"reachable", py_reachable, METH_VARARGS, reachable_doc},
    {"sccs", py_sccs, METH_VARARGS, sccs_doc},
    {"paige_tarjan", py_paige_tarjan, METH_VARARGS, pt_doc},
    {"groote_wijs", py_groote_wijs, METH_VARARGS, gw_doc},
    {"aut_lines", py_aut_lines, METH_VARARGS, lines_doc},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_native",
    "The native core of robotschemas.equivalence (see csrc/module.c).", -1, methods,
    NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__native(void) { return PyModule_Create(&module); }
