/* The 6-DOF rates and RK4 substep of models/dynamics/six_dof.py in C, for still air.
 *
 * The same arithmetic in the same order as the interpreted path, so that the results are
 * the same bits (tests/unit/vehicle/test_compiled_kernel.py):
 *   - atmosphere: models/atmosphere.py FastAtmosphere.at
 *   - gravity:    models/gravity.py gravity_m_s2
 *   - aero:       models/aero_tables.py TabulatedAero.sums and .bind (the grid rows and the
 *                 sums above the grid come from Python: callbacks into TabulatedAero)
 *   - frames:     models/frames.py rotation_entries, to_body, to_world
 *   - loads:      models/loads.py VehicleLoads.bind (thrust, ACS, aero, gravity, chutes)
 *   - parachute:  models/parachute.py drag_area_m2 (summed from 0 as Python 3.11's sum())
 *   - rates:      models/rigid_body.py rates_6dof, models/rail.py constrained_rates
 *   - RK4:        models/integrator.py Rk4.step with the summed combination
 * Build (Makefile, target `kernel`): -O2 -ffp-contract=off, never -ffast-math: a fused
 * multiply-add or a reordered sum would change the last bits. libm's exp, pow and sqrt
 * are the ones CPython's float and math module call.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>

#define NY 13
#define MAX_LAYERS 16
#define MAX_CD 64
#define MAX_CHUTES 4

typedef struct {
    PyObject_HEAD
    /* atmosphere */
    double site, r_earth, gas, g_over_r, gamma_r, max_alt, top_sound, top_temperature;
    int n_layers;
    double bases[MAX_LAYERS], lapse[MAX_LAYERS], t_base[MAX_LAYERS], p_base[MAX_LAYERS];
    /* gravity */
    int g_constant;
    double g0, g_radius;
    /* aero */
    int has_aero, table_mode, moments;
    Py_ssize_t n_grid;
    double *grid, *rows;      /* rows: 3 per grid point */
    char *have;               /* row computed? */
    PyObject *fill_row, *exact_sums;
    int n_cd;
    double cd_x[MAX_CD], cd_on[MAX_CD], cd_off[MAX_CD];
    double s_ref, d, pitch, roll;
    /* held inputs */
    double m, in[9], inv[9], f0[3], m0[3], cg;
    int motor_on, on_rail, n_chutes;
    double chute[MAX_CHUTES][4];   /* cd_s, lag, inflation, deploy time */
    double dir[3];
} Kernel;

static int row(Kernel *k, Py_ssize_t i, double **out) {
    if (!k->have[i]) {
        PyObject *r = PyObject_CallFunction(k->fill_row, "n", i);
        if (r == NULL) return -1;
        double a, b, c;
        if (!PyArg_ParseTuple(r, "ddd", &a, &b, &c)) { Py_DECREF(r); return -1; }
        Py_DECREF(r);
        k->rows[3 * i] = a; k->rows[3 * i + 1] = b; k->rows[3 * i + 2] = c;
        k->have[i] = 1;
    }
    *out = &k->rows[3 * i];
    return 0;
}

static int index_error(void) {
    PyErr_SetString(PyExc_IndexError, "list index out of range");
    return -1;
}

/* bisect.bisect_right(xs, x): the first index whose value is > x */
static Py_ssize_t bisect_right(const double *xs, Py_ssize_t n, double x) {
    Py_ssize_t lo = 0, hi = n;
    while (lo < hi) {
        Py_ssize_t mid = (lo + hi) / 2;
        if (x < xs[mid]) hi = mid; else lo = mid + 1;
    }
    return lo;
}

static int sums(Kernel *k, double mach, double *c0, double *c1, double *c2) {
    Py_ssize_t n = k->n_grid;
    if (mach >= k->grid[n - 1]) {
        PyObject *r = PyObject_CallFunction(k->exact_sums, "d", mach);
        if (r == NULL) return -1;
        int ok = PyArg_ParseTuple(r, "ddd", c0, c1, c2);
        Py_DECREF(r);
        return ok ? 0 : -1;
    }
    Py_ssize_t i = bisect_right(k->grid, n, mach) - 1;
    if (i < 0) i = 0;
    if (i + 1 >= n) return index_error();   /* a NaN Mach number, as TabulatedAero.sums */
    double *a, *b;
    if (row(k, i, &a) < 0 || row(k, i + 1, &b) < 0) return -1;
    double f = (mach - k->grid[i]) / (k->grid[i + 1] - k->grid[i]);
    if (k->table_mode) {
        double cn = a[0] + f * (b[0] - a[0]);
        double cp = a[1] + f * (b[1] - a[1]);
        *c0 = cn; *c1 = cn * cp; *c2 = cn * cp * cp;
    } else {
        *c0 = a[0] + f * (b[0] - a[0]);
        *c1 = a[1] + f * (b[1] - a[1]);
        *c2 = a[2] + f * (b[2] - a[2]);
    }
    return 0;
}

