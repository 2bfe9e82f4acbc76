/* Variadic FMI 2.0 logger for the importer (crate::master).
 *
 * Rust cannot define a C variadic function, so this shim formats the FMU's message
 * with vsnprintf and hands the finished text to a non-variadic Rust sink. The
 * component environment the FMU passes back is a pointer to a kafo_master_log_sink
 * owned (boxed, at a stable address) by the Rust instance wrapper. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*kafo_master_sink_fn)(void *user, const char *instance, int status,
                                    const char *category, const char *text);

/* Must match `LogSink` in src/master/instance.rs (#[repr(C)]). */
typedef struct {
    kafo_master_sink_fn sink;
    void *user;
} kafo_master_log_sink;

void kafo_master_logger(void *env, const char *instance, int status, const char *category,
                        const char *message, ...) {
    const kafo_master_log_sink *s = (const kafo_master_log_sink *)env;
    char stack_buf[1024];
    va_list ap, ap2;
    int n;

    /* A hostile FMU may pass a wrong environment or no message: never crash on it. */
    if (s == NULL || s->sink == NULL) return;
    if (message == NULL) {
        s->sink(s->user, instance, status, category, "(null message)");
        return;
    }

    va_start(ap, message);
    va_copy(ap2, ap);
    n = vsnprintf(stack_buf, sizeof stack_buf, message, ap);
    va_end(ap);

    if (n < 0) {
        /* Unformattable: pass the raw format string rather than lose the record. */
        s->sink(s->user, instance, status, category, message);
    } else if ((size_t)n < sizeof stack_buf) {
        s->sink(s->user, instance, status, category, stack_buf);
    } else {
        char *heap = (char *)malloc((size_t)n + 1);
        if (heap != NULL) {
            vsnprintf(heap, (size_t)n + 1, message, ap2);
            s->sink(s->user, instance, status, category, heap);
            free(heap);
        } else {
            s->sink(s->user, instance, status, category, stack_buf); /* truncated */
        }
    }
    va_end(ap2);
}
