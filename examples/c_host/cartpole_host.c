/*
 * A C host for limbic's controller FMU: it loads the FMU's shared library with dlopen, connects
 * it to a cart-pole written here in C (the closed-form equations, RK4), lets it learn for a few
 * episodes and prints the returns; at the end it saves the controller's state through
 * fmi2SerializeFMUstate and restores it into a second instance.
 *
 *   cc -std=c99 -Wall -Wextra -Werror -Iinclude examples/c_host/cartpole_host.c -ldl -lm
 *   ./a.out DIR [EPISODES [STEPS]]      (DIR: an unpacked limbic_cartpole.fmu)
 *
 * Compiles as C99 and as C++17.
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include "limbic_fmi2.h"

#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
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

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    if (status == fmi2OK) return; /* only warnings and errors */
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s] %s: ", name, category);
    vfprintf(stderr, message, args);
    fputc('\n', stderr);
    va_end(args);
}

/* The functions this host uses, looked up with dlsym. */
typedef struct {
    void *handle;
    fmi2Instantiate_fn instantiate;
    fmi2FreeInstance_fn free_instance;
    fmi2SetupExperiment_fn setup_experiment;
    fmi2EnterInitializationMode_fn enter_init;
    fmi2ExitInitializationMode_fn exit_init;
    fmi2Terminate_fn terminate;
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

#define CHECK(call)                                                  \
    do {                                                             \
        fmi2Status s_ = (call);                                      \
        if (s_ != fmi2OK) {                                          \
            fprintf(stderr, "%s failed with status %d\n", #call, s_); \
            goto fail;                                               \
        }                                                            \
    } while (0)

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: %s UNPACKED_FMU_DIR [EPISODES [STEPS]]\n", argv[0]);
        return 2;
    }
    /* fmuResourceLocation must be an absolute file:// URI. */
    char *dir = realpath(argv[1], NULL);
    if (!dir) {
        fprintf(stderr, "no such folder: %s\n", argv[1]);
        return 1;
    }
    const int episodes = argc > 2 ? atoi(argv[2]) : 3;
    const int steps = argc > 3 ? atoi(argv[3]) : 200;
    /* Communication points: every step continues the last one (the FMU checks it). */
    const double h = 0.05;
    double t = 0.0;
    char path[4096], guid[128], id[128], uri[4200];
    int rc = 1;
    Api api;
    memset(&api, 0, sizeof api);
    fmi2Component c = NULL, c2 = NULL;
    fmi2FMUstate state = NULL, state2 = NULL;
    fmi2Byte *bytes = NULL;

    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    char *xml = read_file(path);
    if (!xml || !attribute(xml, "guid", guid, sizeof guid) ||
        !attribute(xml, "modelIdentifier", id, sizeof id)) {
        fprintf(stderr, "cannot read guid and modelIdentifier from %s\n", path);
        free(xml);
        free(dir);
        return 1;
    }
    free(xml);
    snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", dir, id);
    snprintf(uri, sizeof uri, "file://%s/resources", dir);
    if (!load(&api, path)) {
        free(dir);
        return 1;
    }

    const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    c = api.instantiate("controller", fmi2CoSimulation, guid, uri, &callbacks, fmi2False,
                        fmi2False);
    if (!c) {
        fprintf(stderr, "fmi2Instantiate failed\n");
        goto fail;
    }
    {
        const fmi2ValueReference seed_vr = LIMBIC_VR_SEED;
        const fmi2Integer seed = 1;
        CHECK(api.set_integer(c, &seed_vr, 1, &seed));
    }
    CHECK(api.setup_experiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0));
    CHECK(api.enter_init(c));
    CHECK(api.exit_init(c));

    {
        const fmi2ValueReference obs_vr[5] = {
            LIMBIC_VR_OBSERVATION(0), LIMBIC_VR_OBSERVATION(1), LIMBIC_VR_OBSERVATION(2),
            LIMBIC_VR_OBSERVATION(3), LIMBIC_VR_OBSERVATION(4)};
        const fmi2ValueReference act_vr = LIMBIC_VR_ACTION(5, 0), end_vr = LIMBIC_VR_EPISODE_END;
        const fmi2ValueReference ret_vr = LIMBIC_VR_EPISODE_RETURN;
        const fmi2ValueReference h_vr = LIMBIC_VR_HORIZON_USED;
        for (int e = 0; e < episodes; e++) {
            CartPole s = {0.0, 0.0, 3.141592653589793 + 0.01 * e, 0.0};
            fmi2Real obs[5], u = 0.0, ret = 0.0;
            fmi2Boolean end = fmi2False;
            long horizon_sum = 0;
            for (int k = 0; k <= steps; k++) {
                observe(&s, obs);
                end = k == steps ? fmi2True : fmi2False;
                CHECK(api.set_real(c, obs_vr, 5, obs));
                CHECK(api.set_boolean(c, &end_vr, 1, &end));
                CHECK(api.do_step(c, t, h, fmi2True));
                t += h;
                if (end) break;
                fmi2Integer horizon = 0;
                CHECK(api.get_real(c, &act_vr, 1, &u));
                CHECK(api.get_integer(c, &h_vr, 1, &horizon));
                horizon_sum += horizon;
                plant_step(&s, u);
            }
            CHECK(api.get_real(c, &ret_vr, 1, &ret));
            printf("episode %d return %.3f mean horizon %.2f\n", e + 1, ret,
                   (double)horizon_sum / steps);
        }
    }

    /* Save everything learned, restore it into a second instance, compare one decision. */
    {
        size_t size = 0;
        CHECK(api.get_state(c, &state));
        CHECK(api.state_size(c, state, &size));
        bytes = (fmi2Byte *)malloc(size);
        if (!bytes) goto fail;
        CHECK(api.serialize(c, state, bytes, size));
        printf("serialized FMU state: %zu bytes\n", size);
        c2 = api.instantiate("restored", fmi2CoSimulation, guid, uri, &callbacks, fmi2False,
                             fmi2False);
        if (!c2) goto fail;
        CHECK(api.setup_experiment(c2, fmi2False, 0.0, 0.0, fmi2False, 0.0));
        CHECK(api.enter_init(c2));
        CHECK(api.exit_init(c2));
        CHECK(api.deserialize(c2, bytes, size, &state2));
        CHECK(api.set_state(c2, state2));
        const fmi2ValueReference obs_vr[5] = {
            LIMBIC_VR_OBSERVATION(0), LIMBIC_VR_OBSERVATION(1), LIMBIC_VR_OBSERVATION(2),
            LIMBIC_VR_OBSERVATION(3), LIMBIC_VR_OBSERVATION(4)};
        const fmi2ValueReference act_vr = LIMBIC_VR_ACTION(5, 0), end_vr = LIMBIC_VR_EPISODE_END;
        const fmi2Real obs[5] = {0.1, 0.0, 0.5, -0.9, 0.43};
        const fmi2Boolean go_on = fmi2False;
        fmi2Real u1 = 0.0, u2 = 0.0;
        CHECK(api.set_boolean(c, &end_vr, 1, &go_on));
        CHECK(api.set_boolean(c2, &end_vr, 1, &go_on));
        CHECK(api.set_real(c, obs_vr, 5, obs));
        CHECK(api.do_step(c, t, h, fmi2True));
        CHECK(api.get_real(c, &act_vr, 1, &u1));
        CHECK(api.set_real(c2, obs_vr, 5, obs));
        /* The restored instance may continue at any time: a state carries no clock. */
        CHECK(api.do_step(c2, t, h, fmi2True));
        CHECK(api.get_real(c2, &act_vr, 1, &u2));
        if (memcmp(&u1, &u2, sizeof u1) != 0) {
            fprintf(stderr, "restored instance decided %.17g, original %.17g\n", u2, u1);
            goto fail;
        }
        printf("restored instance decides identically: %.6f\n", u1);
        CHECK(api.terminate(c));
        CHECK(api.terminate(c2));
    }
    rc = 0;
fail:
    free(bytes);
    if (c && state) api.free_state(c, &state);
    if (c2 && state2) api.free_state(c2, &state2);
    if (c2) api.free_instance(c2);
    if (c) api.free_instance(c);
    if (api.handle) dlclose(api.handle);
    free(dir);
    return rc;
}