static double drag_coefficient(Kernel *k, double mach);

static int aero(Kernel *k, double vx, double vy, double vz, double wx, double wy, double wz,
                double rho, double sound, double out[6]) {
    double speed = sqrt(vx * vx + vy * vy + vz * vz);
    if (speed < 1e-6) { for (int i = 0; i < 6; i++) out[i] = 0.0; return 0; }
    double mach = speed / sound;
    double cd = drag_coefficient(k, mach);
    double c0, c1, c2;
    if (sums(k, mach, &c0, &c1, &c2) < 0) return -1;
    double cg = k->cg;
    double qs_v = 0.5 * rho * speed * k->s_ref;
    double normal = qs_v * c0;
    double fy = -normal * vy, fz = -normal * vz;
    double arm = cg - (c0 != 0.0 ? c1 / c0 : cg);
    double damping = qs_v * (c2 - 2.0 * cg * c1 + cg * cg * c0) - qs_v * k->pitch;
    out[0] = -qs_v * cd * vx; out[1] = fy; out[2] = fz;
    out[3] = qs_v * k->roll * wx;
    out[4] = -arm * fz - damping * wy;
    out[5] = arm * fy - damping * wz;
    return 0;
}

static void air(Kernel *k, double height, double *rho, double *sound, double *pressure) {
    double z = k->site + height;
    if (z > k->max_alt) { *rho = 0.0; *sound = k->top_sound; *pressure = 0.0; return; }
    double h = k->r_earth * z / (k->r_earth + z);
    int i = (int)bisect_right(k->bases, k->n_layers, h) - 1;
    if (i < 0) i = 0;
    double dh = h - k->bases[i], lapse = k->lapse[i], tb = k->t_base[i], t, p;
    if (lapse == 0.0) { t = tb; p = k->p_base[i] * exp(-k->g_over_r * dh / tb); }
    else { t = tb + lapse * dh; p = k->p_base[i] * pow(t / tb, -k->g_over_r / lapse); }
    *rho = p / (k->gas * t);
    *sound = sqrt(k->gamma_r * t);
    *pressure = p;
}

static double gravity(Kernel *k, double z) {
    if (k->g_constant) return k->g0;
    double r = k->g_radius;
    return k->g0 * pow(r / (r + (k->site + z)), 2.0);
}

static double chute_area(Kernel *k, double t) {
    double cds = 0.0;
    for (int i = 0; i < k->n_chutes; i++) {
        const double *c = k->chute[i];
        double since = t - c[3] - c[1], area;
        if (since < 0.0) area = 0.0;
        else if (c[2] <= 0.0 || since >= c[2]) area = c[0];
        else area = c[0] * since / c[2];
        cds = cds + area;
    }
    return cds;
}

/* models/frames.py rotation_entries */
static void rotation(const double *q, double r[9]) {
    double qw = q[0], qx = q[1], qy = q[2], qz = q[3];
    r[0] = 1.0 - 2.0 * (qy * qy + qz * qz); r[1] = 2.0 * (qx * qy - qw * qz);
    r[2] = 2.0 * (qx * qz + qw * qy); r[3] = 2.0 * (qx * qy + qw * qz);
    r[4] = 1.0 - 2.0 * (qx * qx + qz * qz); r[5] = 2.0 * (qy * qz - qw * qx);
    r[6] = 2.0 * (qx * qz - qw * qy); r[7] = 2.0 * (qy * qz + qw * qx);
    r[8] = 1.0 - 2.0 * (qx * qx + qy * qy);
}

