/* The FMI 2.0 logger callback is variadic (printf-style), which stable Rust cannot define.
 * This shim formats the message with vsnprintf and hands the finished line to a Rust sink.
 * componentEnvironment points to a `LogEnv` (src/import/log.rs): its first field is the sink,
 * the second is opaque Rust context. The Rust sink never unwinds. */
#include <stdarg.h>
#include <stdio.h>

typedef void (*tsd_log_sink)(void *context, const char *instance, int status,
                             const char *category, const char *message);

typedef struct {
    tsd_log_sink sink;
    void *context;
} tsd_log_env;

void fmi2_import_logger(void *env, const char *instance, int status,
                             const char *category, const char *format, ...) {
    char message[2048];
    va_list args;
    const tsd_log_env *log_env = (const tsd_log_env *)env;
    if (log_env == NULL || log_env->sink == NULL) {
        return;
    }
    if (format == NULL) {
        log_env->sink(log_env->context, instance, status, category, "(null format)");
        return;
    }
    va_start(args, format);
    vsnprintf(message, sizeof message, format, args);
    va_end(args);
    log_env->sink(log_env->context, instance, status, category, message);
}
