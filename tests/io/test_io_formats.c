/* The format table: names and extensions agree both ways, and a file whose
 * extension no reader knows is refused with the list of formats that exist (and,
 * for the MD files users bring that are not read, what the file is). */
#include "io_test.h"

static void names_round_trip(void **state)
{
    const char *list = rbf_format_list();
    int f;
    (void)state;
    assert_int_equal(rbf_format_from_name("auto"), RBF_FORMAT_AUTO);
    assert_int_equal(rbf_format_from_name("lammps-data"), RBF_FORMAT_LAMMPS_DATA);
    assert_int_equal(rbf_format_from_name("LAMMPS"), -1); /* names are exact */
    assert_int_equal(rbf_format_from_name("raw"), RBF_FORMAT_RAW); /* the tools' .rbfp */
    assert_int_equal(rbf_format_from_name(NULL), -1);
    for (f = 1; strcmp(rbf_format_name((rbf_format)f), "unknown") != 0; f++) {
        const char *name = rbf_format_name((rbf_format)f);
        assert_int_equal(rbf_format_from_name(name), f);
        assert_non_null(strstr(list, name));
    }
    assert_true(f > RBF_FORMAT_LAMMPS_DATA);
    assert_null(strstr(list, "auto"));
}

static void extensions(void **state)
{
    static const struct { const char *path; rbf_format f; } cases[] = {
        {"a/b/water.pdb", RBF_FORMAT_PDB},    {"x.ENT", RBF_FORMAT_PDB},
        {"run.lammpstrj.gz", RBF_FORMAT_LAMMPS}, {"s.xyz.bz2", RBF_FORMAT_XYZ},
        {"snap.hdf", RBF_FORMAT_HDF5},        {"in.lmp", RBF_FORMAT_LAMMPS_DATA},
        {"conf.gro", RBF_FORMAT_GRO},         {"p.npy", RBF_FORMAT_NPY},
        {"cloud.rbfp", RBF_FORMAT_RAW},       {"cloud.rbfp.gz", RBF_FORMAT_RAW},
        {"dir.pdb/file", RBF_FORMAT_AUTO},    {"noext", RBF_FORMAT_AUTO},
        {"x.toolongextension", RBF_FORMAT_AUTO}, {"x.xy", RBF_FORMAT_AUTO}};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++)
        if (rbf_format_from_path(cases[i].path) != cases[i].f)
            fail_msg("%s: format %d, expected %d", cases[i].path,
                     (int)rbf_format_from_path(cases[i].path), (int)cases[i].f);
}

/* The message must name every format (the old one omitted none, but offered a
 * format option for files no option reads) and say what a known MD file is. */
static void unknown_extension_lists_formats(void **state)
{
    static const char text[] = "1\n\nH 0 0 0\n";
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_io_error e;
    int f;
    (void)state;
    assert_int_equal(rbf_read_particles_mem(text, strlen(text), "mol.foo", &o, &d, &e),
                     RBF_IO_ERR_FORMAT);
    assert_non_null(strstr(e.message, "unknown file extension '.foo'"));
    for (f = 1; strcmp(rbf_format_name((rbf_format)f), "unknown") != 0; f++)
        assert_non_null(strstr(e.message, rbf_format_name((rbf_format)f)));
    assert_int_equal(rbf_read_particles_mem(text, strlen(text), "topology", &o, &d, &e),
                     RBF_IO_ERR_FORMAT);
    assert_non_null(strstr(e.message, "no file extension"));
    assert_int_equal(rbf_read_particles_mem(text, strlen(text), "adk.psf", &o, &d, &e),
                     RBF_IO_ERR_FORMAT);
    assert_non_null(strstr(e.message, "'.psf' is a PSF topology"));
    assert_non_null(strstr(e.message, "as the topology option (--topology in the tools)"));
    assert_non_null(strstr(e.message, "formats with coordinates: xyz, pdb"));
    assert_int_equal(rbf_read_particles_mem(text, strlen(text), "x.parm7", &o, &d, &e),
                     RBF_IO_ERR_FORMAT);
    assert_non_null(strstr(e.message, "'.parm7' is an AMBER PRMTOP topology"));
    assert_non_null(strstr(e.message, ", xtc")); /* the whole list fits */
    assert_int_equal(rbf_read_particles_mem(text, strlen(text), "x.crd", &o, &d, &e),
                     RBF_IO_ERR_FORMAT);
    assert_non_null(strstr(e.message, "does not read; it reads xyz, pdb"));
    assert_int_equal(rbf_read_particles_mem(text, strlen(text), "md.nc.gz", &o, &d, &e),
                     RBF_IO_ERR_FORMAT);
    assert_non_null(strstr(e.message, "AMBER NetCDF"));
    assert_int_equal(d.n, 0);
    /* the format option still reads a file of any name */
    o.format = RBF_FORMAT_XYZ;
    assert_int_equal(rbf_read_particles_mem(text, strlen(text), "mol.foo", &o, &d, &e), RBF_OK);
    assert_int_equal(d.n, 1);
    rbf_particle_data_free(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(names_round_trip),
        cmocka_unit_test(extensions),
        cmocka_unit_test(unknown_extension_lists_formats),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
