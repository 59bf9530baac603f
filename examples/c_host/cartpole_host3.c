/*
 * cartpole_host.c for FMI 3.0: the same cart-pole, episodes and state round trip, through the
 * fmi3 functions of an FMU built with `limbic fmu build --fmi 3`. With the same arguments it
 * prints the FMI 2.0 host's returns.
 *
 *   cc -std=c99 -Wall -Wextra -Werror -Iinclude examples/c_host/cartpole_host3.c -ldl -lm
 *   ./a.out DIR [EPISODES [STEPS]]      (DIR: an unpacked FMI 3.0 limbic_cartpole.fmu)
 *
 * Compiles as C99 and as C++17.
 */
#define _XOPEN_SOURCE 700 /* realpath */
#define LIMBIC_HOST_FMI3
#include "limbic_fmi3.h"

#include "host_common.h"

static void log_message(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                        fmi3String message) {
    (void)env;
    if (status == fmi3OK) return; /* only warnings and errors */
    fprintf(stderr, "%s: %s\n", category, message);
}

/* The FMI 3.0 functions this host uses, looked up with dlsym. */
typedef struct {
    void *handle;
    fmi3InstantiateCoSimulation_fn instantiate;
    fmi3FreeInstance_fn free_instance;
    fmi3EnterInitializationMode_fn enter_init;
    fmi3ExitInitializationMode_fn exit_init;
    fmi3Terminate_fn terminate;
    fmi3SetFloat64_fn set_float64;
    fmi3GetFloat64_fn get_float64;
    fmi3SetInt32_fn set_int32;
    fmi3GetInt32_fn get_int32;
    fmi3SetBoolean_fn set_boolean;
    fmi3DoStep_fn do_step;
    fmi3GetFMUState_fn get_state;
    fmi3SetFMUState_fn set_state;
    fmi3FreeFMUState_fn free_state;
    fmi3SerializedFMUStateSize_fn state_size;
    fmi3SerializeFMUState_fn serialize;
    fmi3DeserializeFMUState_fn deserialize;
} Api3;

static int load3(Api3 *api, const char *path) {
    api->handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!api->handle) {
        fprintf(stderr, "dlopen %s: %s\n", path, dlerror());
        return 0;
    }
