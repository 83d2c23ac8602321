/* What a topology reader fills (io_topology, io_internal.h): per-atom labels, charges
 * and masses, and the element of an atom from its mass, else its name. Apart from
 * topology.c, which calls the readers, so that the readers and it do not call each other. */
#include "io_internal.h"

#include <stdlib.h>
#include <string.h>

rbf_status io_topology_alloc(io_topology *t, size_t n, rbf_io_error *err)
{
    size_t i;
    memset(t, 0, sizeof *t);
    t->labels = (rbf_atom_label *)calloc(n ? n : 1, sizeof *t->labels);
    t->charge = (double *)calloc(n ? n : 1, sizeof *t->charge);
    t->mass = (double *)calloc(n ? n : 1, sizeof *t->mass);
    if (!t->labels || !t->charge || !t->mass) {
        io_topology_free(t);
        return io_fail(err, RBF_ERR_OUT_OF_MEMORY, 0, "out of memory for %zu atoms", n);
    }
    for (i = 0; i < n; i++)
        t->labels[i].index = (uint32_t)i;
    t->n = n;
    return RBF_OK;
}

void io_topology_free(io_topology *t)
{
    free(t->labels);
    free(t->charge);
    free(t->mass);
    memset(t, 0, sizeof *t);
}

int io_topology_element(double mass, const char *name, const char *resname)
{
    char name4[5], sym[3];
    size_t len = strlen(name);
    int z = io_element_from_mass(mass);
    if (z)
        return z;
    /* Topology names start in the first column, as in CHARMM-written PDB files. */
    memset(name4, ' ', 4);
    memcpy(name4, name, len < 4 ? len : 4);
    name4[4] = '\0';
    return io_element_from_name(name4, resname, sym);
}
