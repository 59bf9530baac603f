/*
 * A C host that drives limbic's controller FMU from several threads at once, one instance per
 * thread, with a seeded random mix of calls: steps against the cart-pole, FMU states taken,
 * restored and round-tripped through serialisation, resets, instances freed and instantiated
 * again, and hostile calls (NaN, -Inf, an unknown value reference, null
 * arrays, a step that does not continue the last) that must return fmi2Error, after which the
 * host recovers as the standard's error state asks (restore the last FMU state, or reset).
 *
 * Every worker first runs alone, then all run together; each folds every status and output into
 * a checksum, and the two checksums of each worker must agree: an instance's results do not
 * depend on what other threads do. Meant to run under valgrind's memcheck and helgrind.
 *
 *   cc -std=c99 -Wall -Wextra -Werror -Iinclude examples/c_host/threads_host.c -ldl -lm -lpthread
 *   ./a.out DIR [THREADS [OPERATIONS [background]]]      (DIR: an unpacked limbic_cartpole.fmu)
 *
 * With `background` every instance learns in a worker thread of its own (learning_mode = 1,
 * takeover 3 steps later), so the calls above also meet learnings under way.
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include "host_common.h"

#include <pthread.h>
#include <stdint.h>

static const double H = 0.05;
static int background = 0;

typedef struct {
    const Api *api;
    const char *guid, *uri;
    int index, operations;
    unsigned long messages; /* logged by the FMU through this worker's environment */
    uint64_t checksum;
    int failed;
} Worker;

static void count_messages(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                           fmi2String category, fmi2String message, ...) {
    (void)name;
    (void)status;
    (void)category;
    (void)message;
    ((Worker *)env)->messages++;
}

static uint64_t next(uint64_t *s) { /* xorshift64* */
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return *s * 2685821657736338717ULL;
}

static void fold(Worker *w, const void *bytes, size_t n) { /* FNV-1a */
    const unsigned char *p = (const unsigned char *)bytes;
    for (size_t i = 0; i < n; i++) w->checksum = (w->checksum ^ p[i]) * 1099511628211ULL;
}

static void fold_status(Worker *w, fmi2Status s) { fold(w, &s, sizeof s); }

/* A new, initialised instance (seeded by the worker's index). */
static fmi2Component start(Worker *w, const fmi2CallbackFunctions *cb) {
    const Api *api = w->api;
    fmi2Component c = api->instantiate("worker", fmi2CoSimulation, w->guid, w->uri, cb,
                                       fmi2False, fmi2False);
    if (!c) return NULL;
    const fmi2ValueReference seed_vr = LIMBIC_VR_SEED;
    const fmi2Integer seed = w->index + 1;
    const fmi2ValueReference learning_vr[2] = {LIMBIC_VR_LEARNING_MODE, LIMBIC_VR_TAKEOVER_STEPS};
    const fmi2Integer learning[2] = {1, 3};
    if (background && api->set_integer(c, learning_vr, 2, learning) != fmi2OK) {
        api->free_instance(c);
        return NULL;
    }
    if (api->set_integer(c, &seed_vr, 1, &seed) != fmi2OK ||
        api->setup_experiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK ||
        api->enter_init(c) != fmi2OK || api->exit_init(c) != fmi2OK) {
        api->free_instance(c);
        return NULL;
    }
    return c;
}