#define LOAD(field, name)                                            \
    do {                                                             \
        void *p = dlsym(api->handle, #name);                         \
        if (!p) {                                                    \
            fprintf(stderr, "%s does not export %s\n", path, #name); \
            return 0;                                                \
        }                                                            \
        memcpy(&api->field, &p, sizeof p);                           \
    } while (0)
    LOAD(instantiate, fmi3InstantiateCoSimulation);
    LOAD(free_instance, fmi3FreeInstance);
    LOAD(enter_init, fmi3EnterInitializationMode);
    LOAD(exit_init, fmi3ExitInitializationMode);
    LOAD(terminate, fmi3Terminate);
    LOAD(set_float64, fmi3SetFloat64);
    LOAD(get_float64, fmi3GetFloat64);
    LOAD(set_int32, fmi3SetInt32);
    LOAD(get_int32, fmi3GetInt32);
    LOAD(set_boolean, fmi3SetBoolean);
    LOAD(do_step, fmi3DoStep);
    LOAD(get_state, fmi3GetFMUState);
    LOAD(set_state, fmi3SetFMUState);
    LOAD(free_state, fmi3FreeFMUState);
    LOAD(state_size, fmi3SerializedFMUStateSize);
    LOAD(serialize, fmi3SerializeFMUState);
    LOAD(deserialize, fmi3DeserializeFMUState);
#undef LOAD
    return 1;
}

#define CHECK(call)                                                   \
    do {                                                              \
        fmi3Status s_ = (call);                                       \
        if (s_ > fmi3Warning) { /* warnings are logged */             \
            fprintf(stderr, "%s failed with status %d\n", #call, s_); \
            goto fail;                                                \
        }                                                             \
    } while (0)

/* One step: the FMU must report nothing pending and the step's end as lastSuccessfulTime. */
static fmi3Status step(const Api3 *api, fmi3Instance c, double t, double h) {
    fmi3Boolean event = true, terminate = true, early = true;
    fmi3Float64 last = -1.0;
    fmi3Status s = api->do_step(c, t, h, true, &event, &terminate, &early, &last);
    if (s == fmi3OK && (event || terminate || early || last != t + h)) {
        fprintf(stderr, "fmi3DoStep: unexpected outputs\n");
        return fmi3Error;
    }
    return s;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: %s UNPACKED_FMU_DIR [EPISODES [STEPS]]\n", argv[0]);
        return 2;
    }
    char *dir = realpath(argv[1], NULL);
    if (!dir) {
        fprintf(stderr, "no such folder: %s\n", argv[1]);
        return 1;
    }
    const int episodes = argc > 2 ? atoi(argv[2]) : 3;
    const int steps = argc > 3 ? atoi(argv[3]) : 200;
    const double h = 0.05;
    double t = 0.0;
    char token[128], id[128], path[4200], resources[4200];
    int rc = 1;
    Api3 api;
    memset(&api, 0, sizeof api);
    fmi3Instance c = NULL, c2 = NULL;
    fmi3FMUState state = NULL, state2 = NULL;
    fmi3Byte *bytes = NULL;

    /* instantiationToken and modelIdentifier; the binary and the resources folder (a native
     * path with a trailing separator). */
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    char *xml = read_file(path);
    if (!xml || !attribute(xml, "instantiationToken", token, sizeof token) ||
        !attribute(xml, "modelIdentifier", id, sizeof id)) {
        fprintf(stderr, "cannot read instantiationToken and modelIdentifier from %s\n", path);
        free(xml);
        free(dir);
        return 1;
    }
    free(xml);
    snprintf(path, sizeof path, "%s/binaries/x86_64-linux/%s.so", dir, id);
    snprintf(resources, sizeof resources, "%s/resources/", dir);
    if (!load3(&api, path)) goto fail;

    c = api.instantiate("controller", token, resources, false, false, false, false, NULL, 0,
                        NULL, log_message, NULL);
    if (!c) {
        fprintf(stderr, "fmi3InstantiateCoSimulation failed\n");
        goto fail;
    }
    {
        const fmi3ValueReference seed_vr = LIMBIC_VR_SEED;
        const fmi3Int32 seed = 1;
        CHECK(api.set_int32(c, &seed_vr, 1, &seed, 1));
    }
    CHECK(api.enter_init(c, false, 0.0, 0.0, false, 0.0));
    CHECK(api.exit_init(c));

    {
        const fmi3ValueReference obs_vr[5] = {
            LIMBIC_VR_OBSERVATION(0), LIMBIC_VR_OBSERVATION(1), LIMBIC_VR_OBSERVATION(2),
            LIMBIC_VR_OBSERVATION(3), LIMBIC_VR_OBSERVATION(4)};
        const fmi3ValueReference act_vr = LIMBIC_VR_ACTION(5, 0), end_vr = LIMBIC_VR_EPISODE_END;
        const fmi3ValueReference ret_vr = LIMBIC_VR_EPISODE_RETURN;
        const fmi3ValueReference h_vr = LIMBIC_VR_HORIZON_USED;
        for (int e = 0; e < episodes; e++) {
            CartPole s = {0.0, 0.0, 3.141592653589793 + 0.01 * e, 0.0};
            fmi3Float64 obs[5], u = 0.0, ret = 0.0;
            fmi3Boolean end = false;
            long horizon_sum = 0;
            for (int k = 0; k <= steps; k++) {
                observe(&s, obs);
                end = k == steps;
                CHECK(api.set_float64(c, obs_vr, 5, obs, 5));
                CHECK(api.set_boolean(c, &end_vr, 1, &end, 1));
                CHECK(step(&api, c, t, h));
                t += h;
                if (end) break;
                fmi3Int32 horizon = 0;
                CHECK(api.get_float64(c, &act_vr, 1, &u, 1));
                CHECK(api.get_int32(c, &h_vr, 1, &horizon, 1));
                horizon_sum += horizon;
                plant_step(&s, u);
            }
            CHECK(api.get_float64(c, &ret_vr, 1, &ret, 1));
            printf("episode %d return %.3f mean horizon %.2f\n", e + 1, ret,
                   (double)horizon_sum / steps);
        }
    }

    /* Save everything learned, restore it into a second instance, compare one decision. */
    {
        size_t size = 0;
        CHECK(api.get_state(c, &state));
        CHECK(api.state_size(c, state, &size));
        bytes = (fmi3Byte *)malloc(size);
        if (!bytes) goto fail;
        CHECK(api.serialize(c, state, bytes, size));
        printf("serialized FMU state: %zu bytes\n", size);
        c2 = api.instantiate("restored", token, resources, false, false, false, false, NULL, 0,
                             NULL, log_message, NULL);
        if (!c2) goto fail;
        CHECK(api.enter_init(c2, false, 0.0, 0.0, false, 0.0));
        CHECK(api.exit_init(c2));
        CHECK(api.deserialize(c2, bytes, size, &state2));
        CHECK(api.set_state(c2, state2));
        const fmi3ValueReference obs_vr[5] = {
            LIMBIC_VR_OBSERVATION(0), LIMBIC_VR_OBSERVATION(1), LIMBIC_VR_OBSERVATION(2),
            LIMBIC_VR_OBSERVATION(3), LIMBIC_VR_OBSERVATION(4)};
        const fmi3ValueReference act_vr = LIMBIC_VR_ACTION(5, 0), end_vr = LIMBIC_VR_EPISODE_END;
        const fmi3Float64 obs[5] = {0.1, 0.0, 0.5, -0.9, 0.43};
        const fmi3Boolean go_on = false;
        fmi3Float64 u1 = 0.0, u2 = 0.0;
        CHECK(api.set_boolean(c, &end_vr, 1, &go_on, 1));
        CHECK(api.set_boolean(c2, &end_vr, 1, &go_on, 1));
        CHECK(api.set_float64(c, obs_vr, 5, obs, 5));
        CHECK(step(&api, c, t, h));
        CHECK(api.get_float64(c, &act_vr, 1, &u1, 1));
        CHECK(api.set_float64(c2, obs_vr, 5, obs, 5));
        CHECK(step(&api, c2, t, h));
        CHECK(api.get_float64(c2, &act_vr, 1, &u2, 1));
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