/* the cd of TabulatedAero's tables at a Mach number (aero_tables._interp) */
static double drag_coefficient(Kernel *k, double mach) {
    const double *cd_y = k->motor_on ? k->cd_on : k->cd_off;
    int n = k->n_cd;
    if (mach <= k->cd_x[0]) return cd_y[0];
    if (mach >= k->cd_x[n - 1]) return cd_y[n - 1];
    Py_ssize_t i = bisect_right(k->cd_x, n, mach) - 1;
    if (i + 1 >= n) return NAN;   /* a NaN Mach number: the sums raise as the Python does */
    return cd_y[i] + (mach - k->cd_x[i]) / (k->cd_x[i + 1] - k->cd_x[i]) * (cd_y[i + 1] - cd_y[i]);
}

/* models/loads.py VehicleLoads.bind's loads(t, y) */
static int loads(Kernel *k, double t, const double *y, double out[6]) {
    double z = y[2], vx = y[3], vy = y[4], vz = y[5];
    double rho, sound, pressure, r[9];
    air(k, z, &rho, &sound, &pressure);
    double g = gravity(k, z);
    rotation(y + 6, r);
    double fx = k->f0[0], fy = k->f0[1], fz = k->f0[2];
    double mx = k->m0[0], my = k->m0[1], mz = k->m0[2];
    if (k->has_aero) {   /* to_body: R^T v */
        double a[6];
        double bx = r[0] * vx + r[3] * vy + r[6] * vz, by = r[1] * vx + r[4] * vy + r[7] * vz,
               bz = r[2] * vx + r[5] * vy + r[8] * vz;
        if (aero(k, bx, by, bz, y[10], y[11], y[12], rho, sound, a) < 0) return -1;
        fx = fx + a[0]; fy = fy + a[1]; fz = fz + a[2];
        if (k->moments) { mx = mx + a[3]; my = my + a[4]; mz = mz + a[5]; }
    }
    /* to_world: R f */
    double ex = r[0] * fx + r[1] * fy + r[2] * fz, ey = r[3] * fx + r[4] * fy + r[5] * fz,
           ez = r[6] * fx + r[7] * fy + r[8] * fz;
    ez = ez - k->m * g;
    if (k->n_chutes) {
        double cds = chute_area(k, t);
        if (cds > 0.0) {
            double kk = 0.5 * rho * cds * sqrt(vx * vx + vy * vy + vz * vz);
            ex = ex - kk * vx; ey = ey - kk * vy; ez = ez - kk * vz;
        }
    }
    out[0] = ex; out[1] = ey; out[2] = ez; out[3] = mx; out[4] = my; out[5] = mz;
    return 0;
}

static int rates(Kernel *k, double t, const double *y, double *r) {
    double l[6];
    if (loads(k, t, y, l) < 0) return -1;
    if (k->on_rail) {   /* models/rail.py constrained_rates */
        double dx = k->dir[0], dy = k->dir[1], dz = k->dir[2];
        double s = y[0] * dx + y[1] * dy + y[2] * dz;
        double v = y[3] * dx + y[4] * dy + y[5] * dz;
        double a = (l[0] * dx + l[1] * dy + l[2] * dz) / k->m;
        if (s <= 0.0 && v <= 0.0 && a < 0.0) { a = 0.0; v = 0.0; }
        r[0] = v * dx; r[1] = v * dy; r[2] = v * dz;
        r[3] = a * dx; r[4] = a * dy; r[5] = a * dz;
        for (int i = 6; i < NY; i++) r[i] = 0.0;
        return 0;
    }
    /* models/rigid_body.py rates_6dof */
    double m = k->m, wx = y[10], wy = y[11], wz = y[12];
    double qw = y[6], qx = y[7], qy = y[8], qz = y[9];
    r[0] = y[3]; r[1] = y[4]; r[2] = y[5];
    r[3] = l[0] / m; r[4] = l[1] / m; r[5] = l[2] / m;
    r[6] = -0.5 * (qx * wx + qy * wy + qz * wz);
    r[7] = 0.5 * (qw * wx + qy * wz - qz * wy);
    r[8] = 0.5 * (qw * wy - qx * wz + qz * wx);
    r[9] = 0.5 * (qw * wz + qx * wy - qy * wx);
    const double *a = k->in, *b = k->inv;
    double hx = a[0] * wx + a[1] * wy + a[2] * wz, hy = a[3] * wx + a[4] * wy + a[5] * wz,
           hz = a[6] * wx + a[7] * wy + a[8] * wz;
    double rx = l[3] - (wy * hz - wz * hy), ry = l[4] - (wz * hx - wx * hz),
           rz = l[5] - (wx * hy - wy * hx);
    r[10] = b[0] * rx + b[1] * ry + b[2] * rz;
    r[11] = b[3] * rx + b[4] * ry + b[5] * rz;
    r[12] = b[6] * rx + b[7] * ry + b[8] * rz;
    return 0;
}

