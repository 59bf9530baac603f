/*
 * Shared by the C hosts of limbic's controller FMU (C99 and C++17): the cart-pole they connect
 * it to (the closed-form equations of models/cartpole.json, RK4), reading attributes from
 * modelDescription.xml, and (unless LIMBIC_HOST_FMI3 is defined, as the FMI 3.0 host does)
 * loading the FMI 2.0 functions with dlopen/dlsym.
 */
#ifndef LIMBIC_HOST_COMMON_H
#define LIMBIC_HOST_COMMON_H

#include "limbic_fmi2.h"

#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The cart-pole of models/cartpole.json: 0.5 kg cart, 0.5 kg pole of 0.6 m, 10 N per unit. */
typedef struct {
    double x, v, theta, omega;
} CartPole;

static void derivative(const CartPole *s, double force, CartPole *d) {
    const double mc = 0.5, mp = 0.5, len = 0.6, g = 9.81;
    const double h = len / 2.0, j = mp * len * len / 12.0 + mp * h * h;
    const double sn = sin(s->theta), cs = cos(s->theta);
    const double a11 = mc + mp, a12 = -mp * h * cs, a22 = j;
    const double b1 = force - mp * h * sn * s->omega * s->omega, b2 = mp * g * h * sn;
    const double det = a11 * a22 - a12 * a12;
    d->x = s->v;
    d->v = (a22 * b1 - a12 * b2) / det;
    d->theta = s->omega;
    d->omega = (a11 * b2 - a12 * b1) / det;
}

static CartPole add(const CartPole *a, const CartPole *k, double c) {
    CartPole r;
    r.x = a->x + c * k->x;
    r.v = a->v + c * k->v;
    r.theta = a->theta + c * k->theta;
    r.omega = a->omega + c * k->omega;
    return r;
}

/* One 0.05 s control period in 20 RK4 steps; the rail is [-1, 1] m (a stop). */
static void plant_step(CartPole *s, double u) {
    const double force = 10.0 * (u < -1.0 ? -1.0 : (u > 1.0 ? 1.0 : u));
    const double dt = 0.0025;
    for (int i = 0; i < 20; i++) {
        CartPole k1, k2, k3, k4, t;
        derivative(s, force, &k1);
        t = add(s, &k1, dt / 2.0);
        derivative(&t, force, &k2);
        t = add(s, &k2, dt / 2.0);
        derivative(&t, force, &k3);
        t = add(s, &k3, dt);
        derivative(&t, force, &k4);
        s->x += dt / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x);
        s->v += dt / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
        s->theta += dt / 6.0 * (k1.theta + 2.0 * k2.theta + 2.0 * k3.theta + k4.theta);
        s->omega += dt / 6.0 * (k1.omega + 2.0 * k2.omega + 2.0 * k3.omega + k4.omega);
        if (fabs(s->x) > 1.0) {
            s->x = s->x > 0 ? 1.0 : -1.0;
            s->v = 0.0;
        }
    }
}

static void observe(const CartPole *s, fmi2Real obs[5]) {
    obs[0] = s->x;
    obs[1] = s->v;
    obs[2] = s->omega;
    obs[3] = cos(s->theta);
    obs[4] = sin(s->theta);
}

/* Copy the value of attribute `name` from the first tag containing it in `xml`. */
static int attribute(const char *xml, const char *name, char *out, size_t size) {
    char key[64];
    snprintf(key, sizeof key, " %s=\"", name);
    const char *p = strstr(xml, key);
    if (!p) return 0;
    p += strlen(key);
    const char *q = strchr(p, '"');
    if (!q || (size_t)(q - p) >= size) return 0;
    memcpy(out, p, (size_t)(q - p));
    out[q - p] = '\0';
    return 1;
}

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = (char *)malloc((size_t)n + 1);
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        buf = NULL;
    }
    if (buf) buf[n] = '\0';
    fclose(f);
    return buf;
}

#ifndef LIMBIC_HOST_FMI3
/* The FMI functions the hosts use, looked up with dlsym. */
typedef struct {
    void *handle;
    fmi2Instantiate_fn instantiate;
    fmi2FreeInstance_fn free_instance;
    fmi2SetupExperiment_fn setup_experiment;
    fmi2EnterInitializationMode_fn enter_init;
    fmi2ExitInitializationMode_fn exit_init;
    fmi2Terminate_fn terminate;
    fmi2Reset_fn reset;
    fmi2SetReal_fn set_real;
    fmi2GetReal_fn get_real;
    fmi2SetInteger_fn set_integer;
    fmi2GetInteger_fn get_integer;
    fmi2SetBoolean_fn set_boolean;
    fmi2DoStep_fn do_step;
    fmi2GetFMUstate_fn get_state;
    fmi2SetFMUstate_fn set_state;
    fmi2FreeFMUstate_fn free_state;
    fmi2SerializedFMUstateSize_fn state_size;
    fmi2SerializeFMUstate_fn serialize;
    fmi2DeSerializeFMUstate_fn deserialize;
} Api;

static int load(Api *api, const char *path) {
    api->handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!api->handle) {
        fprintf(stderr, "dlopen %s: %s\n", path, dlerror());
        return 0;
    }
#define LOAD(field, name)                                         \
    do {                                                          \
        void *p = dlsym(api->handle, #name);                      \
        if (!p) {                                                 \
            fprintf(stderr, "%s does not export %s\n", path, #name); \
            return 0;                                             \
        }                                                         \
        memcpy(&api->field, &p, sizeof p);                        \
    } while (0)
    LOAD(instantiate, fmi2Instantiate);
    LOAD(free_instance, fmi2FreeInstance);
    LOAD(setup_experiment, fmi2SetupExperiment);
    LOAD(enter_init, fmi2EnterInitializationMode);
    LOAD(exit_init, fmi2ExitInitializationMode);
    LOAD(terminate, fmi2Terminate);
    LOAD(reset, fmi2Reset);
    LOAD(set_real, fmi2SetReal);
    LOAD(get_real, fmi2GetReal);
    LOAD(set_integer, fmi2SetInteger);
    LOAD(get_integer, fmi2GetInteger);
    LOAD(set_boolean, fmi2SetBoolean);
    LOAD(do_step, fmi2DoStep);
    LOAD(get_state, fmi2GetFMUstate);
    LOAD(set_state, fmi2SetFMUstate);
    LOAD(free_state, fmi2FreeFMUstate);
    LOAD(state_size, fmi2SerializedFMUstateSize);
    LOAD(serialize, fmi2SerializeFMUstate);
    LOAD(deserialize, fmi2DeSerializeFMUstate);
#undef LOAD
    return 1;
}

/* The library, guid and resource URI of the unpacked FMU in `dir`; 0 (with a message) if any is
 * missing. */
static int open_fmu(const char *dir, Api *api, char *guid, size_t guid_size, char *uri,
                    size_t uri_size) {
    char path[4096], id[128];
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    char *xml = read_file(path);
    if (!xml || !attribute(xml, "guid", guid, guid_size) ||
        !attribute(xml, "modelIdentifier", id, sizeof id)) {
        fprintf(stderr, "cannot read guid and modelIdentifier from %s\n", path);
        free(xml);
        return 0;
    }
    free(xml);
    snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", dir, id);
    snprintf(uri, uri_size, "file://%s/resources", dir);
    return load(api, path);
}
#endif /* LIMBIC_HOST_FMI3 */

#endif
