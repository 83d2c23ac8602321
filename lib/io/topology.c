/* A topology (options.topology: PSF or PRMTOP) plus a coordinates-only trajectory
 * (DCD, XTC, TRR, NetCDF ...): the coordinate reader runs with constant radii and
 * one field, then every atom gets the topology's element, labels, charge and mass
 * here, through the builder that gives every other format its radii and fields. */
#include "io_internal.h"

#include <stdlib.h>
#include <string.h>

/* PSF or PRMTOP: the extension, else the first bytes ("PSF", "%VERSION", "%FLAG"). */
static int is_prmtop(const char *path, io_source *src)
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    unsigned char head[8] = {0};
    if (dot && (!slash || dot > slash)) {
        if (io_streq_nocase(dot, ".prmtop") || io_streq_nocase(dot, ".parm7"))
            return 1; /* ".top" is AMBER's or GROMACS': the content decides */
        if (io_streq_nocase(dot, ".psf"))
            return 0;
    }
    (void)io_source_read(src, head, sizeof head);
    return head[0] == '%';
}

rbf_status io_topology_read(const char *path, const rbf_read_options *opt, io_topology *t,
                            rbf_io_error *err)
{
    io_source src;
    rbf_status st;
    int prmtop;
    memset(t, 0, sizeof *t);
    io_error_reset(err, path);
    if ((st = io_check_regular(path, err)) != RBF_OK ||
        (st = io_source_open(&src, path, err)) != RBF_OK)
        return st;
    prmtop = is_prmtop(path, &src);
    if ((st = io_source_seek(&src, 0, err)) == RBF_OK)
        st = prmtop ? io_read_prmtop(&src, opt, t, err) : io_read_psf(&src, opt, t, err);
    io_source_close(&src);
    if (st != RBF_OK) {
        char m[sizeof err->message];
        memcpy(m, err->message, sizeof m);
        io_fail(err, st, err->line, "topology: %.230s", m);
        io_topology_free(t);
    }
    return st;
}

rbf_read_options io_topology_coordinate_options(const rbf_read_options *opt)
{
    rbf_read_options o = *opt;
    o.radius_mode = RBF_RADIUS_CONSTANT;
    o.value_mode = RBF_VALUE_CONSTANT;
    o.field_mode = RBF_FIELD_ONE;
    o.attribute_column = NULL;
    o.select = NULL;
    o.keep_labels = 0;
    o.keep_virtual_sites = 1; /* every atom, so that the counts can agree */
    o.unknown_element_ok = 1;
    o.topology = NULL;
    o.wrap = 0; /* wrap and images apply to the atoms the topology names */
    memset(o.replicate, 0, sizeof o.replicate);
    return o;
}

/* The builder's modes for what the options ask of a topology. */
static rbf_status topology_modes(const rbf_read_options *opt, rbf_radius_mode *rm,
                                 io_key_kind *key, rbf_io_error *err)
{
    *rm = opt->radius_mode == RBF_RADIUS_AUTO ? RBF_RADIUS_COVALENT : opt->radius_mode;
    if (*rm != RBF_RADIUS_COVALENT && *rm != RBF_RADIUS_VDW && *rm != RBF_RADIUS_CONSTANT)
        return io_fail(err, RBF_ERR_BAD_PARAMETER, 0, "a topology has no radius column: "
                       "use covalent, van der Waals or constant radii");
    if (opt->value_mode != RBF_VALUE_CONSTANT && opt->value_mode != RBF_VALUE_MASS)
        return io_fail(err, RBF_IO_ERR_MISSING, 0, "a topology has masses but no other "
                       "values: use value mode constant or mass");
    *key = opt->field_mode == RBF_FIELD_ONE ? IO_KEY_NONE
           : opt->field_mode == RBF_FIELD_TYPE ? IO_KEY_TYPE : IO_KEY_ELEMENT;
    if (opt->attribute_column && !io_streq_nocase(opt->attribute_column, "charge") &&
        !io_streq_nocase(opt->attribute_column, "mass"))
        return io_fail_attribute(err, 0, opt->attribute_column, "charge mass");
    return RBF_OK;
}