static int floats(PyObject *seq, double *out, Py_ssize_t n, const char *what) {
    PyObject *fast = PySequence_Fast(seq, what);
    if (fast == NULL) return -1;
    if (PySequence_Fast_GET_SIZE(fast) != n) {
        PyErr_Format(PyExc_ValueError, "%s: expected %zd floats", what, n);
        Py_DECREF(fast);
        return -1;
    }
    PyObject **items = PySequence_Fast_ITEMS(fast);
    for (Py_ssize_t i = 0; i < n; i++) {
        out[i] = PyFloat_AsDouble(items[i]);
        if (out[i] == -1.0 && PyErr_Occurred()) { Py_DECREF(fast); return -1; }
    }
    Py_DECREF(fast);
    return 0;
}

static PyObject *to_tuple(const double *r) {
    PyObject *t = PyTuple_New(NY);
    if (t == NULL) return NULL;
    for (int i = 0; i < NY; i++) {
        PyObject *f = PyFloat_FromDouble(r[i]);
        if (f == NULL) { Py_DECREF(t); return NULL; }
        PyTuple_SET_ITEM(t, i, f);
    }
    return t;
}

/* rates(t, y) -> the 13 rates */
static PyObject *k_rates(Kernel *k, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 2) { PyErr_SetString(PyExc_TypeError, "rates(t, y)"); return NULL; }
    double t = PyFloat_AsDouble(args[0]), y[NY], r[NY];
    if (t == -1.0 && PyErr_Occurred()) return NULL;
    if (floats(args[1], y, NY, "y") < 0 || rates(k, t, y, r) < 0) return NULL;
    return to_tuple(r);
}

/* rk4(t, y, dt, k1 or None) -> y(t + dt) as a list (models/integrator.py Rk4.step) */
static PyObject *k_rk4(Kernel *k, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 4) { PyErr_SetString(PyExc_TypeError, "rk4(t, y, dt, k1)"); return NULL; }
    double t = PyFloat_AsDouble(args[0]), dt = PyFloat_AsDouble(args[2]);
    if (PyErr_Occurred()) return NULL;
    double y[NY], k1[NY], k2[NY], k3[NY], k4[NY], s[NY];
    if (floats(args[1], y, NY, "y") < 0) return NULL;
    double half = 0.5 * dt;
    if (args[3] == Py_None) { if (rates(k, t, y, k1) < 0) return NULL; }
    else if (floats(args[3], k1, NY, "k1") < 0) return NULL;
    for (int i = 0; i < NY; i++) s[i] = y[i] + half * k1[i];
    if (rates(k, t + half, s, k2) < 0) return NULL;
    for (int i = 0; i < NY; i++) s[i] = y[i] + half * k2[i];
    if (rates(k, t + half, s, k3) < 0) return NULL;
    for (int i = 0; i < NY; i++) s[i] = y[i] + dt * k3[i];
    if (rates(k, t + dt, s, k4) < 0) return NULL;
    double h6 = dt / 6.0;
    PyObject *out = PyList_New(NY);
    if (out == NULL) return NULL;
    for (int i = 0; i < NY; i++) {
        PyObject *f = PyFloat_FromDouble(y[i] + h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]));
        if (f == NULL) { Py_DECREF(out); return NULL; }
        PyList_SET_ITEM(out, i, f);
    }
    return out;
}

/* environment(t, y) -> (pressure, density, temperature, sound, gravity, R (9 entries),
 * air velocity FLU (3), speed, mach, cd, cp, static margin, chute area); the aero entries
 * are None without aero (models/loads.py VehicleLoads.environment in still air, and
 * aero_tables.TabulatedAero.coefficients but for the angle of attack) */
