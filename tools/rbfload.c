/* rbfload: loads a particle file with rbfvol_io and prints what it read, how long
 * it took, and the size of the arrays (compare with peak RSS from /usr/bin/time -v).
 * usage: rbfload FILE [-f xyz|pdb|lammps|hdf5|npy] [-r auto|covalent|vdw|constant|
 *        column|smoothing] [-F one|element|type] [-n FRAME] [-t PARTTYPE] */
#define _POSIX_C_SOURCE 200809L
#include "rbfvol_io.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static void usage(FILE *f)
{
    fprintf(f,
        "usage: rbfload FILE [-f FORMAT] [-r RADIUS] [-F FIELDS] [-n FRAME] [-t PARTTYPE]\n"
        "Loads a particle file with rbfvol_io and prints what it read and how long it took.\n"
        "  -f FORMAT    auto | xyz | pdb | lammps | hdf5 | npy (default auto: by extension)\n"
        "  -r RADIUS    auto | covalent | vdw | constant | column | smoothing\n"
        "  -F FIELDS    one | element | type\n"
        "  -n FRAME     0-based PDB model, LAMMPS timestep or XYZ frame\n"
        "  -t PARTTYPE  HDF5 PartTypeN (0 = gas)\n"
        "  -h, --help   this text\n"
        "Exit status: 0 ok, 1 the file could not be read, 2 bad options.\n");
}

static int pick(const char *arg, const char *const *names, int count)
{
    int i;
    for (i = 0; i < count; i++)
        if (strcmp(arg, names[i]) == 0)
            return i;
    fprintf(stderr, "rbfload: unknown option value '%s'\n", arg);
    exit(2);
}

int main(int argc, char **argv)
{
    static const char *const formats[] = {"auto", "xyz", "pdb", "lammps", "hdf5", "npy"};
    static const char *const radii[] = {"auto", "covalent", "vdw", "constant", "column",
                                        "smoothing"};
    static const char *const fields[] = {"one", "element", "type"};
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    struct timespec t0, t1;
    const char *path = NULL;
    char msg[600];
    size_t bytes;
    uint32_t f;
    int i;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            usage(stdout);
            return 0;
        }
        if (i + 1 < argc && strcmp(argv[i], "-f") == 0)
            o.format = (rbf_format)pick(argv[++i], formats, 6);
        else if (i + 1 < argc && strcmp(argv[i], "-r") == 0)
            o.radius_mode = (rbf_radius_mode)pick(argv[++i], radii, 6);
        else if (i + 1 < argc && strcmp(argv[i], "-F") == 0)
            o.field_mode = (rbf_field_mode)pick(argv[++i], fields, 3);
        else if (i + 1 < argc && strcmp(argv[i], "-n") == 0)
            o.frame = (unsigned)strtoul(argv[++i], NULL, 10);
        else if (i + 1 < argc && strcmp(argv[i], "-t") == 0)
            o.hdf5_part_type = atoi(argv[++i]);
        else if (argv[i][0] != '-' && !path)
            path = argv[i];
        else {
            fprintf(stderr, "rbfload: unexpected argument '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    if (!path) {
        usage(stderr);
        return 2;
    }
    clock_gettime(CLOCK_MONOTONIC, &t0);
    if (rbf_read_particles(path, &o, &d, &e) != RBF_OK) {
        fprintf(stderr, "rbfload: %s (%s)\n", rbf_io_error_format(&e, msg, sizeof msg),
                rbf_io_status_name(e.status));
        return 1;
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    bytes = d.n * 3 * sizeof(float) + (d.radius ? d.n * sizeof(float) : 0) +
            (d.value ? d.n * sizeof(float) : 0) + (d.field ? d.n * sizeof(uint32_t) : 0);
    printf("file      %s (%s)\n", path, rbf_format_name(d.format));
    printf("particles %zu\n", d.n);
    printf("radius    %s\n", d.radius ? "per particle" : "constant");
    printf("value     %s\n", d.value ? "per particle" : "constant");
    printf("fields    %u:", d.num_fields);
    for (f = 0; f < d.num_fields && f < 16; f++)
        printf(" %s", d.field_names[f]);
    printf("%s\n", d.num_fields > 16 ? " ..." : "");
    printf("data      %.1f MiB\n", (double)bytes / (1024.0 * 1024.0));
    printf("load      %.3f s\n",
           (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec));
    rbf_particle_data_free(&d);
    return 0;
}