/* The file name of path, for messages that name two files in 256 characters. */
static const char *base_name(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

rbf_status io_topology_apply(const io_topology *t, const char *topo_path, const char *traj,
                             const rbf_read_options *opt, rbf_particle_data *frame,
                             rbf_io_error *err)
{
    rbf_particle_data out;
    rbf_radius_mode rm = RBF_RADIUS_CONSTANT;
    io_key_kind key = IO_KEY_NONE;
    io_builder b;
    rbf_status st;
    size_t i;
    int charge = opt->attribute_column && io_streq_nocase(opt->attribute_column, "charge");
    if ((st = topology_modes(opt, &rm, &key, err)) != RBF_OK) {
        rbf_particle_data_free(frame);
        return st;
    }
    if (frame->n + frame->virtual_sites != t->n) {
        st = io_fail(err, RBF_ERR_BAD_PARAMETER, 0,
                     "the topology %.90s has %zu atoms, the frame of %.90s has %zu: they do "
                     "not describe the same system", base_name(topo_path), t->n,
                     traj ? base_name(traj) : "memory", frame->n + frame->virtual_sites);
        rbf_particle_data_free(frame);
        return st;
    }
    memset(&out, 0, sizeof out);
    io_builder_init(&b, opt, err, rm, opt->value_mode == RBF_VALUE_MASS, key);
    io_builder_keep_labels(&b, 1);
    st = io_builder_reserve(&b, t->n);
    for (i = 0; st == RBF_OK && i < t->n; i++) {
        const rbf_atom_label *l = &t->labels[i];
        io_atom a;
        int k;
        memset(&a, 0, sizeof a);
        for (k = 0; k < 3; k++)
            a.xyz[k] = frame->xyz ? (double)frame->xyz[3 * i + (size_t)k]
                                  : frame->xyz64[3 * i + (size_t)k];
        a.z = l->z;
        a.type = l->type;
        a.value = t->mass[i];
        a.attribute = charge ? t->charge[i] : t->mass[i];
        a.label = l;
        /* massless sites (TIP4P M, lone pairs) carry no electrons to draw */
        if (t->mass[i] < 0.1 && io_builder_virtual_site(&b, &a))
            continue;
        if (a.z == 0 && !a.virtual_site && !opt->unknown_element_ok &&
            (rm != RBF_RADIUS_CONSTANT || key == IO_KEY_ELEMENT)) {
            st = io_fail(err, RBF_IO_ERR_UNKNOWN_ELEMENT, (unsigned long long)i + 1,
                         "topology %.60s atom %zu ('%s' of residue %s %d, mass %g): no "
                         "element from its atomic number, mass or name" IO_UNKNOWN_HINT,
                         base_name(topo_path), i + 1, l->name, l->resname, (int)l->resid, t->mass[i]);
            break;
        }
        st = io_builder_add(&b, &a, (unsigned long long)i + 1);
    }
    if (st == RBF_OK && b.n == 0)
        st = io_fail(err, RBF_ERR_NO_PARTICLES, 0, "the topology's %zu atoms are all virtual "
                     "sites (keep_virtual_sites keeps them)", t->n);
    if (st == RBF_OK)
        st = io_builder_finish(&b, frame->format, &out);
    io_builder_free(&b);
    if (st == RBF_OK) {
        out.has_cell = frame->has_cell;
        memcpy(out.cell, frame->cell, sizeof out.cell);
        memcpy(out.cell_origin, frame->cell_origin, sizeof out.cell_origin);
        out.virtual_sites = b.virtual_sites;
    }
    rbf_particle_data_free(frame);
    if (st != RBF_OK)
        return st;
    *frame = out;
    if ((st = io_apply_select(opt, frame, err)) != RBF_OK)
        rbf_particle_data_free(frame);
    return st;
}