static PyObject *k_environment(Kernel *k, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 2) { PyErr_SetString(PyExc_TypeError, "environment(t, y)"); return NULL; }
    double t = PyFloat_AsDouble(args[0]), y[NY], v[23];
    if (t == -1.0 && PyErr_Occurred()) return NULL;
    if (floats(args[1], y, NY, "y") < 0) return NULL;
    double rho, sound, pressure, r[9];
    air(k, y[2], &rho, &sound, &pressure);
    v[0] = pressure; v[1] = rho;
    v[2] = rho == 0.0 ? k->top_temperature : sound * sound / k->gamma_r;
    v[3] = sound; v[4] = gravity(k, y[2]);
    rotation(y + 6, r);
    for (int i = 0; i < 9; i++) v[5 + i] = r[i];
    double vx = y[3], vy = y[4], vz = y[5];
    double bx = r[0] * vx + r[3] * vy + r[6] * vz, by = r[1] * vx + r[4] * vy + r[7] * vz,
           bz = r[2] * vx + r[5] * vy + r[8] * vz;
    v[14] = bx; v[15] = by; v[16] = bz;
    int n = 17;
    if (k->has_aero) {
        double speed = sqrt(bx * bx + by * by + bz * bz), mach = speed / sound, c0, c1, c2;
        double cd = drag_coefficient(k, mach);
        if (sums(k, mach, &c0, &c1, &c2) < 0) return NULL;
        double cp = c0 != 0.0 ? c1 / c0 : k->cg;
        v[17] = speed; v[18] = mach; v[19] = cd; v[20] = cp; v[21] = (cp - k->cg) / k->d;
        n = 22;
    }
    double area = k->n_chutes ? chute_area(k, t) : 0.0;
    PyObject *out = PyTuple_New(23);
    if (out == NULL) return NULL;
    for (int i = 0; i < 23; i++) {
        PyObject *f;
        if (i == 22) f = PyFloat_FromDouble(area);
        else if (i >= n) { f = Py_None; Py_INCREF(f); }
        else f = PyFloat_FromDouble(v[i]);
        if (f == NULL) { Py_DECREF(out); return NULL; }
        PyTuple_SET_ITEM(out, i, f);
    }
    return out;
}

/* hold(mass, inertia9, inverse9, force3, moment3, cg, motor_on, chutes, on_rail, dir3) */
static PyObject *k_hold(Kernel *k, PyObject *args) {
    PyObject *in, *inv, *f0, *m0, *chutes, *dir;
    int motor_on, on_rail;
    if (!PyArg_ParseTuple(args, "dOOOOdpOpO", &k->m, &in, &inv, &f0, &m0, &k->cg, &motor_on,
                          &chutes, &on_rail, &dir))
        return NULL;
    if (floats(in, k->in, 9, "inertia") < 0 || floats(inv, k->inv, 9, "inverse") < 0
        || floats(f0, k->f0, 3, "force") < 0 || floats(m0, k->m0, 3, "moment") < 0
        || floats(dir, k->dir, 3, "rail direction") < 0)
        return NULL;
    k->motor_on = motor_on;
    k->on_rail = on_rail;
    Py_ssize_t n = PySequence_Length(chutes);
    if (n < 0) return NULL;
    if (n > MAX_CHUTES) { PyErr_SetString(PyExc_ValueError, "too many chutes"); return NULL; }
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *c = PySequence_GetItem(chutes, i);
        if (c == NULL) return NULL;
        int bad = floats(c, k->chute[i], 4, "chute");
        Py_DECREF(c);
        if (bad < 0) return NULL;
    }
    k->n_chutes = (int)n;
    Py_RETURN_NONE;
}

static void k_dealloc(Kernel *k) {
    PyMem_Free(k->grid); PyMem_Free(k->rows); PyMem_Free(k->have);
    Py_XDECREF(k->fill_row); Py_XDECREF(k->exact_sums);
    Py_TYPE(k)->tp_free((PyObject *)k);
}

static int list_into(PyObject *seq, double *out, int max, int *n, const char *what) {
    Py_ssize_t len = PySequence_Length(seq);
    if (len < 1 || len > max) {
        if (!PyErr_Occurred()) PyErr_Format(PyExc_ValueError, "%s: 1 to %d entries", what, max);
        return -1;
    }
    *n = (int)len;
    return floats(seq, out, len, what);
}

/* Kernel(atmosphere, gravity, aero or None, moments)
 *   atmosphere = (site, r_earth, gas, g_over_r, gamma_r, max_alt, top_sound,
 *                 top_temperature, bases, lapse, t_base, p_base)
 *   gravity = (constant, g0, radius)
 *   aero = (grid, table_mode, cd_mach, cd_on, cd_off, s_ref, d, pitch, roll, fill_row,
 *           exact) */
