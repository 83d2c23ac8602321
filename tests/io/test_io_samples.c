/* Files written by well-known tools (tests/io/data/make_samples.py: ASE, numpy,
 * h5py), read back with the numbers those tools put in them. Also hands one to a
 * scene through rbf_particle_data_apply. */
#include "io_test.h"

static rbf_status load(const char *name, rbf_read_options *o, rbf_particle_data *d)
{
    char path[512];
    rbf_io_error e;
    rbf_status st;
    snprintf(path, sizeof path, "%s/%s", IO_TEST_DATA, name);
    st = rbf_read_particles(path, o, d, &e);
    if (st != RBF_OK) {
        char msg[600];
        print_error("%s\n", rbf_io_error_format(&e, msg, sizeof msg));
    }
    return st;
}

static void ase_xyz_and_extxyz(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    (void)state;
    assert_int_equal(load("si8.xyz", NULL, &d), RBF_OK);
    assert_int_equal(d.n, 8);
    assert_float_equal(d.xyz[21], 4.0725f, 0);
    assert_float_equal(d.xyz[23], 1.3575f, 0);
    assert_float_equal(d.radius[0], 1.11f, 0);
    rbf_particle_data_free(&d);
    o.value_mode = RBF_VALUE_COLUMN;
    o.value_column = "charge";
    assert_int_equal(load("si8.extxyz", &o, &d), RBF_OK);
    assert_float_equal(d.value[0], -1.0f, 0);
    assert_float_equal(d.value[7], 1.0f, 0);
    rbf_particle_data_free(&d);
}

static void ase_pdb_models(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    (void)state;
    o.field_mode = RBF_FIELD_ELEMENT;
    o.frame = 1;
    assert_int_equal(load("water.pdb", &o, &d), RBF_OK);
    assert_int_equal(d.n, 3);
    assert_float_equal(d.xyz[0], 1.0f, 0);
    assert_float_equal(d.xyz[2], 0.119f, 0);
    assert_string_equal(d.field_names[0], "H");
    assert_string_equal(d.field_names[1], "O");
    rbf_particle_data_free(&d);
}

static void lammps_dump(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    (void)state;
    o.field_mode = RBF_FIELD_TYPE;
    o.frame = 1;
    assert_int_equal(load("si8.lammpstrj", &o, &d), RBF_OK);
    assert_int_equal(d.n, 8);
    assert_float_near(d.xyz[21], 4.0725, 1e-5);
    assert_int_equal(d.num_fields, 2);
    rbf_particle_data_free(&d);
}

static void numpy_and_h5py(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    (void)state;
    o.value_mode = RBF_VALUE_COLUMN;
    o.npy_values = IO_TEST_DATA "/values16.npy";
    assert_int_equal(load("points16.npy", &o, &d), RBF_OK);
    assert_int_equal(d.n, 16);
    assert_float_equal(d.xyz[0], (float)0.25019093320933394, 0);
    assert_float_equal(d.xyz[1], (float)0.794427601939151, 0);
    assert_float_equal(d.value[15], 15.0f, 0);
    rbf_particle_data_free(&d);
    o = rbf_read_options_default();
    o.value_mode = RBF_VALUE_MASS;
    assert_int_equal(load("snap_gadget.hdf5", &o, &d), RBF_OK);
    assert_int_equal(d.n, 4);
    assert_float_near(d.radius[3], 4.0 * RBF_SMOOTHING_FACTOR_GADGET, 1e-6);
    assert_float_equal(d.value[2], 2.0f, 0);
    rbf_particle_data_free(&d);
}

static void apply_to_scene(void **state)
{
    rbf_read_options o = rbf_read_options_default();
    rbf_particle_data d;
    rbf_scene *scene = NULL;
    (void)state;
    o.field_mode = RBF_FIELD_ELEMENT;
    assert_int_equal(load("water.pdb", &o, &d), RBF_OK);
    assert_int_equal(rbf_scene_create(&scene), RBF_OK);
    assert_int_equal(rbf_particle_data_apply(&d, scene), RBF_OK);
    assert_int_equal(rbf_particle_data_apply(NULL, scene), RBF_ERR_NULL_ARGUMENT);
    rbf_scene_release(scene);
    rbf_particle_data_free(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(ase_xyz_and_extxyz), cmocka_unit_test(ase_pdb_models),
        cmocka_unit_test(lammps_dump), cmocka_unit_test(numpy_and_h5py),
        cmocka_unit_test(apply_to_scene),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
