/* rbfload: loads a particle file and prints what it read, how long it took, and
 * the size of the arrays (compare with peak RSS from /usr/bin/time -v).
 * The read options are rbfrender's, parsed by the same code (particle_file.h);
 * `rbfload --help` lists them. Short forms kept from earlier versions:
 * -f FORMAT, -r RADIUS-MODE, -F FIELD-MODE, -n FRAME, -t PARTTYPE. */
#define _POSIX_C_SOURCE 200809L
#include "exit_codes.h"
#include "particle_file.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static void usage(FILE *f)
{
    fprintf(f,
            "usage: rbfload FILE [options]\n"
            "Loads a particle file (rbfvol_io, or a raw .rbfp) and prints what it read and\n"
            "how long it took. Options (as in rbfrender):\n"
            "%s"
            "  --attribute-column C  also keep column C as the per-particle attribute\n"
            "                      (what rbfrender --color-by C reads) and print its range\n"
            "  -f FORMAT -r RADIUS-MODE -F FIELD-MODE -n FRAME -t PARTTYPE   short forms\n"
            "  -h, --help          this text\n"
            "Exit status: 0 ok, 1 the file could not be read, 2 bad options.\n",
            rbft_read_options_help());
}

static int usage_error(const char *what, const char *arg)
{
    fprintf(stderr, "rbfload: %s '%s'\nTry 'rbfload --help'.\n", what, arg);
    return EXIT_USAGE;
}

/* The long name of a short option, or NULL. */
static const char *long_name(const char *arg)
{
    static const char *const map[][2] = {{"-f", "format"},   {"-r", "radius-mode"},
                                         {"-F", "field-mode"}, {"-n", "frame"},
                                         {"-t", "part-type"}};
    size_t k;
    for (k = 0; k < sizeof map / sizeof map[0]; k++)
        if (strcmp(arg, map[k][0]) == 0)
            return map[k][1];
    return NULL;
}

static void print_range(const char *what, const float *v, size_t n)
{
    float lo = v[0], hi = v[0];
    size_t i;
    for (i = 1; i < n; i++) {
        lo = v[i] < lo ? v[i] : lo;
        hi = v[i] > hi ? v[i] : hi;
    }
    printf("%-9s %g .. %g\n", what, (double)lo, (double)hi);
}

int main(int argc, char **argv)
{
    rbf_read_options o = rbf_read_options_default();
    rbft_particles p;
    rbft_error e;
    struct timespec t0, t1;
    const char *path = NULL, *format = "auto";
    char name[64];
    size_t bytes;
    uint32_t f;
    int i;
    for (i = 1; i < argc; i++) {
        const char *arg = argv[i], *val = NULL, *opt = long_name(arg);
        int arity;
        if (strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0) {
            usage(stdout);
            return 0;
        }
        if (!opt && strncmp(arg, "--", 2) == 0 && arg[2]) {
            const char *eq = strchr(arg + 2, '=');
            size_t len = eq ? (size_t)(eq - arg - 2) : strlen(arg + 2);
            if (len >= sizeof name)
                return usage_error("unexpected argument", arg);
            memcpy(name, arg + 2, len);
            name[len] = '\0';
            opt = name;
            val = eq ? eq + 1 : NULL;
        } else if (!opt) {
            if (arg[0] == '-' || path)
                return usage_error("unexpected argument", arg);
            path = arg;
            continue;
        }
        arity = strcmp(opt, "format") == 0 || strcmp(opt, "attribute-column") == 0
                    ? 1
                    : rbft_read_option_arity(opt);
        if (arity < 0)
            return usage_error("unexpected argument", arg);
        if (arity == 1 && !val) {
            if (i + 1 >= argc)
                return usage_error("option needs a value:", arg);
            val = argv[++i];
        } else if (arity == 0 && val) {
            return usage_error("option takes no value:", arg);
        }
        if (strcmp(opt, "format") == 0) {
            if (rbft_format_check(val, &e) != RBFT_OK)
                return usage_error(e.message, val);
            format = val;
        } else if (strcmp(opt, "attribute-column") == 0) {
            if (!val[0])
                return usage_error("--attribute-column needs a name, got", val);
            o.attribute_column = val;
        } else if (rbft_read_option_apply(&o, opt, val, &e) != RBFT_OK) {
            fprintf(stderr, "rbfload: %s\nTry 'rbfload --help'.\n", e.message);
            return EXIT_USAGE;
        }
    }
    if (!path) {
        usage(stderr);
        return EXIT_USAGE;
    }
    clock_gettime(CLOCK_MONOTONIC, &t0);
    if (rbft_load_particles(path, format, &o, &p, &e) != RBFT_OK) {
        fprintf(stderr, "rbfload: %s\n", e.message);
        return EXIT_LIB;
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    bytes = p.n * 3 * sizeof(float) + (p.radii ? p.n * sizeof(float) : 0) +
            (p.values ? p.n * sizeof(float) : 0) + (p.fields ? p.n * sizeof(uint32_t) : 0) +
            (p.attribute ? p.n * sizeof(float) : 0);
    if (strcmp(format, "auto") == 0) /* the format the extension chose */
        format = strlen(path) > 5 && strcmp(path + strlen(path) - 5, ".rbfp") == 0
                     ? "raw"
                     : rbf_format_name(rbf_format_from_path(path));
    printf("file      %s (%s)\n", path, format);
    printf("particles %zu\n", p.n);
    printf("radius    %s\n", p.radii ? "per particle" : "constant");
    printf("value     %s\n", p.values ? "per particle" : "constant");
    printf("fields    %u:", p.num_fields);
    for (f = 0; f < p.num_fields; f++)
        printf(" %s", p.field_names[f][0] ? p.field_names[f] : "-");
    printf("\n");
    if (p.attribute && p.n)
        print_range("attribute", p.attribute, p.n);
    printf("data      %.1f MiB\n", (double)bytes / (1024.0 * 1024.0));
    printf("load      %.3f s\n",
           (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec));
    rbft_particles_free(&p);
    return 0;
}