static int k_init(Kernel *k, PyObject *args, PyObject *kw) {
    (void)kw;
    PyObject *atm, *grav, *aero_p, *bases, *lapse, *tb, *pb;
    int moments, n2, n3, n4;
    if (!PyArg_ParseTuple(args, "OOOp", &atm, &grav, &aero_p, &moments)) return -1;
    if (!PyArg_ParseTuple(atm, "ddddddddOOOO", &k->site, &k->r_earth, &k->gas, &k->g_over_r,
                          &k->gamma_r, &k->max_alt, &k->top_sound, &k->top_temperature,
                          &bases, &lapse, &tb, &pb))
        return -1;
    if (list_into(bases, k->bases, MAX_LAYERS, &k->n_layers, "bases") < 0
        || list_into(lapse, k->lapse, MAX_LAYERS, &n2, "lapse") < 0
        || list_into(tb, k->t_base, MAX_LAYERS, &n3, "t_base") < 0
        || list_into(pb, k->p_base, MAX_LAYERS, &n4, "p_base") < 0)
        return -1;
    if (n2 != k->n_layers || n3 != k->n_layers || n4 != k->n_layers) {
        PyErr_SetString(PyExc_ValueError, "atmosphere layers differ in length");
        return -1;
    }
    if (!PyArg_ParseTuple(grav, "pdd", &k->g_constant, &k->g0, &k->g_radius)) return -1;
    k->moments = moments;
    k->has_aero = aero_p != Py_None;
    if (!k->has_aero) return 0;
    PyObject *grid, *cdm, *cdon, *cdoff, *fill, *exact;
    int nm, non, noff;
    if (!PyArg_ParseTuple(aero_p, "OpOOOddddOO", &grid, &k->table_mode, &cdm, &cdon, &cdoff,
                          &k->s_ref, &k->d, &k->pitch, &k->roll, &fill, &exact))
        return -1;
    if (list_into(cdm, k->cd_x, MAX_CD, &nm, "cd_mach") < 0
        || list_into(cdon, k->cd_on, MAX_CD, &non, "cd_on") < 0
        || list_into(cdoff, k->cd_off, MAX_CD, &noff, "cd_off") < 0)
        return -1;
    if (non != nm || noff != nm) {
        PyErr_SetString(PyExc_ValueError, "drag tables differ in length");
        return -1;
    }
    k->n_cd = nm;
    Py_ssize_t n = PySequence_Length(grid);
    if (n < 2) { if (!PyErr_Occurred()) PyErr_SetString(PyExc_ValueError, "grid"); return -1; }
    k->grid = PyMem_Malloc(n * sizeof(double));
    k->rows = PyMem_Malloc(3 * n * sizeof(double));
    k->have = PyMem_Calloc(n, 1);
    if (!k->grid || !k->rows || !k->have) { PyErr_NoMemory(); return -1; }
    k->n_grid = n;
    if (floats(grid, k->grid, n, "grid") < 0) return -1;
    Py_INCREF(fill); k->fill_row = fill;
    Py_INCREF(exact); k->exact_sums = exact;
    return 0;
}

static PyMethodDef k_methods[] = {
    {"rates", (PyCFunction)(void (*)(void))k_rates, METH_FASTCALL,
     "rates(t, y): the 13 rates of a pose y with the held inputs"},
    {"rk4", (PyCFunction)(void (*)(void))k_rk4, METH_FASTCALL,
     "rk4(t, y, dt, k1): one RK4 substep (unprojected), k1 the first stage or None"},
    {"environment", (PyCFunction)(void (*)(void))k_environment, METH_FASTCALL,
     "environment(t, y): air, gravity, rotation, air velocity and aero coefficients"},
    {"hold", (PyCFunction)k_hold, METH_VARARGS, "hold(...): one bus step's held inputs"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject KernelType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "hybrid_sitl.models.dynamics._kernel6.Kernel",
    .tp_basicsize = sizeof(Kernel),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "The 6-DOF loads, rates and RK4 substep in still air (see the file's header).",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)k_init,
    .tp_dealloc = (destructor)k_dealloc,
    .tp_methods = k_methods,
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_kernel6", "The compiled 6-DOF kernel (models/dynamics).", -1, NULL,
};

PyMODINIT_FUNC PyInit__kernel6(void) {
    if (PyType_Ready(&KernelType) < 0) return NULL;
    PyObject *m = PyModule_Create(&module);
    if (m == NULL) return NULL;
    Py_INCREF(&KernelType);
    if (PyModule_AddObject(m, "Kernel", (PyObject *)&KernelType) < 0) {
        Py_DECREF(&KernelType);
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
