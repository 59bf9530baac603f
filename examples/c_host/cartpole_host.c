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
#include "host_common.h"

#include <stdarg.h>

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

#define CHECK(call)                                                  \
    do {                                                             \
        fmi2Status s_ = (call);                                      \
        if (s_ > fmi2Warning) { /* warnings are logged */             \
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
    char guid[128], uri[4200];
    int rc = 1;
    Api api;
    memset(&api, 0, sizeof api);
    fmi2Component c = NULL, c2 = NULL;
    fmi2FMUstate state = NULL, state2 = NULL;
    fmi2Byte *bytes = NULL;

    if (!open_fmu(dir, &api, guid, sizeof guid, uri, sizeof uri)) {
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
