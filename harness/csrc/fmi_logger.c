/* The FMI 2.0 logger callback of limbic's Rust master. The callback is printf-style and
 * variadic, which stable Rust cannot define, so this shim formats the message with vsnprintf
 * (exactly as a C master would) and hands the finished text to Rust. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

/* The componentEnvironment is the master's LogSink, whose first field is the function that
 * takes the finished text (harness/src/master/slave.rs). */
typedef void (*limbic_master_sink_fn)(void *env, const char *instance, int status,
                                      const char *category, const char *message);

static void limbic_master_log_sink(void *env, const char *instance, int status,
                                   const char *category, const char *message) {
    if (env) {
        (*(limbic_master_sink_fn *)env)(env, instance, status, category, message);
    }
}

void limbic_master_logger(void *env, const char *instance, int status, const char *category,
                          const char *message, ...) {
    char small[1024];
    va_list args;
    va_start(args, message);
    int n = vsnprintf(small, sizeof small, message ? message : "", args);
    va_end(args);
    if (n < 0) {
        limbic_master_log_sink(env, instance, status, category, "(unformattable message)");
        return;
    }
    if ((size_t)n < sizeof small) {
        limbic_master_log_sink(env, instance, status, category, small);
        return;
    }
    char *big = malloc((size_t)n + 1);
    if (!big) {
        limbic_master_log_sink(env, instance, status, category, small);
        return;
    }
    va_start(args, message);
    vsnprintf(big, (size_t)n + 1, message, args);
    va_end(args);
    limbic_master_log_sink(env, instance, status, category, big);
    free(big);
}
