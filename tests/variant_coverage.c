/* Reads the log the library writes with RBFVOL_VARIANT_LOG (one line per
 * entry point a process ran: "ISA VARIANT NAME", or "ISA projection VARIANT
 * NAME" for the projection mode's) and lists every compiled (backend x
 * variant) entry point, volume tiles then projections, as ran, NEVER RUN, or
 * skipped (backend the CPU lacks). Exit status 1 if a supported one never ran: the suite misses a
 * test for it. Usage: variant_coverage LOG */
#include <stdio.h>
#include <string.h>

#include "backend/dispatch.h"

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: variant_coverage LOG\n");
        return 2;
    }
    FILE *f = fopen(argv[1], "r");
    if (!f) {
        fprintf(stderr, "variant_coverage: cannot read %s\n", argv[1]);
        return 2;
    }
    /* [0]: volume tiles, [1]: projections */
    static int ran[2][RBF_ISA_COUNT][RBF_VARIANT_COUNT];
    char isa_name[32], line[256];
    unsigned v;
    while (fgets(line, sizeof line, f)) {
        rbf_isa isa;
        if (sscanf(line, "%31s projection %u", isa_name, &v) == 2) {
            if (rbf_isa_from_name(isa_name, &isa) == RBF_OK && v < RBF_PROJECTION_VARIANT_COUNT)
                ran[1][isa][v] = 1;
        } else if (sscanf(line, "%31s %u", isa_name, &v) == 2) {
            if (rbf_isa_from_name(isa_name, &isa) == RBF_OK && v < RBF_VARIANT_COUNT)
                ran[0][isa][v] = 1;
        }
    }
    fclose(f);
    int missing = 0, ran_count = 0, skipped = 0;
    static const unsigned counts[2] = {RBF_VARIANT_COUNT, RBF_PROJECTION_VARIANT_COUNT};
    for (int kind = 0; kind < 2; ++kind)
        for (int i = RBF_ISA_SCALAR; i < RBF_ISA_COUNT; ++i)
            for (unsigned k = 0; k < counts[kind]; ++k) {
                char name[96], label[128];
                const char *state = !rbf_isa_supported((rbf_isa)i) ? "skipped (CPU lacks it)"
                                    : ran[kind][i][k]              ? "ran"
                                                                   : "NEVER RUN";
                snprintf(label, sizeof label, "%s%s", kind ? "projection " : "",
                         rbf_variant_name(k, name, sizeof name));
                printf("%-7s %2u %-36s %s\n", rbf_isa_name((rbf_isa)i), k, label, state);
                if (!rbf_isa_supported((rbf_isa)i))
                    ++skipped;
                else if (ran[kind][i][k])
                    ++ran_count;
                else
                    ++missing;
            }
    printf("variant coverage: %d ran, %d never run, %d skipped of %d compiled entry points\n",
           ran_count, missing, skipped,
           (RBF_ISA_COUNT - 1) * (RBF_VARIANT_COUNT + RBF_PROJECTION_VARIANT_COUNT));
    return missing ? 1 : 0;
}