static void *work(void *arg) {
    Worker *w = (Worker *)arg;
    const Api *api = w->api;
    const fmi2CallbackFunctions cb = {count_messages, calloc, free, NULL, w};
    const fmi2ValueReference obs_vr[5] = {LIMBIC_VR_OBSERVATION(0), LIMBIC_VR_OBSERVATION(1),
                                          LIMBIC_VR_OBSERVATION(2), LIMBIC_VR_OBSERVATION(3),
                                          LIMBIC_VR_OBSERVATION(4)};
    const fmi2ValueReference act_vr = LIMBIC_VR_ACTION(5, 0), end_vr = LIMBIC_VR_EPISODE_END;
    uint64_t rng = 0x9E3779B97F4A7C15ULL * (uint64_t)(w->index + 1);
    fmi2Component c = start(w, &cb);
    fmi2FMUstate saved = NULL;
    CartPole s = {0.0, 0.0, 3.14159, 0.0}, s_saved = s;
    double t = 0.0;
    int k = 0, k_saved = 0;
    w->checksum = 1469598103934665603ULL;
    if (!c) goto fail;
    for (int op = 0; op < w->operations; op++) {
        const unsigned r = (unsigned)(next(&rng) % 100);
        fmi2Status st = fmi2OK;
        if (r < 60) { /* one control period */
            fmi2Real obs[5], u = 0.0;
            const fmi2Boolean end = (k % 30 == 29) ? fmi2True : fmi2False;
            observe(&s, obs);
            /* A value outside its declared range is a warning (input_policy = warn). */
            if (api->set_real(c, obs_vr, 5, obs) > fmi2Warning ||
                api->set_boolean(c, &end_vr, 1, &end) != fmi2OK ||
                api->do_step(c, t, H, fmi2True) != fmi2OK ||
                api->get_real(c, &act_vr, 1, &u) != fmi2OK)
                goto fail;
            t += H;
            k++;
            fold(w, &u, sizeof u);
            if (end) {
                s.x = s.v = s.omega = 0.0;
                s.theta = 3.14159;
            } else {
                plant_step(&s, u);
            }
        } else if (r < 68) { /* take an FMU state (reusing the last one's memory) */
            st = api->get_state(c, &saved);
            s_saved = s;
            k_saved = k;
        } else if (r < 74 && saved) { /* go back to it */
            st = api->set_state(c, saved);
            s = s_saved;
            k = k_saved;
        } else if (r < 79 && saved) { /* serialise it, deserialise it, restore that */
            size_t size = 0;
            fmi2FMUstate copy = NULL;
            if (api->state_size(c, saved, &size) != fmi2OK) goto fail;
            fmi2Byte *bytes = (fmi2Byte *)malloc(size);
            if (!bytes) goto fail;
            st = api->serialize(c, saved, bytes, size);
            if (st == fmi2OK) st = api->deserialize(c, bytes, size, &copy);
            fold(w, &size, sizeof size);
            free(bytes);
            if (st == fmi2OK) st = api->set_state(c, copy);
            if (copy) api->free_state(c, &copy);
            s = s_saved;
            k = k_saved;
        } else if (r < 82) { /* reset and initialise again */
            if (api->reset(c) != fmi2OK ||
                api->setup_experiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK ||
                api->enter_init(c) != fmi2OK || api->exit_init(c) != fmi2OK)
                goto fail;
            s.x = s.v = s.omega = 0.0;
            s.theta = 3.14159;
            k = 0;
        } else if (r < 85) { /* free the instance, instantiate another */
            if (saved) api->free_state(c, &saved);
            api->free_instance(c);
            c = start(w, &cb);
            if (!c) goto fail;
            s.x = s.v = s.omega = 0.0;
            s.theta = 3.14159;
            k = 0;
        } else { /* a hostile call: must be refused */
            const fmi2ValueReference unknown = 9999;
            fmi2Real obs[5], x = 0.0;
            observe(&s, obs);
            switch (r % 5) {
            case 0: obs[2] = NAN; st = api->set_real(c, obs_vr, 5, obs); break;
            case 1: obs[2] = -INFINITY; st = api->set_real(c, obs_vr, 5, obs); break;
            case 2: st = api->get_real(c, &unknown, 1, &x); break;
            case 3: st = api->set_real(c, obs_vr, 5, NULL); break;
            default: st = api->do_step(c, t, 2.0 * H, fmi2True); break;
            }
            fold_status(w, st);
            if (st != fmi2Error) {
                fprintf(stderr, "worker %d: hostile call %u returned %d\n", w->index, r, st);
                goto fail;
            }
            /* Recover from the error state: the last FMU state, or a reset. */
            if (saved) {
                st = api->set_state(c, saved);
                s = s_saved;
                k = k_saved;
            } else {
                st = api->reset(c);
                if (st == fmi2OK &&
                    (api->setup_experiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK ||
                     api->enter_init(c) != fmi2OK || api->exit_init(c) != fmi2OK))
                    goto fail;
                s.x = s.v = s.omega = 0.0;
                s.theta = 3.14159;
                k = 0;
            }
        }
        fold_status(w, st);
        if (st != fmi2OK) {
            fprintf(stderr, "worker %d: operation %u returned %d\n", w->index, r, st);
            goto fail;
        }
    }
    if (saved) api->free_state(c, &saved);
    api->free_instance(c);
    return NULL;
fail:
    w->failed = 1;
    if (c && saved) api->free_state(c, &saved);
    if (c) api->free_instance(c);
    return NULL;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: %s UNPACKED_FMU_DIR [THREADS [OPERATIONS [background]]]\n",
                argv[0]);
        return 2;
    }
    char *dir = realpath(argv[1], NULL);
    if (!dir) {
        fprintf(stderr, "no such folder: %s\n", argv[1]);
        return 1;
    }
    int threads = argc > 2 ? atoi(argv[2]) : 4;
    const int operations = argc > 3 ? atoi(argv[3]) : 200;
    background = argc > 4 && strcmp(argv[4], "background") == 0;
    if (threads < 1) threads = 1;
    if (threads > 64) threads = 64;
    char guid[128], uri[4200];
    Api api;
    memset(&api, 0, sizeof api);
    if (!open_fmu(dir, &api, guid, sizeof guid, uri, sizeof uri)) {
        free(dir);
        return 1;
    }
    Worker alone[64], together[64];
    pthread_t ids[64];
    int rc = 0;
    for (int i = 0; i < threads; i++) {
        Worker w = {&api, guid, uri, i, operations, 0, 0, 0};
        alone[i] = w;
        together[i] = w;
        work(&alone[i]);
    }
    for (int i = 0; i < threads; i++) pthread_create(&ids[i], NULL, work, &together[i]);
    for (int i = 0; i < threads; i++) pthread_join(ids[i], NULL);
    for (int i = 0; i < threads; i++) {
        const int same = alone[i].checksum == together[i].checksum;
        printf("worker %d: %d operations, %lu messages, checksum %016llx alone, %016llx "
               "together%s\n",
               i, operations, together[i].messages, (unsigned long long)alone[i].checksum,
               (unsigned long long)together[i].checksum, same ? "" : "  MISMATCH");
        if (alone[i].failed || together[i].failed || !same) rc = 1;
    }
    if (rc == 0) printf("all %d workers agree with their single-threaded runs\n", threads);
    dlclose(api.handle);
    free(dir);
    return rc;
}
