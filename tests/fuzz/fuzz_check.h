/* Invariants every fuzz harness asserts on a successful read: a non-empty cloud,
 * finite positions and values, radii > 0 and finite, field ids in range, names
 * present. On failure the container must be empty and the message filled. A
 * broken invariant aborts, which libFuzzer reports as a crash with the input. */
#ifndef RBFVOL_FUZZ_CHECK_H
#define RBFVOL_FUZZ_CHECK_H

#include "rbfvol_io.h"

#include <math.h>
#include <stdlib.h>

static inline void fuzz_check_data(const rbf_particle_data *d)
{
    size_t i;
    uint32_t f;
    if (!d->xyz == !d->xyz64 || d->n == 0 || d->num_fields == 0 || (d->num_fields > 1 && !d->field) ||
        !d->field_names)
        abort();
    if (!d->radius && !(isfinite(d->const_radius) && d->const_radius > 0))
        abort();
    if (!d->value && !isfinite(d->const_value))
        abort();
    for (i = 0; i < 3 * d->n; i++)
        if (!isfinite(d->xyz ? (double)d->xyz[i] : d->xyz64[i]))
            abort();
    for (i = 0; i < d->n; i++) {
        if (d->field && d->field[i] >= d->num_fields)
            abort();
        if (d->radius && !(isfinite(d->radius[i]) && d->radius[i] > 0))
            abort();
        if (d->value && !isfinite(d->value[i]))
            abort();
        if (d->attribute && !isfinite(d->attribute[i]))
            abort();
    }
    for (f = 0; f < d->num_fields; f++)
        if (!d->field_names[f])
            abort();
    for (i = 0; d->labels && i < d->n; i++) { /* label strings end inside their arrays */
        const rbf_atom_label *l = &d->labels[i];
        if (l->name[sizeof l->name - 1] || l->resname[sizeof l->resname - 1] ||
            l->chain[sizeof l->chain - 1] || l->segid[sizeof l->segid - 1] ||
            (i > 0 && l->index <= d->labels[i - 1].index))
            abort();
    }
}

static inline void fuzz_check_failure(const rbf_particle_data *d, const rbf_io_error *e)
{
    if (d->xyz || d->xyz64 || d->n || d->radius || d->value || d->field || d->field_names ||
        d->attribute || d->labels || !e->message[0])
        abort();
}

/* Picks reader options from one selector byte, so every mode is reached. */
static inline rbf_read_options fuzz_options(unsigned char sel, rbf_format format)
{
    rbf_read_options o = rbf_read_options_default();
    o.format = format;
    o.field_mode = (rbf_field_mode)(sel % 3);
    o.radius_mode = (rbf_radius_mode)((sel / 3) % 6);
    o.unknown_element_ok = (sel >> 5) & 1;
    o.frame = (sel >> 6) & 1;
    o.positions_double = (sel >> 4) & 1;
    o.max_particles = 1u << 20; /* keep allocations bounded like a real caller would */
    o.keep_labels = (sel >> 3) & 1; /* the readers' atom names, residues, chains */
    if (sel & 0x80) {
        o.value_mode = RBF_VALUE_COLUMN;
        o.value_column = (sel & 1) ? "charge" : "q";
        o.radius_column = "occupancy";
        o.attribute_column = (sel & 2) ? "vx" : "bfactor"; /* .gro velocities, PDB, a column */
    }
    return o;
}

#endif
