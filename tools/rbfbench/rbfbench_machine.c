/* What rbfbench asks of the machine: the clock, the process's CPU time, the CPU
 * model and count, the load average, the peak RSS; and the progress line it
 * keeps on stderr while it runs. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "rbfbench.h"

double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double cpu_ms(void)
{
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru) != 0)
        return 0.0;
    return (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 +
           (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-3;
}

void cpu_model(char *out, size_t cap)
{
    char line[512];
    FILE *f = fopen("/proc/cpuinfo", "r");
    snprintf(out, cap, "unknown");
    if (!f)
        return;
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "model name", 10) == 0) {
            char *c = strchr(line, ':'), *e;
            if (c) {
                c += 1 + strspn(c + 1, " \t");
                e = c + strlen(c);
                while (e > c && (e[-1] == '\n' || e[-1] == ' '))
                    *--e = '\0';
                snprintf(out, cap, "%s", c);
            }
            break;
        }
    }
    fclose(f);
}

int online_cpus(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : (int)n;
}

/* The 1-minute load average when asked: how busy the shared machine was. */
double load_average(void)
{
    double l = NAN;
    FILE *f = fopen("/proc/loadavg", "r");
    if (f) {
        if (fscanf(f, "%lf", &l) != 1)
            l = NAN;
        fclose(f);
    }
    return l;
}

long peak_rss_kb(void)
{
    struct rusage ru;
    return getrusage(RUSAGE_SELF, &ru) == 0 ? ru.ru_maxrss : 0;
}

/* ---------------------------------------------------------------- progress */
static int g_progress;

void progress_enable(int on) { g_progress = on; }

void progress(const char *fmt, ...)
{
    char line[160];
    va_list ap;
    if (!g_progress)
        return;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\r%-78.78s", line);
    fflush(stderr);
}

void progress_done(void)
{
    if (g_progress) {
        fprintf(stderr, "\r%78s\r", "");
        fflush(stderr);
    }
}

int lib_error(const char *what)
{
    progress_done();
    fprintf(stderr, "rbfbench: %s: %s\n", what, rbf_last_error());
    return EXIT_LIB;
}
